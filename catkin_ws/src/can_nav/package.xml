<?xml version="1.0"?>
<package format="2">
  <name>can_nav</name>
  <version>0.1.0</version>
  <description>CAN-DYN / CAN-KIN delayed-state centralized EKF for OWTT cooperative acoustic navigation: a ROS-free core library (process and observation models, filter) and its YAML configuration.</description>
  <maintainer email="nav@example.org">CAN-DYN maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>eigen</depend>
  <depend>libceres-dev</depend>
  <depend>geographiclib</depend>
  <depend>yaml-cpp</depend>
  <test_depend>rosunit</test_depend>
</package>
