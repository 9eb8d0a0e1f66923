# Fin and motor calibration for the Iver3 (iver3_interface). Counts are the raw bytes of $OSI
# field 1 and $OMP field 1 (0-255).
#   fin angle (deg) = sign * gain_deg_per_count * (counts - zero_counts)
# with the FORMAT.md sign convention: + rudder (top, bottom) turns to starboard, + elevator
# (port, starboard) pitches the nose down.
#
# PLACEHOLDER VALUES. protocols.md A.8: the counts<->degrees and counts<->rpm maps of the
# UVC-driven Iver3 are unknown. 128 = neutral is from the PeRL deck test [~]; 0.3529 deg/count
# (+-45 deg over 0-255) is from ACFR's own servo driver on other hardware [~]. The signs are
# unverified [?]. Measure on the bench (command known $OMP counts) before trusting fin angles.
max_fin_deg: 15.0            # fins saturate here (deg), FORMAT.md
fins:
  top:       {zero_counts: 128, gain_deg_per_count: 0.3529, sign: 1}
  bottom:    {zero_counts: 128, gain_deg_per_count: 0.3529, sign: 1}
  port:      {zero_counts: 128, gain_deg_per_count: 0.3529, sign: 1}
  starboard: {zero_counts: 128, gain_deg_per_count: 0.3529, sign: 1}
# Motor counts -> propeller rpm, piecewise linear; counts increasing, rpm non-decreasing.
# 128 = stop, above = ahead (PeRL deck test suggests a signed byte about 128 [~]); the rpm scale
# is a placeholder [?].
motor_counts_rpm:
  - [0, -1500]
  - [128, 0]
  - [255, 1500]
