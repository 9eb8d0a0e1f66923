# frontseat_sim: simulated Iver3 UVC (can_sim; iver3_interface protocol). Units on every key.
remote_helm_version: 5        # Remote Helm major version spoken by the simulated UVC
origin_lat_deg: 41.5          # (deg) where the vehicle starts (north = east = 0)
origin_lon_deg: -70.6         # (deg)
water_depth_m: 30.0           # (m) flat seabed under the can_nav vehicle model
current_n_mps: 0.0            # (m/s) constant water current toward north (NED)
current_e_mps: 0.0            # (m/s) constant water current toward east (NED)
max_depth_m: 20.0             # (m) UVC safety: deeper $OMS set-points are NACKed (error 20)
waypoint_radius_m: 8.0        # (m) a waypoint counts as reached inside this radius
magdec_rad: -0.2530727        # (rad) magnetic declination reported in $OSI (-14.5 deg), east positive
mission_name: sim_mission.mis # the only mission name $OMSTART accepts (others: ACK error 1)
mission:                      # waypoints: (deg, deg, m positive down, m/s)
  - {lat_deg: 41.5009, lon_deg: -70.6000, depth_m: 3.0, speed_mps: 1.3}
  - {lat_deg: 41.5009, lon_deg: -70.5988, depth_m: 3.0, speed_mps: 1.3}
  - {lat_deg: 41.5000, lon_deg: -70.5988, depth_m: 3.0, speed_mps: 1.3}
  - {lat_deg: 41.5000, lon_deg: -70.6000, depth_m: 0.0, speed_mps: 1.3}
