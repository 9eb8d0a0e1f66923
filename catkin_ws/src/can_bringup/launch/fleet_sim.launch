<!-- The ship and a fleet of N simulated vehicles (vehicles:=N, 1-8), no hardware, in real (wall)
     time; sim.launch is the one-vehicle case with its topics outside any namespace.
     - modem_sim: the ship's modem (id 1) and each vehicle's (auvK: K + 1) on ptys, one channel;
       every ship broadcast reaches every vehicle with its own travel time and losses;
     - ship_sim: the ship on its track (/sim/modem_1/fix, GPS on /ship/gps/fix);
     - /ship: the ship's modem driver (ship.launch), uplinks on /ship/modem/uplink;
     - auvK (include/fleet_vehicle.launch.xml, K = 1..N): frontseat simulator, drivers and can_nav; outputs
       /auvK/can_nav/odom and /auvK/can_nav/fix, truth /auvK/sim/vehicle/truth, all in the
       shared map frame at the simulator's origin. auvK flies the default mission moved
       (K - 1) * offset_east_step_m east, so the tracks differ and never cross.
     The TDMA plan (micromodem_driver README, "Fleet plan"): 3 CAN slots and one 5 s status
     uplink slot per vehicle. cycle_s defaults to 30 s up to 3 vehicles, else 5 s per slot.
     can_fleet: a status reporter per vehicle and the topside in /ship (topside:=false leaves
     them out; topside_moos:=true topside_moos_port:=P posts NODE_REPORTs to the ship MOOSDB). -->
<launch>
  <arg name="vehicles" default="3"/>
  <arg name="cycle_s" default="$(eval 30 if int(vehicles) &lt;= 3 else 5 * (3 + int(vehicles)))"/>
  <arg name="offset_east_step_m" default="150.0"/>
  <arg name="run_id" default="$(anon can_fleet)"/>
  <arg name="link_dir" default="/tmp"/>
  <arg name="ship_modem_link" default="$(arg link_dir)/$(arg run_id)_ship_modem"/>
  <!-- The simulated world, as in sim.launch. -->
  <arg name="sim_config" default="$(find can_sim)/config/frontseat_sim_default.yaml"/>
  <arg name="calibration" default="$(find iver3_interface)/config/calibration_default.yaml"/>
  <arg name="sim_model" default="$(find can_nav)/config/remus_prior_model.yaml"/>
  <arg name="origin_lat" default="41.5"/>
  <arg name="origin_lon" default="-70.6"/>
  <arg name="ship_config" default="$(find can_sim)/config/ship_sim_default.yaml"/>
  <arg name="modem_sim_seed" default="1"/>
  <arg name="modem_processing_delay" default="3.0"/>
  <arg name="loss_probability" default="0.0"/>
  <!-- Each vehicle's stack. -->
  <arg name="standalone" default="false"/>
  <arg name="estimator" default="can_dyn"/>
  <arg name="model" default="$(find can_nav)/config/remus_prior_model.yaml"/>
  <arg name="nav_overlay" default="$(find can_bringup)/config/can_nav_vehicle.yaml"/>
  <!-- The ship's view of the fleet (package can_fleet). -->
  <arg name="topside" default="true"/>
  <arg name="topside_moos" default="false"/>
  <arg name="topside_moos_port" default="9000"/>
  <arg name="gui" default="false"/>

  <arg name="vehicles_ok" value="$(eval 1 &lt;= int(vehicles) &lt;= 8)"/>
  <param unless="$(arg vehicles_ok)" name="fleet_sim_vehicles_must_be_1_to_8"
         command="sh -c 'echo fleet_sim.launch: vehicles:=$(arg vehicles) refused, 1 to 8 are supported 1&gt;&amp;2; exit 1'"/>
  <!-- Modem ids of auv1..auvN, and name:id pairs for the topside. -->
  <arg name="fleet_ids" value="$(eval str([2, 3, 4, 5, 6, 7, 8, 9][:int(vehicles)]))"/>
  <arg name="fleet_names"
       value="$(eval ','.join('auv1:2,auv2:3,auv3:4,auv4:5,auv5:6,auv6:7,auv7:8,auv8:9'.split(',')[:int(vehicles)]))"/>

  <!-- Its modems: the ship's here, each vehicle's from fleet_vehicle.launch (a map, by name). -->
  <node pkg="can_sim" type="modem_sim" name="modem_sim" clear_params="true" output="screen"
        required="true">
    <rosparam subst_value="true">
      modems:
        ship: {id: 1, link: $(arg ship_modem_link), clock_mode: 3, clock_offset_s: 0, cst_version: 6}
      seed: $(arg modem_sim_seed)
      processing_delay_s: $(arg modem_processing_delay)
      loss_probability: $(arg loss_probability)
    </rosparam>
  </node>

  <node pkg="can_sim" type="ship_sim_node" name="ship_sim" clear_params="true" output="screen"
        required="true">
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
    <rosparam param="ship_modem/tdma/vehicle_ids" subst_value="true">$(arg fleet_ids)</rosparam>
    <param name="ship_modem/tdma/cycle_s" value="$(arg cycle_s)"/>
    <include if="$(arg topside)" file="$(find can_fleet)/launch/topside.launch">
      <arg name="vehicles" value="$(arg fleet_names)"/>
      <arg name="cycle_s" value="$(arg cycle_s)"/>
      <arg name="origin_lat" value="$(arg origin_lat)"/>
      <arg name="origin_lon" value="$(arg origin_lon)"/>
      <arg name="topside_moos" value="$(arg topside_moos)"/>
      <arg name="topside_moos_port" value="$(arg topside_moos_port)"/>
      <arg name="gui" value="$(arg gui)"/>
    </include>
  </group>

  <!-- roslaunch has no loop: one guarded include per possible vehicle. -->
  <include if="$(eval int(vehicles) &gt;= 1)" file="$(find can_bringup)/launch/include/fleet_vehicle.launch.xml" pass_all_args="true"><arg name="k" value="1"/></include>
  <include if="$(eval int(vehicles) &gt;= 2)" file="$(find can_bringup)/launch/include/fleet_vehicle.launch.xml" pass_all_args="true"><arg name="k" value="2"/></include>
  <include if="$(eval int(vehicles) &gt;= 3)" file="$(find can_bringup)/launch/include/fleet_vehicle.launch.xml" pass_all_args="true"><arg name="k" value="3"/></include>
  <include if="$(eval int(vehicles) &gt;= 4)" file="$(find can_bringup)/launch/include/fleet_vehicle.launch.xml" pass_all_args="true"><arg name="k" value="4"/></include>
  <include if="$(eval int(vehicles) &gt;= 5)" file="$(find can_bringup)/launch/include/fleet_vehicle.launch.xml" pass_all_args="true"><arg name="k" value="5"/></include>
  <include if="$(eval int(vehicles) &gt;= 6)" file="$(find can_bringup)/launch/include/fleet_vehicle.launch.xml" pass_all_args="true"><arg name="k" value="6"/></include>
  <include if="$(eval int(vehicles) &gt;= 7)" file="$(find can_bringup)/launch/include/fleet_vehicle.launch.xml" pass_all_args="true"><arg name="k" value="7"/></include>
  <include if="$(eval int(vehicles) &gt;= 8)" file="$(find can_bringup)/launch/include/fleet_vehicle.launch.xml" pass_all_args="true"><arg name="k" value="8"/></include>
</launch>
