# iver3_interface driver (nodelet iver3_interface/Iver3DriverNodelet, node iver3_driver_node).
# Every key with its unit. Keys marked REQUIRED have no default in the code and fail loudly.
# [~]/[?] tags repeat the confidence of shared/protocols.md Part A.

# --- Transport ---------------------------------------------------------------------------------
transport: serial             # serial | replay
port: /dev/ttyUSB0            # REQUIRED for serial: UVC backseat port (or a pty symlink)
baud: 19200                   # (baud) set on the UVC side; goby default 19200, PeRL used 57600
# replay_file: /path/to/sentences.txt  # REQUIRED for replay: "<UTC epoch s> <sentence>" per line
replay_rate: 1.0              # replay speed factor (1 = recorded pace, 0 = as fast as possible)
replay_start_delay_s: 1.0     # (s) wait before the first replayed line, so subscribers can connect
reconnect_period_s: 1.0       # (s) between reopen attempts after an open failure or a lost link
silence_reconnect_s: 10.0     # (s) reopen the port after this long without a good line; 0 = never

# --- Protocol (wire units) ------------------------------------------------------------------------
remote_helm_version: 5        # REQUIRED: Remote Helm major version. < 5: $OMS depth in feet and
                              # $OSI field 16 = SRP; >= 5: metres and field 16 = battery %, 17 = SRP
osi_altitude_unit_m: 0.3048   # (m per wire unit) $OSI altimeter: feet on RH <= 4 [OK], RH 5 [?]
osi_depth_unit_m: 0.3048      # (m per wire unit) $OSI depth from surface: feet (goby, also RH 5) [~]
compass_depth_unit_m: 0.3048  # (m per wire unit) depth in the $C line: feet on UVC 4.x [OK]
omw_depth_unit_m: -1.0        # (m per wire unit) $OMW depths; <= 0 = same rule as $OMS [~]/[?]
require_checksum: false       # refuse input lines without '*hh' (they are counted either way)

# --- Polling and commands --------------------------------------------------------------------------
poll_period_s: 0.1            # (s) $OSD poll period, >= 0.02 (goby polls at 10 Hz)
poll_gps: true                # ask for $GPRMC
poll_compass: true            # ask for $C
poll_state: true              # ask for $OSI
poll_power: true              # ask for $OPI
resend_period_s: 1.0          # (s) keep-alive of the active set-point; must be < oms_timeout_s
min_command_interval_s: 0.2   # (s) rate limit: at most one helm command per interval on the wire
ack_timeout_s: 2.0            # (s) wait for $ACK before a retry (PeRL waited ~2 s) [~]
max_retries: 2                # retries without ACK, then the set-point is released
oms_timeout_s: 5              # (s, 1-120) $OMS timeout field: UVC drops the set-points after it
omp_timeout_s: 2              # (s, 1-120) $OMP timeout field
silence_timeout_s: 3.0        # (s) no good line for this long: diagnostics warn "silent"

# --- Helm safety limits ------------------------------------------------------------------------------
limits:
  min_depth_m: 0.0            # (m) shallowest depth set-point
  max_depth_m: 50.0           # (m) deepest depth set-point; direct-mode dives refused below it
  min_altitude_m: 2.0         # (m) keep this much water under the vehicle (from the altimeter)
  max_pitch_rad: 0.4363323130 # (rad) largest max-pitch set-point (25 deg)
  default_pitch_rad: 0.2617993878 # (rad) max pitch used when a command gives 0 (15 deg)
  min_speed_mps: 0.0          # (m/s)
  max_speed_mps: 2.5          # (m/s)
  max_fin_rad: 0.2617993878   # (rad) |fin| in direct mode, 15 deg (also capped by the calibration)
  max_prop_rad_s: 160.0       # (rad/s) |propeller speed| in direct mode
  command_timeout_s: 3.0      # (s) a command older than this is stale: refused, and the watchdog
                              # stops forwarding the active one
  max_future_s: 0.5           # (s) commands stamped further ahead are refused
  nav_timeout_s: 2.0          # (s) no $OSI for this long: navigation stale, forwarding stops
  require_nav: true           # refuse commands and stop forwarding without fresh navigation

# --- Conversions and outputs -------------------------------------------------------------------------
calibration_file: $(find iver3_interface)/config/calibration_default.yaml  # REQUIRED; roslaunch
                              # expands the find substitution (rosparam subst_value="true")
frame_id: base_link           # actuators and frontseat/fix
imu_frame_id: base_link       # imu/data (compass frame)
depth_frame_id: base_link     # depth (pressure sensor frame)
gps_frame_id: base_link       # gps/fix (antenna frame)
heading_source: osi           # osi: $OSI true heading (as goby); compass: $C heading + declination
roll_pitch_stddev_rad: 0.00872664626 # (rad) 1-sigma roll and pitch in imu/data covariance (0.5 deg)
yaw_stddev_rad: 0.0349065850  # (rad) 1-sigma heading in imu/data covariance (2 deg)
depth_variance_m2: 0.01       # (m^2) variance written into can_msgs/Depth
gps_stddev_m: 3.0             # (m) 1-sigma horizontal GPS error in gps/fix covariance
surface_depth_m: 0.5          # (m) $GPRMC fixes are published only when shallower than this
diagnostics_period_s: 1.0     # (s) /diagnostics period
