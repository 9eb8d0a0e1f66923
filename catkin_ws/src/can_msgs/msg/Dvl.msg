# Doppler velocity log bottom-track velocity over ground, in the vehicle body frame.
# ROS convention: body frame FLU (x forward, y port, z up), REP-103.
Header header                         # stamp = sample time; frame_id = base_link (or DVL frame)
geometry_msgs/Vector3 velocity        # velocity over ground, body FLU (m/s)
float64[9] velocity_covariance        # row-major, body FLU (m^2/s^2); all zero = use configured
float64 altitude                      # range to the seabed (m); negative when unknown
bool valid                            # bottom lock
