# nav_test_overlay.yaml with the node parameters' names from before they carried their unit:
# can_nav_node must still read them (with a warning naming the new keys), and nav_node.test
# runs the whole rostest on it. Without the old names read, the fixed origin below is missing
# and the node refuses to start.
origin:
  from_first_fix: false
  latitude: 41.5
  longitude: -70.6
idle_flush_timeout: 1.0
diagnostics_period: 0.5
# A cast that is not there: a warning, and the ranges keep their own speed (the test checks).
sound_speed_profile_file: "no_such_cast/sound_speed_profile.csv"
