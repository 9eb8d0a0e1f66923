<?xml version="1.0"?>
<package format="2">
  <name>moos_bridge</name>
  <version>0.1.0</version>
  <description>MOOS-IvP backseat bridge: a ROS-free MOOS V10 client of the MOOSDB wire protocol, a YAML mapping of can_nav's outputs to NAV_* and of gated DESIRED_* to the Iver3 helm, nodelet and node.</description>
  <maintainer email="nav@example.org">CAN-DYN maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>can_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>geographiclib</depend>
  <depend>marine_io</depend>
  <depend>nav_msgs</depend>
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
