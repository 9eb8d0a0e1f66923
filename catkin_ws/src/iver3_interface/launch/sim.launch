<!-- The driver against the frontseat simulator on a pty: the whole frontseat without hardware.
     autostart:=true starts the simulator's waypoint mission at once. -->
<launch>
  <arg name="link" default="/tmp/iver3_sim"/>
  <arg name="use_nodelets" default="true"/>
  <arg name="autostart" default="true"/>
  <arg name="sim_config" default="$(find iver3_interface)/config/frontseat_sim_default.yaml"/>
  <arg name="calibration" default="$(find iver3_interface)/config/calibration_default.yaml"/>
  <node pkg="iver3_interface" type="frontseat_sim" name="frontseat_sim" output="screen"
        args="--link $(arg link) --config $(arg sim_config) --calibration $(arg calibration) --autostart $(arg autostart)"/>
  <include file="$(find iver3_interface)/launch/iver3_interface.launch">
    <arg name="port" value="$(arg link)"/>
    <arg name="use_nodelets" value="$(arg use_nodelets)"/>
  </include>
</launch>
