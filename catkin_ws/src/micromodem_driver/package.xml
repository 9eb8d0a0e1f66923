<?xml version="1.0"?>
<package format="2">
  <name>micromodem_driver</name>
  <version>0.1.0</version>
  <description>WHOI Micro-Modem driver: NMEA protocol library, UTC-aligned TDMA, CAN packets, OWTT ranges and range-rate, ship/vehicle nodelet. Framing and transports come from marine_io; the modem and acoustic-channel simulator is in can_sim.</description>
  <maintainer email="nav@example.org">CAN-DYN maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>can_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>marine_io</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>

  <test_depend>roslaunch</test_depend>
  <test_depend>rostest</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
