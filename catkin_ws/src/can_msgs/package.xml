<?xml version="1.0"?>
<package format="2">
  <name>can_msgs</name>
  <version>0.1.0</version>
  <description>Messages shared by the CAN-DYN navigation packages: OWTT ranges, actuators, depth, DVL, filter innovations and status, and the backseat helm command.</description>
  <maintainer email="nav@example.org">CAN-DYN maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
