# moos_bridge defaults. Every key with its unit; REQUIRED keys have no usable default and fail
# loudly when missing. launch/moos_bridge.launch loads this file, then an optional overlay.
moos:
  host: localhost          # REQUIRED: MOOSDB host name or address
  port: 9000               # REQUIRED: MOOSDB TCP port, [1, 65535]
  name: can_dyn_bridge     # REQUIRED: client name, unique among the DB's clients
  lat_origin_deg: 0.0      # REQUIRED: MOOS LatOrigin (deg, WGS-84); the launch sets it
  long_origin_deg: 0.0     # REQUIRED: MOOS LongOrigin (deg, WGS-84); the launch sets it
  grid: local              # NAV_X/NAV_Y grid: local (MOOS-IvP's local grid) | utm (origin's zone)
  skew: auto               # DB clock skew in MOOS time: auto (only for a DB on another host,
                           # as core-moos clients) | always | never
  heartbeat_period_s: 1.0  # (s, (0, 5)) timing message period; the DB drops clients silent 5 s
  link_timeout_s: 3.0      # (s, > heartbeat) nothing received this long: link lost, reconnect
  connect_timeout_s: 2.0   # (s) TCP connect plus the DB's welcome
  reconnect_min_s: 0.5     # (s) first retry delay after a failure; doubles each time ...
  reconnect_max_s: 4.0     # (s) ... up to this
  outbox_limit: 1024       # (messages) queued notifications; beyond it the oldest are dropped
  max_string_bytes: 65536  # (bytes) longer strings from the DB are refused and counted

# ROS -> MOOS navigation table. field: nav_x, nav_y (m east/north on the grid), nav_lat,
# nav_long (deg), nav_depth (m, positive down), nav_heading (deg clockwise from north, [0, 360)),
# nav_yaw (rad, MOOS-IvP: -heading wrapped to [-pi, pi)), nav_speed (m/s over ground),
# nav_status (string: 1-sigma position uncertainty and filter status).
# min_interval_s (s): at most one posting per interval; 0 = every can_nav output.
outputs:
  - {var: NAV_X, field: nav_x, min_interval_s: 0.0}
  - {var: NAV_Y, field: nav_y, min_interval_s: 0.0}
  - {var: NAV_LAT, field: nav_lat, min_interval_s: 0.0}
  - {var: NAV_LONG, field: nav_long, min_interval_s: 0.0}
  - {var: NAV_DEPTH, field: nav_depth, min_interval_s: 0.0}
  - {var: NAV_HEADING, field: nav_heading, min_interval_s: 0.0}
  - {var: NAV_YAW, field: nav_yaw, min_interval_s: 0.0}
  - {var: NAV_SPEED, field: nav_speed, min_interval_s: 0.0}
  - {var: CAN_NAV_STATUS, field: nav_status, min_interval_s: 1.0}

# Extra typed rows (empty by default). ros_to_moos: {topic, var, type: double|string,
# min_interval_s (s)}: std_msgs/Float64 or std_msgs/String on topic -> MOOS var.
# moos_to_ros: {var, type: double|string, topic}: MOOS var -> std_msgs/Float64 or String.
ros_to_moos: []
moos_to_ros: []

helm:
  enabled: true                 # subscribe to DESIRED_* and drive helm/command
  heading_var: DESIRED_HEADING  # (deg, clockwise from north)
  speed_var: DESIRED_SPEED      # (m/s)
  depth_var: DESIRED_DEPTH      # (m, positive down)
  state_var: IVPHELM_STATE      # string; forwarding only while it is one of drive_states
  drive_states: [DRIVE]
  timeout_s: 3.0                # (s) each DESIRED_* must be younger than this (local receipt)
  forward_period_s: 0.5         # (s) re-send the set-point at least this often while forwarding
  evaluate_period_s: 0.1        # (s) gate evaluation period (wall clock)
  max_pitch_rad: 0.0            # (rad, >= 0) HelmCommand.max_pitch; 0 = the iver3 default

topics:
  fix: can_nav/fix              # sensor_msgs/NavSatFix: NAV_X/Y/LAT/LONG/DEPTH, status string
  odom: can_nav/odom            # nav_msgs/Odometry: NAV_HEADING/YAW/SPEED
  status: can_nav/status        # can_msgs/NavStatus: filter status in the status string
  helm_command: helm/command    # can_msgs/HelmCommand out (the iver3 driver's input)
  helm_release: helm/release    # std_msgs/Empty out

diagnostics_period_s: 1.0       # (s, wall clock)
