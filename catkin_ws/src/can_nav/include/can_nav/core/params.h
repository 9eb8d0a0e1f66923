#pragma once

/// @file
/// Plain parameter struct of the navigation filter. Defaults start from the paper (§3.3-3.5,
/// Table 1) and are overridden from YAML by the glue (can_nav/config_io.h).

#include <string>
#include <vector>

namespace can_nav {
namespace core {

/// Estimator variants (DESIGN.md).
enum class Variant {
  kCanDyn,     ///< dynamic model, ranges, no DVL
  kCanKin,     ///< constant-velocity model, ranges, no DVL
  kCanKinDvl,  ///< constant-velocity model, ranges and DVL
  kCanDynDvl,  ///< dynamic model, ranges and DVL
  kDr,         ///< DVL + compass dead reckoning, no acoustics
};

/// Parses "can_dyn", "can_kin", ... @return false when the name is unknown.
bool parseVariant(const std::string& name, Variant* v);
std::string variantName(Variant v);

/// A hypothesis about the water current, one filter of the multiple-model bank each.
enum class CurrentHypothesis {
  kChanging,  ///< the current and its rate (estimate_current_rate): a tide, a turning current
  kSteady,    ///< a constant current, no rate state
  kNone,      ///< still water: no current state at all
};
bool parseCurrentHypothesis(const std::string& name, CurrentHypothesis* h);
std::string currentHypothesisName(CurrentHypothesis h);

/// Where the ship position at TOL comes from.
enum class ShipPositionSource {
  kShipGps,  ///< ship GPS fixes (post-processing; the packet's position is not used again)
  kPacket,   ///< the position encoded in the CAN packet (onboard)
};

struct NavParams {
  Variant variant = Variant::kCanDyn;
  // What the variant uses; set by applyVariant() and overridable.
  bool dynamic_model = true;
  bool use_dvl = false;
  bool use_ranges = true;
  bool use_range_rate = true;
  bool estimate_heading_bias = true;
  bool estimate_current = true;
  /// A body-frame surge and sway error of the dynamic model's velocity, as a first-order
  /// Gauss-Markov process (see model_error_*): the model says nu, the vehicle moves at
  /// nu + [du dv 0] through the water. Kept apart from the earth-fixed current; turns separate
  /// the two. Set by the variant: on for can_dyn_dvl only (see applyVariant).
  bool estimate_model_error = false;
  ShipPositionSource ship_position_source = ShipPositionSource::kShipGps;

  double rk4_step = 0.1;  ///< internal RK4 step (s)
  /// Jacobian of the exact RK4 map (4 Jet evaluations per step) instead of RK4 of the
  /// linearization (1 evaluation); see ProcessModel::setExactJacobian.
  bool exact_jacobian = false;

  // Process noise, as continuous white-noise standard deviations.
  double q_accel_linear = 0.05;  ///< body linear acceleration (m/s^2 / sqrt(Hz)), §3.4-3.5
  /// Sway and heave acceleration (m/s^2 / sqrt(Hz)); negative = q_accel_linear. The model
  /// predicts sway and heave better than surge, and they are the poorly observed directions.
  double q_accel_lateral = -1.0;
  double q_accel_angular = 0.0873;  ///< body angular acceleration (rad/s^2 / sqrt(Hz)), 5 deg/s^2
  /// Position random walk (m / sqrt(s)); keeps P well posed. Set by the variant: 0.08 with a
  /// DVL, whose scale-factor error integrates into position, 0.01 without.
  double q_position = 0.01;
  double q_attitude = 0.0005;  ///< attitude random walk (rad / sqrt(s))
  /// Ship acceleration (m/s^2 / sqrt(Hz)). §3.3 used 0.1; a ship that starts and turns between
  /// 1 Hz fixes lags behind that, and the lag leaks into the vehicle through the ranges.
  /// Used as it is without ship_manoeuvre_detection (and with packet positions).
  double q_ship_accel = 0.1;
  /// Tell the ship's straight runs from its manoeuvres from its own fixes (ship_manoeuvre.h)
  /// and give each its acceleration noise, q_ship_accel_straight and q_ship_accel_manoeuvre,
  /// instead of q_ship_accel. A newly seen manoeuvre re-filters from ship_manoeuvre_lookback
  /// before the fix that revealed it. Needs 1 Hz ship fixes: with ship_position_source packet
  /// (three positions per TDMA cycle) it is off.
  bool ship_manoeuvre_detection = true;
  double q_ship_accel_straight = 0.03;  ///< on a straight run (m/s^2 / sqrt(Hz))
  double q_ship_accel_manoeuvre = 0.4;  ///< in a turn, start or stop (m/s^2 / sqrt(Hz))
  int ship_manoeuvre_window = 5;        ///< ship fixes in the detector's NIS test
  double ship_manoeuvre_gate = 29.6;    ///< bound on their summed NIS (chi-square, 2 x window dof)
  /// A manoeuvre starts this long before the fix that fails the test (s); the re-filter reaches
  /// back at most max_input_delay.
  double ship_manoeuvre_lookback = 10.0;
  double ship_manoeuvre_hold = 10.0;  ///< and ends after this long without a failure (s)
  double q_ship_position = 0.05;      ///< ship position random walk (m / sqrt(s))
  double q_heading_bias = 2e-5;       ///< compass bias random walk (rad / sqrt(s))
  double q_current = 3e-4;            ///< water current random walk (m/s / sqrt(s))
  /// A rate-of-change state for the current (an integrated random walk): a tide turns the
  /// current smoothly, about 0.1 m/s and 90 deg in half an hour, which a random walk can follow
  /// only by being loose enough to wander on every leg. Ignored without estimate_current, so
  /// an overlay that turns the current off needs no second key.
  bool estimate_current_rate = true;
  /// Random walk of the rate (m/s^2 / sqrt(s)). A current that grows while it turns turns its
  /// rate too, and a stiffer rate could not follow it (docs/can_nav_start_yaw_bias.md).
  double q_current_rate = 6e-6;
  double init_sigma_current_rate = 5e-5;  ///< (m/s^2): 0.09 m/s in half an hour
  /// A state for the ranges' scale error s (state.h): every range is the travel time times a
  /// sound speed nobody knows to better than a percent at sea (the driver's 1500 m/s default
  /// is 1.2 % off in 1482 m/s water), and a scale error the filter does not know of moves the
  /// vehicle radially from the ship with a covariance that claims metres. Off: each range's
  /// variance carries the scale's uncertainty instead, (r sigma)^2, range by range.
  bool estimate_range_scale = true;
  /// The scale's prior standard deviation (unitless) when the ranges come from one configured
  /// sound speed (a modem default, a dive's meta.json value, a CTD cast of some hours ago).
  double sigma_sound_speed_constant = 0.015;
  /// The same when a sound-speed profile gives each range its harmonic-mean speed.
  double sigma_sound_speed_profile = 0.003;
  /// Random walk of the scale (1/sqrt(s)): the water's speed drifts by about 1 m/s in an hour
  /// (7e-4), which this allows in about 1.2 sigma.
  double q_range_scale = 1e-5;
  /// A state for the ranges' constant error b (m): a clock offset between ship and vehicle, or
  /// a launch or detection latency of the modems that nobody measured (protocols.md B.8: the
  /// SNV launch instant is not documented), reads as the same extra metres on every range. At
  /// our ranges (30-400 m) 1 ms, 1.5 m, is as large as a 1 % scale error, and the scale cannot
  /// take it: a range of 40 m and one of 400 m see the same offset. Off by default: two
  /// PPS-synced modems whose latency has been measured (snv_launch_delay_s, tol_offset_s of the
  /// driver) are microseconds apart, and the state costs accuracy on dives without an offset;
  /// on for modems nobody has calibrated (docs/sound_speed.md, "Clock offset").
  bool estimate_range_bias = false;
  double sigma_range_bias = 1.5;  ///< its prior standard deviation (m): 1 ms of sound
  double q_range_bias = 0.0;      ///< its random walk (m / sqrt(s)); 0: constant
  /// Model velocity error: stationary standard deviations (m/s) and correlation time (s) of
  /// its surge and sway components. A model identified on one kind of dive mispredicts another
  /// by a slowly changing, body-fixed amount (a slower surge when undulating, a sway in turns).
  double model_error_sigma_surge = 0.03;
  double model_error_sigma_sway = 0.02;
  double model_error_tau = 300.0;
  /// Its frame. false: body axes, the error of the model's surge and sway as the DVL sees it.
  /// true: level, along the heading and across it in the horizontal plane. Level suits an
  /// error that lasts the dive without a DVL: a body surge error moves depth by sin(pitch)
  /// times it, so on an undulating dive the depth readings (4 Hz, 0.1 m) and the model's own
  /// heave error drag a slow surge state around; the level one reaches only north and east.
  bool model_error_level = false;

  // Measurement standard deviations, Table 1 unless noted.
  double sigma_range = 1.0;         ///< (m)
  double sigma_range_rate = 0.1;    ///< (m/s)
  double sigma_depth = 0.1;         ///< (m)
  double sigma_attitude = 0.01745;  ///< roll, pitch, heading (rad), 1 deg
  double sigma_dvl = 0.014;         ///< per axis (m/s)
  double sigma_ship_gps = 1.5;      ///< per axis (m)
  double sigma_vehicle_gps = 2.0;   ///< per axis (m)

  // Innovation gates: chi-square thresholds on the NIS.
  double gate_range = 9.0;       ///< 1 dof; 9 = 3 sigma
  double gate_range_rate = 9.0;  ///< 1 dof
  /// A range or range-rate beyond its gate but within this NIS is fused, with its innovation
  /// variance scaled by NIS / gate so that it counts as a gate-sized surprise; beyond it, it is
  /// rejected. <= the gate: no soft band (a hard gate).
  double gate_soft = 25.0;
  double gate_attitude = 100.0;  ///< 3 dof; loose: the AHRS is the attitude reference
  double gate_dvl = 30.0;        ///< 3 dof
  double gate_depth = 25.0;      ///< 1 dof
  double gate_gps = 25.0;        ///< 2 dof, vehicle and ship GPS
  /// After this many consecutive rejected ranges the filter doubts itself, not the ranges: it
  /// inflates the vehicle's position covariance and takes the next range.
  int range_reject_reopen = 4;
  /// The same for every other sensor (attitude, depth, DVL, GPS).
  int gate_reopen = 3;

  // Initialization, §5.1.2.
  double init_sigma_position = 3.0;    ///< (m)
  double init_sigma_depth = 0.3;       ///< (m)
  double init_sigma_attitude = 0.035;  ///< roll/pitch/yaw (rad)
  /// (m/s). Without a DVL the surge starts at the commanded speed (init_surge), but a dive
  /// starts from a surface transient: the benchmark vehicles submerge at 0.3 m/s and reach
  /// 1.3 m/s in 5 s, and a vehicle that waited at the surface starts from rest. 0.8 puts rest
  /// within 1.6 sigma of the commanded 1.3 m/s; 0.3 made the start a 3.4-sigma surprise
  /// (docs/can_nav_consistency.md).
  double init_sigma_surge = 0.8;
  double init_sigma_sway_heave = 0.1;  ///< (m/s)
  double init_sigma_rate = 0.05;       ///< (rad/s)
  /// (rad), 2 deg: a compass calibrated on the vehicle. The yaw starts from the compass and so
  /// carries this variance too, anti-correlated with the bias.
  double init_sigma_heading_bias = 0.035;
  /// Water current (m/s). A wider prior let the first ranges, on a straight first leg, set a
  /// current that then lingered; a narrower one cannot admit the currents a vehicle meets
  /// (docs/can_nav_smaller_choices.md, "The cost of the current in still water").
  double init_sigma_current = 0.07;
  double init_sigma_ship_position = 3.0;  ///< (m)
  double init_sigma_ship_velocity = 1.0;  ///< (m/s)
  /// Surge at initialization without a DVL (m/s); negative = the model's steady speed for the
  /// current propeller command (the Iver3's commanded speed, §5.1.2).
  double init_surge = -1.0;

  // Acoustics and TDMA.
  double tdma_cycle = 30.0;                           ///< (s), aligned to UTC :00 and :30
  std::vector<double> tol_slots = {5.0, 10.0, 15.0};  ///< ship CAN launch offsets (s)
  double clone_max_age = 20.0;                        ///< marginalize clones older than this (s)
  /// Fuse a range-rate this long after its TOA (s; 0: at TOA, with the range). The range-rate
  /// sees the ship's velocity at TOL, which the ship's fixes pin down only once fixes on both
  /// sides of TOL are in (docs/can_nav_range_rate_lag.md). The vehicle's position and velocity over
  /// ground at TOA are cloned for it and the ship clone is kept; the range itself is fused at
  /// TOA. Must be below clone_max_age minus the longest travel time.
  double range_rate_lag = 0.0;
  /// With a lag: the share of a range-rate's information fused at TOA (variance / share), the
  /// rest (variance / (1 - share)) after the lag. 0: all of it after the lag.
  double range_rate_split = 0.0;
  double clone_match_tolerance = 0.005;  ///< |TOL - clone time| to use a clone (s)
  /// Recognize a range whose TOA second is wrong (it misses the prior by a whole second of
  /// sound) and move it to its real TOA, or refuse it when the prior cannot tell which second.
  /// Needs RangeMeasurement::sound_speed.
  bool clock_second_check = true;
  /// A repair needs the miss, less the whole seconds, within this many prior sigmas (unitless).
  double clock_second_sigmas = 5.0;
  /// And at most this many seconds (unitless count): beyond, the TOA is garbage.
  int clock_second_max = 2;
  double default_ship_depth = 1.0;  ///< transducer depth when unknown (m)
  /// An input may reach the filter this long after its stamp (s; a range: after its TOA, since a
  /// modem reports it only once the packet is decoded, seconds later) and still be fused
  /// exactly in time order: the filter rewinds to its newest checkpoint before the stamp and
  /// re-filters what came after. Older ones are rejected as out_of_order.
  double max_input_delay = 10.0;
  /// Filter time between checkpoints (s): a late input re-filters at most this much more than
  /// its own delay. Memory: (max_input_delay / checkpoint_period + 1) copies of the state.
  double checkpoint_period = 1.0;

  /// Restart the vehicle block (not ship, bias, current) from each surface GPS fix; the dive
  /// then starts from the last fix before submerging, as in §5.1.2. Off: the fixes are fused
  /// (with gps_corrects_slow_states false, without touching the slow states), which did
  /// better (docs/can_nav_smaller_choices.md, "Surface fixes").
  bool surface_reinit = false;
  /// When false, depth and attitude updates never correct the water current (a Schmidt
  /// "consider" update: the current's uncertainty still enters their gains, its estimate is left
  /// alone). Through a thrust model whose inflow is over ground, every dive-rate or pitch error
  /// of the model would otherwise be read as a current; depth at 4 Hz then invents one in
  /// seconds, with a DVL too.
  bool current_from_depth_attitude = false;
  /// When false, depth updates never correct the horizontal position, the surge or the sway
  /// (Schmidt, as above). Pitched, the depth rate is -u sin(pitch) + w cos(pitch): with a
  /// heave model identified at constant depth, 4 Hz depth read its heave error as surge and
  /// carried the vehicle off along its track (docs/can_nav_smaller_choices.md).
  bool depth_corrects_horizontal = false;
  /// When false, vehicle GPS fixes correct neither the compass bias, the current nor the
  /// model's velocity error (Schmidt). At the surface the vehicle speeds up, rolls in waves and
  /// half leaves the water: without a DVL only the model says how fast it goes there, and its
  /// error read as a current or a bias lingers for the whole dive. Set by the variant: true
  /// with a DVL (which measures the surface transient).
  bool gps_corrects_slow_states = false;
  double surface_depth = 0.5;  ///< vehicle GPS is used only shallower than this (m)
  /// Hold inputs this long (s) before processing them. 0: process each input at once, so the
  /// estimate is at the newest input's stamp; a late one is re-filtered (max_input_delay).
  double reorder_window = 0.0;
  int nis_window = 20;        ///< ranges in the divergence monitor window
  double nis_diverged = 4.0;  ///< mean range NIS above this flags divergence

  /// Multiple-model bank over the water current: one filter per hypothesis, run side by side on
  /// the same inputs and mixed by the likelihoods of their ranges and range-rates. Fewer than
  /// two = one filter, as configured by the flags above. On a straight first leg a current, a
  /// compass bias and a surge error look alike, and one filter that must allow a current
  /// invents one in still water; the bank keeps the still-water filter until the ranges say
  /// otherwise (docs/can_nav_current_bank.md).
  /// Set by the variant: changing, steady, none for can_dyn; none otherwise. Ignored without
  /// estimate_current.
  std::vector<CurrentHypothesis> current_hypotheses;
  /// Prior probabilities, one per hypothesis (normalized); empty = equal.
  std::vector<double> current_hypothesis_weights;
  /// Probability per range or range-rate that the right hypothesis changes (a Markov switch),
  /// so that no hypothesis's weight falls to zero and a current that starts mid-dive can still
  /// win (unitless, in [0, 0.5)).
  double hypothesis_switch = 0.001;
  /// Run the bank's filters on two threads (they are independent between measurements; the
  /// result is the same bit for bit). Off: one thread.
  bool parallel_hypotheses = true;

  /// The parameters of one hypothesis's filter: these with the current flags it implies.
  NavParams forHypothesis(CurrentHypothesis h) const;

  /// Sets the use_* and estimate_* flags for a variant.
  void applyVariant(Variant v);
  /// Empty when valid; otherwise what is wrong.
  std::string validate() const;
};

}  // namespace core
}  // namespace can_nav
