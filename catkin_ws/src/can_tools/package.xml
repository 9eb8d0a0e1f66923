<?xml version="1.0"?>
<package format="2">
  <name>can_tools</name>
  <version>0.1.0</version>
  <description>Offline tools for CAN-DYN: dive reading, estimator evaluation against truth, comparison tables and figures (OpenCV).</description>
  <maintainer email="nav@example.org">CAN-DYN maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>can_msgs</depend>
  <depend>can_nav</depend>
  <depend>marine_io</depend>
  <depend>libceres-dev</depend>
  <depend>libopencv-dev</depend>
  <depend>zlib</depend>
  <depend>rosbag</depend>
  <depend>sensor_msgs</depend>
  <depend>yaml-cpp</depend>
  <test_depend>rosunit</test_depend>
</package>
