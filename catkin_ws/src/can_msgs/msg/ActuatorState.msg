# Commanded (or measured) control inputs of a four-fin, single-propeller vehicle.
# Sign convention (FORMAT.md): a positive rudder angle (top, bottom) turns the vehicle to
# starboard (yaw rate r > 0 in FRD); a positive elevator angle (port, starboard) pitches the nose
# down. Angles are trailing-edge deflections.
Header header                 # stamp = time the command applied; frame_id = base_link
float64 fin_top               # (rad)
float64 fin_bottom            # (rad)
float64 fin_port              # (rad)
float64 fin_starboard         # (rad)
float64 prop_speed            # propeller shaft speed (rad/s); positive drives the vehicle ahead
bool commanded                # true: commanded values; false: measured (feedback) values
