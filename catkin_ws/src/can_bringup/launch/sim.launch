<!-- A whole simulated mission, no hardware, in real (wall) time (the simulators are can_sim's):
     - frontseat_sim_node: the Iver3 UVC on a pty, flying its waypoint mission (autostart) with
       can_nav's dynamic model, publishing the true state (sim/vehicle/truth, and
       sim/modem_2/fix for the channel);
     - modem_sim: the ship and vehicle modems on ptys with the acoustic channel between
       sim/modem_1/fix and sim/modem_2/fix;
     - ship_sim: the ship on its track: true position to modem_sim, 1.5 m GPS on ship/gps/fix;
     - ship.launch (ns ship): the ship's modem driver, GPS from ship/gps/fix;
     - vehicle.launch: the vehicle's drivers and can_nav, ship GPS from ship/gps/fix.
     The pty paths default to names unique to this launch ($(anon ...)), so two runs on one
     machine do not collide. can_nav's map origin is the simulator's origin, so can_nav/odom and
     sim/vehicle/truth share the map frame.
     moos:=true moos_port:=P connects the vehicle's MOOS-IvP bridge to a MOOSDB the user started
     at localhost:P; the MOOS origin is the simulator's, so NAV_X/NAV_Y are east/north in the
     sim's map frame (up to the MOOS grid's approximation, centimetres here). -->
<launch>
  <arg name="run_id" default="$(anon can_sim)"/>
  <arg name="link_dir" default="/tmp"/>
  <arg name="iver3_link" default="$(arg link_dir)/$(arg run_id)_iver3"/>
  <arg name="ship_modem_link" default="$(arg link_dir)/$(arg run_id)_ship_modem"/>
  <arg name="vehicle_modem_link" default="$(arg link_dir)/$(arg run_id)_vehicle_modem"/>
  <!-- The simulated world. origin_lat/lon must be sim_config's origin (frontseat_sim_default:
       41.5, -70.6); the ship track's origin is set to it too. -->
  <arg name="sim_config" default="$(find can_sim)/config/frontseat_sim_default.yaml"/>
  <arg name="calibration" default="$(find iver3_interface)/config/calibration_default.yaml"/>
  <arg name="sim_model" default="$(find can_nav)/config/remus_prior_model.yaml"/>
  <arg name="origin_lat" default="41.5"/>
  <arg name="origin_lon" default="-70.6"/>
  <arg name="ship_config" default="$(find can_sim)/config/ship_sim_default.yaml"/>
  <arg name="modem_sim_config" default="$(find can_sim)/config/modem_sim_default.yaml"/>
  <arg name="modem_sim_seed" default="1"/>
  <!-- Seconds from a packet's arrival (TOA) to the modem reporting it. A real Micromodem reports
       a CAN packet once it has decoded the whole frame, seconds after its TOA; can_nav then
       fuses the range late (nav/max_input_delay_s). 3 s exercises that path. -->
  <arg name="modem_processing_delay" default="3.0"/>
  <!-- The vehicle stack. -->
  <arg name="standalone" default="false"/>
  <arg name="estimator" default="can_dyn"/>
  <arg name="model" default="$(find can_nav)/config/remus_prior_model.yaml"/>
  <arg name="nav_overlay" default="$(find can_bringup)/config/can_nav_vehicle.yaml"/>
  <arg name="gui" default="false"/>
  <arg name="rviz_config" default="$(find can_bringup)/rviz/can_nav.rviz"/>
  <arg name="moos" default="false"/>
  <arg name="moos_port" default="9000"/>
  <arg name="moos_config" default="$(find moos_bridge)/config/moos_bridge_default.yaml"/>

  <node pkg="can_sim" type="frontseat_sim_node" name="frontseat_sim" output="screen"
        required="true"
        args="--link $(arg iver3_link) --config $(arg sim_config) --calibration $(arg calibration) --model $(arg sim_model) --autostart true">
    <param name="map_origin/latitude_deg" value="$(arg origin_lat)"/>
    <param name="map_origin/longitude_deg" value="$(arg origin_lon)"/>
    <param name="modem_id" value="2"/>
    <param name="truth_period_s" value="0.1"/>
  </node>

  <node pkg="can_sim" type="modem_sim" name="modem_sim" clear_params="true"
        output="screen" required="true">
    <rosparam command="load" file="$(arg modem_sim_config)"/>
    <rosparam subst_value="true">
      modems:
        - {id: 1, link: $(arg ship_modem_link), clock_mode: 3, clock_offset_s: 0, cst_version: 6}
        - {id: 2, link: $(arg vehicle_modem_link), clock_mode: 3, clock_offset_s: 0, cst_version: 6}
      seed: $(arg modem_sim_seed)
      processing_delay_s: $(arg modem_processing_delay)
    </rosparam>
  </node>

  <node pkg="can_sim" type="ship_sim_node" name="ship_sim" clear_params="true"
        output="screen" required="true">
    <rosparam command="load" file="$(arg ship_config)"/>
    <param name="origin/latitude_deg" value="$(arg origin_lat)"/>
    <param name="origin/longitude_deg" value="$(arg origin_lon)"/>
    <param name="modem_id" value="1"/>
    <remap from="gps/fix" to="ship/gps/fix"/>
  </node>

  <group ns="ship">
    <include file="$(find can_bringup)/launch/ship.launch">
      <arg name="port" value="$(arg ship_modem_link)"/>
    </include>
  </group>

  <include file="$(find can_bringup)/launch/vehicle.launch">
    <arg name="standalone" value="$(arg standalone)"/>
    <arg name="iver3_port" value="$(arg iver3_link)"/>
    <arg name="modem_port" value="$(arg vehicle_modem_link)"/>
    <arg name="estimator" value="$(arg estimator)"/>
    <arg name="model" value="$(arg model)"/>
    <arg name="nav_overlay" value="$(arg nav_overlay)"/>
    <arg name="ship_fix_topic" value="/ship/gps/fix"/>
    <arg name="origin_lat" value="$(arg origin_lat)"/>
    <arg name="origin_lon" value="$(arg origin_lon)"/>
    <arg name="moos" value="$(arg moos)"/>
    <arg name="moos_port" value="$(arg moos_port)"/>
    <arg name="moos_config" value="$(arg moos_config)"/>
  </include>

  <node if="$(arg gui)" pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_config)"/>
</launch>
