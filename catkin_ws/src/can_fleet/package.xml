<?xml version="1.0"?>
<package format="2">
  <name>can_fleet</name>
  <version>0.1.0</version>
  <description>The fleet's status uplink: a ROS-free 32-byte status packet codec, the vehicle's status reporter, and the ship's topside (fixes, fleet summary, rviz markers, diagnostics, MOOS-IvP NODE_REPORTs through moos_bridge's client).</description>
  <maintainer email="nav@example.org">CAN-DYN maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>can_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>geographiclib</depend>
  <depend>iver3_interface</depend>
  <depend>marine_io</depend>
  <depend>moos_bridge</depend>
  <depend>nav_msgs</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>visualization_msgs</depend>

  <exec_depend>rviz</exec_depend>

  <test_depend>roslaunch</test_depend>
  <test_depend>rostest</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
