# One measurement update of the navigation filter, for monitoring and tuning.
Header header                 # stamp = measurement time
string sensor                 # "range", "range_rate", "depth", "attitude", "dvl", "ship_gps", ...
float64[] innovation          # measurement minus prediction, in the measurement's units (m, rad, m/s)
float64[] innovation_variance # diagonal of S = H P H' + R, same units squared
float64 nis                   # normalized innovation squared y' S^-1 y (unitless)
float64 gate                  # chi-square gate the NIS was tested against (unitless)
bool accepted                 # false when the gate or a sanity check rejected it
string reason                 # why it was rejected; empty when accepted
