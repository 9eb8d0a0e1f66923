# ship_sim (can_sim/ship_sim_node): the surface ship of can_bringup sim.launch. Units on every key.
# Required: origin/latitude_deg, origin/longitude_deg, waypoints.
origin:                     # geodetic origin of the waypoints' local NED frame (deg, WGS-84)
  latitude_deg: 41.5        # the frontseat simulator's origin (can_sim frontseat_sim_default.yaml)
  longitude_deg: -70.6
# The vehicle's default mission is a 100 m x 100 m box north-east of the origin; the ship
# circles around it, 100-150 m outside, so the ranges come from every side over a pass.
waypoints:                  # [north, east] (m), flown in order
  - [-100.0, -100.0]
  - [200.0, -100.0]
  - [200.0, 200.0]
  - [-100.0, 200.0]
speed_mps: 1.5              # along the track (m/s)
loop: true                  # back to the first waypoint after the last one (else stop there)
transducer_depth_m: 1.0     # ship modem transducer depth (m, positive down)
start_offset_s: 0.0         # start this far (s) along the track
gps_sigma_m: 1.5            # 1-sigma ship GPS noise per horizontal axis (m), paper Table 1
gps_period_s: 1.0           # between ship GPS fixes (s)
truth_period_s: 0.1         # between true transducer positions on sim/modem_<modem_id>/fix (s)
modem_id: 1                 # the ship modem's acoustic id in modem_sim
seed: 3                     # GPS noise generator seed
frame_id: ship_gps          # frame_id of the GPS fixes
