<?xml version="1.0"?>
<package format="2">
  <name>can_nav</name>
  <version>0.1.0</version>
  <description>CAN-DYN / CAN-KIN delayed-state centralized EKF for OWTT cooperative acoustic navigation: a ROS-free core library (process and observation models, filter) and its YAML configuration, and the ROS nodelet and node around it.</description>
  <maintainer email="nav@example.org">CAN-DYN maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>eigen</depend>
  <depend>libceres-dev</depend>
  <depend>geographiclib</depend>
  <depend>yaml-cpp</depend>
  <depend>can_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>marine_io</depend>
  <depend>nav_msgs</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>visualization_msgs</depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
