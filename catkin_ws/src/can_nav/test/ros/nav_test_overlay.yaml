# Overlay for the rostests: a fixed origin (the test computes its fixes from it) and short
# wall-time periods so the test does not wait long for the flush and the status.
origin:
  from_first_fix: false
  latitude_deg: 41.5
  longitude_deg: -70.6
idle_flush_timeout_s: 1.0   # (wall)
diagnostics_period_s: 0.5   # (wall)
# The test publishes at 10x real time: a topic lagging behind the others is re-filtered
# (nav/max_input_delay_s, 10 s of stamps: 1 s of wall time here), no reorder window needed.
# A cast that is not there: a warning, and the ranges keep their own speed (the test checks).
sound_speed_profile_file: "no_such_cast/sound_speed_profile.csv"
