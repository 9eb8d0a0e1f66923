# Overlay for the rostests: a fixed origin (the test computes its fixes from it) and short
# wall-time periods so the test does not wait long for the flush and the status.
origin:
  from_first_fix: false
  latitude: 41.5            # (deg)
  longitude: -70.6          # (deg)
idle_flush_timeout: 1.0     # (s, wall)
diagnostics_period: 0.5     # (s, wall)
# The test publishes at 10x real time: a topic lagging behind the others is re-filtered
# (nav/max_input_delay, 10 s of stamps: 1 s of wall time here), no reorder window needed.
