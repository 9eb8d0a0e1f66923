<!-- One vehicle of fleet_sim.launch, auvK (K = arg k, 1-8, modem id K + 1), in namespace auvK:
     its frontseat simulator (the default mission moved offset_east_step_m * (K - 1) east, truth
     on auvK/sim/vehicle/truth in the shared map frame, its modem's true position on
     /sim/modem_<id>/fix for modem_sim), its modem in modem_sim's map of modems, and its stack
     (vehicle.launch: drivers and can_nav, outputs auvK/can_nav/odom and auvK/can_nav/fix).
     fleet_sim.launch includes it with pass_all_args; every argument below comes from there. It
     is not a .launch file since it cannot be launched (nor checked) alone: the check of
     fleet_sim.launch goes through it. -->
<launch>
  <arg name="k"/>
  <arg name="fleet_ids"/>
  <arg name="cycle_s"/>
  <arg name="run_id"/>
  <arg name="link_dir"/>
  <arg name="origin_lat"/>
  <arg name="origin_lon"/>
  <arg name="sim_config"/>
  <arg name="calibration"/>
  <arg name="sim_model"/>
  <arg name="offset_east_step_m"/>
  <arg name="standalone"/>
  <arg name="estimator"/>
  <arg name="model"/>
  <arg name="nav_overlay"/>
  <arg name="topside"/>

  <arg name="name" value="auv$(arg k)"/>
  <arg name="modem_id" value="$(eval int(k) + 1)"/>
  <arg name="iver3_link" value="$(arg link_dir)/$(arg run_id)_$(arg name)_iver3"/>
  <arg name="modem_link" value="$(arg link_dir)/$(arg run_id)_$(arg name)_modem"/>
  <arg name="offset_east_m" value="$(eval (int(k) - 1) * float(offset_east_step_m))"/>

  <rosparam param="/modem_sim/modems/$(arg name)" subst_value="true">
    {id: $(arg modem_id), link: $(arg modem_link), clock_mode: 3, clock_offset_s: 0, cst_version: 6}
  </rosparam>

  <group ns="$(arg name)">
    <node pkg="can_sim" type="frontseat_sim_node" name="frontseat_sim" output="screen"
          required="true"
          args="--link $(arg iver3_link) --config $(arg sim_config) --calibration $(arg calibration) --model $(arg sim_model) --autostart true --offset-east-m $(arg offset_east_m)">
      <param name="map_origin/latitude_deg" value="$(arg origin_lat)"/>
      <param name="map_origin/longitude_deg" value="$(arg origin_lon)"/>
      <param name="modem_id" value="$(arg modem_id)"/>
      <param name="child_frame_id" value="$(arg name)/sim_base_link"/>
      <param name="truth_period_s" value="0.1"/>
      <!-- The channel simulator is the fleet's, outside this namespace. -->
      <remap from="sim/modem_$(arg modem_id)/fix" to="/sim/modem_$(arg modem_id)/fix"/>
    </node>

    <include file="$(find can_bringup)/launch/vehicle.launch">
      <arg name="standalone" value="$(arg standalone)"/>
      <arg name="iver3_port" value="$(arg iver3_link)"/>
      <arg name="modem_port" value="$(arg modem_link)"/>
      <arg name="estimator" value="$(arg estimator)"/>
      <arg name="model" value="$(arg model)"/>
      <arg name="nav_overlay" value="$(arg nav_overlay)"/>
      <arg name="ship_fix_topic" value="/ship/gps/fix"/>
      <arg name="origin_lat" value="$(arg origin_lat)"/>
      <arg name="origin_lon" value="$(arg origin_lon)"/>
    </include>
    <!-- After vehicle.launch's files, so these win: this vehicle's modem id in the fleet's TDMA
         plan, and tf frames of its own in the shared map. -->
    <param name="vehicle_modem/modem_id" value="$(arg modem_id)"/>
    <rosparam param="vehicle_modem/nvram" subst_value="true">
      ["SRC,$(arg modem_id)", "SNV,1", "CST,1", "XST,1", "REV,1", "TOA,0"]
    </rosparam>
    <rosparam param="vehicle_modem/tdma/vehicle_ids" subst_value="true">$(arg fleet_ids)</rosparam>
    <param name="vehicle_modem/tdma/cycle_s" value="$(arg cycle_s)"/>
    <param name="vehicle_modem/frame_id" value="$(arg name)/vehicle_modem"/>
    <param name="can_nav/base_frame_id" value="$(arg name)/base_link"/>

    <!-- can_fleet's status packet into this vehicle's uplink slot. -->
    <include if="$(arg topside)" file="$(find can_fleet)/launch/status_reporter.launch">
      <arg name="vehicle_name" value="$(arg name)"/>
      <arg name="modem_id" value="$(arg modem_id)"/>
    </include>
  </group>
</launch>
