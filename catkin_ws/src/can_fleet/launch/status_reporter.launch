<!-- The vehicle status uplink's reporter. Topics are relative to the including namespace, the
     vehicle's (where can_nav, the iver3 driver and the modem driver run: /auvK in the fleet):
     can_nav/odom, can_nav/status, frontseat/status in; modem/uplink_payload out.
     manager:=NAME loads it as a nodelet into that (running) manager; empty: a plain node. -->
<launch>
  <arg name="vehicle_name"/>
  <!-- The vehicle modem's id: ModemData.src, and what the topside's vehicles list maps. -->
  <arg name="modem_id"/>
  <arg name="dest_modem_id" default="0"/>
  <arg name="period_s" default="1.0"/>
  <arg name="manager" default=""/>

  <node if="$(eval manager != '')" pkg="nodelet" type="nodelet" name="status_reporter"
        args="load can_fleet/StatusReporterNodelet $(arg manager)" output="screen"
        clear_params="true">
    <param name="vehicle_name" type="str" value="$(arg vehicle_name)"/>
    <param name="modem_id" type="int" value="$(arg modem_id)"/>
    <param name="dest_modem_id" type="int" value="$(arg dest_modem_id)"/>
    <param name="period_s" type="double" value="$(arg period_s)"/>
  </node>
  <node unless="$(eval manager != '')" pkg="can_fleet" type="can_fleet_status_reporter"
        name="status_reporter" output="screen" clear_params="true">
    <param name="vehicle_name" type="str" value="$(arg vehicle_name)"/>
    <param name="modem_id" type="int" value="$(arg modem_id)"/>
    <param name="dest_modem_id" type="int" value="$(arg dest_modem_id)"/>
    <param name="period_s" type="double" value="$(arg period_s)"/>
  </node>
</launch>
