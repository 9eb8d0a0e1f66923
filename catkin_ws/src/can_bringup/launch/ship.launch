<!-- The ship side: the Micro-Modem driver in the ship role. Every TDMA cycle it broadcasts CAN
     packets carrying the time of launch and the ship's position, taken from its GPS input
     gps/fix (sensor_msgs/NavSatFix; gps_topic remaps it, e.g. to a GPS driver's fix topic).
     Run it in the ship's own namespace or on the ship's computer: its gps/fix must not be the
     vehicle's. -->
<launch>
  <arg name="port" default="/dev/ttyUSB0"/>
  <arg name="gps_topic" default="gps/fix"/>
  <arg name="use_nodelets" default="false"/>
  <arg name="config" default="$(find micromodem_driver)/config/micromodem_ship_default.yaml"/>
  <arg name="overlay" default=""/>

  <remap from="gps/fix" to="$(arg gps_topic)"/>
  <include file="$(find micromodem_driver)/launch/micromodem.launch">
    <arg name="role" value="ship"/>
    <arg name="name" value="ship_modem"/>
    <arg name="port" value="$(arg port)"/>
    <arg name="use_nodelets" value="$(arg use_nodelets)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="overlay" value="$(arg overlay)"/>
  </include>
</launch>
