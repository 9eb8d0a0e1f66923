# can_nav filter parameters: every key of can_nav::core::NavParams, with units.
# Load order: these defaults, then an overlay (evaluate --config FILE, or a launch overlay).
# An unknown key is an error, so a typo cannot fall back to a default silently.

estimator: can_dyn          # can_dyn | can_kin | can_kin_dvl | can_dyn_dvl | dr; sets the flags below
# The variant sets these; uncomment to override.
# dynamic_model: true       # dynamic (CAN-DYN) or constant-velocity (CAN-KIN) process model
# use_dvl: false            # fuse DVL bottom-track velocity
# use_ranges: true          # fuse OWTT ranges
# use_range_rate: true      # fuse the modem's Doppler range-rate with each range
# estimate_heading_bias: true  # constant compass bias state (rad)
# estimate_current: true    # 2-D water current state (m/s); needs the dynamic model or a DVL + model
# estimate_model_error: false # body-frame surge/sway error of the model's velocity (the variant: can_dyn_dvl)
# estimate_current_rate: true # the current's rate of change (integrated random walk); ignored without the current
# Multiple-model bank over the current: one filter per hypothesis, mixed by the likelihoods of
# their ranges and range-rates (docs/can_nav_consistency.md). Fewer than two = one filter.
# current_hypotheses: [changing, steady, none]  # the variant sets it (can_dyn); [] elsewhere
# current_hypothesis_weights: []  # prior probabilities, one per hypothesis; [] = equal
hypothesis_switch: 0.001    # probability per range or range-rate that the right hypothesis changes
parallel_hypotheses: true   # the bank's filters on two threads (the same result, bit for bit)
ship_position_source: ship_gps  # ship_gps (post-processing) | packet (onboard: position in the CAN packet)

rk4_step_s: 0.1               # internal RK4 step (s)
exact_jacobian: false       # true: Jacobian of the RK4 map itself (4x the model evaluations)

# Process noise, continuous white-noise standard deviations (paper §3.3-3.5 as a start).
# The variant sets the body linear acceleration noise: can_dyn 0.03 surge / 0.005 sway-heave
# (the model is the velocity sensor), every other variant the paper's 0.05 for all three.
# Navigating with the un-identified prior model? Overlay config/nav_prior_model.yaml.
# q_accel_linear: 0.03      # surge, or all three when q_accel_lateral < 0 (m/s^2/sqrt(Hz))
# q_accel_lateral: 0.005    # sway and heave (m/s^2/sqrt(Hz)); negative = q_accel_linear
q_accel_angular: 0.0873     # body angular acceleration (rad/s^2/sqrt(Hz)), 5 deg/s^2
# q_position: 0.01          # position random walk (m/sqrt(s)); the variant sets it: 0.08 with a DVL
q_attitude: 0.0005          # attitude random walk (rad/sqrt(s))
q_ship_accel: 0.1           # ship acceleration (m/s^2/sqrt(Hz)), the paper's; only without manoeuvre detection
# The ship's straight runs told from its manoeuvres by its 1 Hz fixes (core/ship_manoeuvre.h);
# each gets its own noise. Off with ship_position_source: packet (three positions per cycle).
ship_manoeuvre_detection: true
q_ship_accel_straight: 0.03   # on a straight run (m/s^2/sqrt(Hz)): 0.1 m/s in 10 s
q_ship_accel_manoeuvre: 0.4   # in a turn, start or stop (m/s^2/sqrt(Hz))
ship_manoeuvre_window: 5      # ship fixes whose summed NIS is tested
ship_manoeuvre_gate: 29.6     # chi-square bound on it (2 x window dof, 0.1 %)
ship_manoeuvre_lookback_s: 10.0  # a manoeuvre starts this long before the fix that fails (s; re-filtered, at most max_input_delay_s back)
ship_manoeuvre_hold_s: 10.0   # and ends after this long without a failure (s)
q_ship_position: 0.05       # ship position random walk (m/sqrt(s))
q_heading_bias: 2.0e-5      # compass bias random walk (rad/sqrt(s))
q_current: 3.0e-4           # water current random walk (m/s/sqrt(s))
q_current_rate: 6.0e-6       # random walk of the current's rate (m/s^2/sqrt(s)): it can turn within half an hour
init_sigma_current_rate_mps2: 5.0e-5  # (m/s^2): 0.09 m/s in half an hour
# The ranges' scale error (a sound speed that is wrong): a state, or each range's variance.
estimate_range_scale: true
sigma_sound_speed_constant: 0.015  # prior sigma of the scale with one configured speed (fraction: 1.5 %)
sigma_sound_speed_profile: 0.003   # the same with a sound-speed profile (0.3 %)
q_range_scale: 1.0e-5              # its random walk (1/sqrt(s)): ~1 m/s of drift in an hour
estimate_range_bias: false         # a constant range error (a clock offset, an unmeasured modem latency); true for uncalibrated modems
sigma_range_bias_m: 1.5            # its prior sigma (m): 1 ms of sound
q_range_bias: 0.0                  # its random walk (m/sqrt(s)); 0: constant
# Model velocity error (estimate_model_error): first-order Gauss-Markov.
model_error_sigma_surge_mps: 0.03  # stationary standard deviation of the surge error (m/s)
model_error_sigma_sway_mps: 0.02   # the same for sway (m/s)
model_error_tau_s: 300.0      # its correlation time (s)
model_error_level: false      # its frame: false body (surge, sway), true level (along/across the heading, horizontal: never moves depth)

# Measurement standard deviations (paper Table 1).
sigma_range_m: 1.0            # (m)
sigma_range_rate_mps: 0.1       # (m/s)
sigma_depth_m: 0.1            # (m)
sigma_attitude_rad: 0.01745     # roll, pitch, heading (rad), 1 deg
sigma_dvl_mps: 0.014            # per axis (m/s)
sigma_ship_gps_m: 1.5         # per axis (m)
sigma_vehicle_gps_m: 2.0      # per axis (m)

# Chi-square gates on the normalized innovation squared (unitless).
gate_range: 9.0             # 1 dof, 3 sigma: multipath late arrivals fail it
gate_range_rate: 9.0        # 1 dof
gate_soft: 25.0             # a range or range-rate past its gate but within this NIS is fused as a gate-sized surprise (variance x NIS/gate); <= the gate: a hard gate
gate_attitude: 100.0        # 3 dof; loose: the AHRS is the attitude reference
gate_dvl: 30.0              # 3 dof
gate_depth: 25.0            # 1 dof
gate_gps: 25.0              # 2 dof, vehicle and ship GPS
range_reject_reopen: 4      # consecutive rejected ranges before the filter widens its position
gate_reopen: 3              # the same for attitude, depth, DVL and GPS

# Initialization (paper §5.1.2): last GPS fix, surge from DVL or the commanded speed.
init_sigma_position_m: 3.0    # (m)
init_sigma_depth_m: 0.3       # (m)
init_sigma_attitude_rad: 0.035  # (rad)
init_sigma_surge_mps: 0.8       # (m/s): from rest to cruise, a dive starts from a surface transient
init_sigma_sway_heave_mps: 0.1  # (m/s)
init_sigma_rate_rad_s: 0.05       # (rad/s)
init_sigma_heading_bias_rad: 0.035  # (rad): 2 deg, a compass calibrated on the vehicle
init_sigma_current_mps: 0.07    # (m/s); wider lets the first leg's ranges invent a current
init_sigma_ship_position_m: 3.0  # (m)
init_sigma_ship_velocity_mps: 1.0  # (m/s)
init_surge_mps: -1.0            # (m/s); negative = the model's steady speed at the propeller command

# Acoustics and TDMA (paper Table 2).
tdma_cycle_s: 30.0            # (s), cycles start at UTC :00 and :30
tol_slots_s: [5.0, 10.0, 15.0]  # ship CAN launch offsets within the cycle (s)
clone_max_age_s: 20.0         # ship clones older than this are marginalized (s)
clone_match_tolerance_s: 0.005  # |TOL - clone time| to use a clone (s)
clock_second_check: true      # repair a range whose TOA second is wrong (it misses the prior by whole seconds of sound), refuse it when ambiguous
clock_second_sigmas: 5.0      # the miss less the whole seconds must be within this many prior sigmas
clock_second_max: 2           # and at most this many seconds
# range_rate_lag_s: 0.0       # fuse a range-rate this long after its TOA, once ship fixes after TOL are in (s; 0 = at TOA); the variant sets it: 10 for can_dyn
# range_rate_split: 0.0       # with a lag, the share of a range-rate's information fused at TOA (variance / share; the rest, variance / (1 - share), after the lag); the variant sets it: 0.1 for can_dyn
default_ship_depth_m: 1.0     # ship transducer depth when the packet has none (m)
max_input_delay_s: 10.0       # an input (a range: after its TOA) may arrive this late and be fused in order (s)
checkpoint_period_s: 1.0      # filter time between the checkpoints a late input re-filters from (s)

surface_reinit: false       # true: restart the vehicle from each surface fix instead of fusing them
# gps_corrects_slow_states: false  # the variant sets it (true with a DVL): surface fixes may correct bias, current
current_from_depth_attitude: false  # false: depth and attitude never correct the current or the model error (Schmidt)
depth_corrects_horizontal: false  # false: depth never corrects north/east position, surge or sway (Schmidt)
surface_depth_m: 0.5          # vehicle GPS fixes are used only shallower than this (m)
reorder_window_s: 0.0         # hold inputs this long before processing (s); 0: at once, late ones re-filtered
nis_window: 20              # ranges in the divergence monitor
nis_diverged: 4.0           # mean range NIS above this flags divergence
