<?xml version="1.0"?>
<package format="2">
  <name>can_sim</name>
  <version>0.1.0</version>
  <description>Simulators of the CAN-DYN stack, for tests and demos without hardware: the Iver3 frontseat (UVC Remote Helm on a pty) flying the can_nav dynamic vehicle model, the Micro-Modems and the acoustic channel between them (ptys), and the surface ship on its track with a noisy GPS. ROS-free cores, thin ROS nodes, and the tests that run the drivers against them.</description>
  <maintainer email="nav@example.org">CAN-DYN maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>can_nav</depend>
  <depend>iver3_interface</depend>
  <depend>marine_io</depend>
  <depend>micromodem_driver</depend>
  <depend>nav_msgs</depend>
  <depend>roscpp</depend>
  <depend>roslib</depend>
  <depend>sensor_msgs</depend>
  <depend>yaml-cpp</depend>
  <exec_depend>nodelet</exec_depend>
  <test_depend>can_msgs</test_depend>
  <test_depend>diagnostic_msgs</test_depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>rostest</test_depend>
</package>
