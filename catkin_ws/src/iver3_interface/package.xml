<?xml version="1.0"?>
<package format="2">
  <name>iver3_interface</name>
  <version>0.1.0</version>
  <description>OceanServer Iver3 frontseat interface over the Remote Helm serial protocol: a ROS-free protocol library, a driver nodelet and node with a safe backseat helm, and a UVC log decoder. Framing and transports come from marine_io; the frontseat simulator is in can_sim.</description>
  <maintainer email="nav@example.org">CAN-DYN maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>can_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>marine_io</depend>
  <depend>nav_msgs</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>yaml-cpp</depend>
  <exec_depend>message_runtime</exec_depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>rostest</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
