# Overlay for the rostests: a fixed origin (the test computes its fixes from it) and short
# wall-time periods so the test does not wait long for the flush and the status.
origin:
  from_first_fix: false
  latitude: 41.5            # (deg)
  longitude: -70.6          # (deg)
idle_flush_timeout: 1.0     # (s, wall)
diagnostics_period: 0.5     # (s, wall)
# The test publishes at 10x real time, so 0.5 s of stamps would be 50 ms of wall time: a topic
# lagging that much behind the others would be rejected out of order. 3 s of stamps gives
# 300 ms of wall-time margin on a loaded machine.
nav:
  reorder_window: 3.0       # (s)
