# can_nav node / nodelet parameters (private namespace). The filter parameters go under `nav`
# (launch/can_nav.launch loads config/nav_default.yaml there); every `nav` key is checked by the
# same parser as the offline tools, so an unknown key stops the node.

# Vehicle model file written by `can_tools identify` (absolute path). Required by the dynamic
# variants (can_dyn, can_dyn_dvl); launch/can_nav.launch sets it from its `model` argument.
model_file: ""

# Frames (REP-105). Odometry and tf are map -> base_link; the ship odometry's child frame is
# taken parallel to map (the filter estimates no ship attitude).
map_frame_id: map
base_frame_id: base_link
ship_frame_id: ship
publish_tf: true            # broadcast map -> base_link with every odometry message

# Geodetic origin of `map` (local NED/ENU tangent plane, GeographicLib LocalCartesian).
origin:
  from_first_fix: true      # true: the first valid vehicle or ship GPS fix; false: the keys below
  # latitude_deg: 41.5      # (WGS-84); required when from_first_fix is false
  # longitude_deg: -70.6    # (WGS-84); required when from_first_fix is false
  # height_m: 0.0           # ellipsoid height of the origin

output_period_s: 0.1        # minimum message time between outputs (s); 0 = every filter step
time_jump_threshold_s: 10.0 # an input stamped this far behind the newest one resets the filter (s)
idle_flush_timeout_s: 2.0   # wall time without any input before the reorder buffer is flushed (s)
diagnostics_period_s: 1.0   # wall time between /diagnostics and ~status messages (s)
input_timeout_s: 5.0        # wall age after which a required input is reported stale (s)
queue_size: 100             # subscriber queue per input topic (messages)
max_queue: 10000            # messages waiting for the filter thread; the oldest are dropped beyond

# ~markers (visualization_msgs/MarkerArray in map_frame_id, ENU; latched, the whole set in every
# message): vehicle and ship tracks, 3-sigma ellipses (Mahalanobis distance 3, 98.9 %) at range
# updates and now, range circles around the ship at TOL (accepted green, rejected red).
publish_markers: true
marker_period_s: 1.0        # wall time between ~markers messages (s)
marker_ellipses: 20         # ellipses kept from past accepted range updates (ids cycle)
marker_range_circles: 10    # range circles kept, accepted and rejected each (ids cycle)
track_period_s: 1.0         # message time between kept track points (s)
track_min_distance_m: 0.5   # distance between kept track points (m)
track_max_points: 5000      # points per track; the oldest are dropped beyond (bounded memory)

# Sound speed (can_nav/README.md, "Sound speed and clock faults"). Each range comes with the
# speed it was computed with; a profile re-scales it to the harmonic mean between the ship's
# transducer and the vehicle. Also ~sound_speed_profile/depth_m and .../sound_speed_mps (lists),
# and the sound_speed_profile topic (can_msgs/SoundSpeedProfile). An unreadable profile is a
# warning: the ranges keep their own speed, with the wider prior of a constant.
sound_speed_profile_file: ""       # CSV: depth_m,sound_speed_mps or depth_m,temperature_c,salinity_psu
# sound_speed_profile_latitude_deg: 45.0  # for T/S profiles (depth -> pressure); default the origin's, else 45
range_rate_from_doppler: true      # the modem's range-rate is a Doppler shift in m/s at the ranges' speed
