# Overlay (roslaunch can_nav can_nav.launch overlay:=...) that trades reorder margin for
# range -> odometry latency. The reorder buffer holds every input until one stamped
# reorder_window later has arrived, so a range reaches ~odom about reorder_window (of message
# time) after it arrives. Use it only when every input, the OWTT range included, reaches the
# node less than reorder_window after its stamp (its TOA for a range): later ones are rejected
# as out_of_order. A modem that reports a range a second after its TOA needs the default 0.5 s
# or more. README.md has the measured effect.
nav:
  reorder_window: 0.1       # online reorder buffer (s); nav_default.yaml has 0.5
