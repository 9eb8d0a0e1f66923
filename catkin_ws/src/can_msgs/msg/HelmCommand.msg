# Backseat helm request for the Iver3 frontseat (iver3_interface driver, topic helm/command).
# HEADING_DEPTH_SPEED becomes $OMS (UVC Normal mode); FINS_PROP becomes $OMP (raw fins and prop).
# Requests are checked (bounds, seabed clearance, NaN, staleness) and refused with a logged
# reason; an accepted request is re-sent as a keep-alive until it goes stale.
#
# Convention: unlike the ENU yaw of REP-103 messages, the set-point is a compass heading (NED,
# clockwise from true north). Both ends speak it (MOOS-IvP DESIRED_HEADING, the UVC's $OMS), so
# the request reaches the wire without a frame conversion. To command from an ENU yaw, convert
# with marine_io::yawEnuToHeadingNed (marine_io/heading.h).
uint8 HEADING_DEPTH_SPEED=0
uint8 FINS_PROP=1

Header header           # stamp = time the request was made; requests older than the timeout are stale
uint8 mode              # HEADING_DEPTH_SPEED or FINS_PROP

# HEADING_DEPTH_SPEED
float64 heading         # desired heading of base_link, NED, clockwise from true north (rad; any range, wrapped to [0, 2 pi)); NaN is refused
float64 depth           # desired depth below the surface, positive down (m)
float64 speed           # desired speed (m/s)
float64 max_pitch       # largest pitch the UVC may use to reach depth (rad, >= 0); 0 = configured default

# FINS_PROP (signs as can_msgs/ActuatorState: + rudder turns to starboard, + elevator pitches nose down)
float64 fin_top         # (rad)
float64 fin_bottom      # (rad)
float64 fin_port        # (rad)
float64 fin_starboard   # (rad)
float64 prop_speed      # propeller shaft speed (rad/s), positive ahead
