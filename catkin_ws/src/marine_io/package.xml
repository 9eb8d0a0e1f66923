<?xml version="1.0"?>
<package format="2">
  <name>marine_io</name>
  <version>0.1.0</version>
  <description>Marine serial I/O shared by the Iver3 and Micro-Modem drivers: a ROS-free library ($...*hh checksum and framing, field reading, the line framer, serial port, pty pair, replay clock and replay transport, the timestamped-log format, civil-time helpers, a JSON line writer, a threaded line link) and a small ROS part (the parameter reader, guarded seconds to ros::Time, the diagnostics builder, the can_msgs/RawSentence topic).</description>
  <maintainer email="nav@example.org">CAN-DYN maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>can_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>roscpp</depend>
  <test_depend>rostest</test_depend>
</package>
