<?xml version="1.0"?>
<package format="2">
  <name>can_bringup</name>
  <version>0.1.0</version>
  <description>Launch files of the CAN-DYN stack (vehicle, ship, bag replay, whole simulated mission with can_sim's simulators) and the system tests: a bag regression against the offline evaluator and a simulated mission against truth.</description>
  <maintainer email="nav@example.org">CAN-DYN maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>can_msgs</depend>
  <depend>can_nav</depend>
  <depend>can_tools</depend>
  <depend>nav_msgs</depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <exec_depend>can_fleet</exec_depend>
  <exec_depend>can_sim</exec_depend>
  <exec_depend>iver3_interface</exec_depend>
  <exec_depend>micromodem_driver</exec_depend>
  <exec_depend>moos_bridge</exec_depend>
  <exec_depend>nodelet</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rviz</exec_depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>rostest</test_depend>
</package>
