# One vehicle's last status report as the ship's topside decoded it from its uplink
# (can_fleet; packet: docs/can_fleet_status_packet.md), with its link counters.
Header header                 # stamp = UTC time the estimate refers to; frame_id = the map frame
string name                   # the vehicle's name (its namespace), e.g. auv1
int32 modem_id                # its modem id (ModemData.src)
bool received                 # false until a first report decoded; the fields below are then 0
bool stale                    # no report for more than stale_cycles cycles
float64 age                   # summary time - header.stamp (s): how old the estimate is
float64 rx_age                # summary time - reception of the last report (s), -1 never
uint8 sequence                # the report's sequence number (wraps at 256)
bool position_valid
float64 east                  # map frame, ENU at the topside's origin (m)
float64 north                 # (m)
float64 latitude              # WGS-84 (deg)
float64 longitude             # (deg)
bool ellipse_valid
float64 sigma_major           # horizontal 1-sigma semi-major axis (m)
float64 sigma_minor           # horizontal 1-sigma semi-minor axis (m)
float64 ellipse_orientation   # major axis, ENU, counter-clockwise from east, [0, pi) (rad)
bool depth_valid
float64 depth                 # positive down (m)
bool heading_valid
float64 heading               # NED, clockwise from north (rad)
bool speed_valid
float64 speed                 # horizontal speed over ground (m/s)
string estimator              # can_dyn, can_kin, can_kin_dvl, can_dyn_dvl, dr, unknown
bool initialized
bool diverged
uint32 ranges_used            # between the last two reports received
uint32 ranges_rejected        # between the last two reports received
uint64 ranges_used_total      # summed over the reports received
uint64 ranges_rejected_total
string helm_mode              # UVC mode: normal, stopped, parking, manual, manual_parking, servo, mission, other, unknown
bool backseat_commanding
int16 battery_percent         # (%), -1 when not reported
string fault                  # UVC error/safety code (protocols.md A.4): N none, Sle, ...; "" unknown, "?" unlisted
uint8 clamped                 # the packet's clamp flags (saturated values), 0 when none
uint64 packets_ok             # link counters: reports accepted
uint64 packets_bad            # from this modem id but refused (CRC, version, size, ranges)
uint64 duplicates             # the same report again (dropped)
uint64 missed_cycles          # cycles without a report between two received ones
