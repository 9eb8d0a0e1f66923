<!-- The driver against the frontseat simulator on a pty: the whole frontseat without hardware.
     autostart:=true starts the simulator's waypoint mission at once. The simulator flies the
     can_nav vehicle model in vehicle_model (an identified model file, or the shipped prior). -->
<launch>
  <arg name="link" default="/tmp/iver3_sim"/>
  <arg name="use_nodelets" default="true"/>
  <arg name="autostart" default="true"/>
  <arg name="sim_config" default="$(find can_sim)/config/frontseat_sim_default.yaml"/>
  <arg name="calibration" default="$(find iver3_interface)/config/calibration_default.yaml"/>
  <arg name="vehicle_model" default="$(find can_nav)/config/remus_prior_model.yaml"/>
  <node pkg="can_sim" type="frontseat_sim" name="frontseat_sim" output="screen"
        args="--link $(arg link) --config $(arg sim_config) --calibration $(arg calibration) --model $(arg vehicle_model) --autostart $(arg autostart)"/>
  <include file="$(find iver3_interface)/launch/iver3_interface.launch">
    <arg name="port" value="$(arg link)"/>
    <arg name="use_nodelets" value="$(arg use_nodelets)"/>
  </include>
</launch>
