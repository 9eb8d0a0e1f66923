<!-- The ship's topside. Topics are relative to the including namespace, the ship's (/ship):
     modem/uplink in; topside/<name>/fix, topside/summary, topside/markers and /diagnostics out.
     topside_moos:=true also posts a NODE_REPORT per vehicle and report to the MOOSDB already
     running at localhost:topside_moos_port. gui:=true starts rviz with the topside view. -->
<launch>
  <!-- name:modem_id, comma separated -->
  <arg name="vehicles" default="auv1:2,auv2:3,auv3:4"/>
  <arg name="cycle_s" default="30.0"/>
  <arg name="stale_cycles" default="2"/>
  <!-- The map frame's origin (deg): the vehicles' can_nav origin (the simulator's by default). -->
  <arg name="origin_lat" default="41.5"/>
  <arg name="origin_lon" default="-70.6"/>
  <arg name="topside_moos" default="false"/>
  <arg name="topside_moos_port" default="9000"/>
  <!-- MOOS LatOrigin/LongOrigin (deg) of the X/Y grid: the mission file's. -->
  <arg name="moos_lat_origin" default="$(arg origin_lat)"/>
  <arg name="moos_lon_origin" default="$(arg origin_lon)"/>
  <arg name="gui" default="false"/>

  <node pkg="can_fleet" type="can_fleet_topside" name="topside" output="screen"
        clear_params="true">
    <param name="vehicles" type="str" value="$(arg vehicles)"/>
    <param name="cycle_s" type="double" value="$(arg cycle_s)"/>
    <param name="stale_cycles" type="int" value="$(arg stale_cycles)"/>
    <param name="origin_lat_deg" type="double" value="$(arg origin_lat)"/>
    <param name="origin_lon_deg" type="double" value="$(arg origin_lon)"/>
    <param name="moos/enabled" type="bool" value="$(arg topside_moos)"/>
    <param name="moos/port" type="int" value="$(arg topside_moos_port)"/>
    <param name="moos/lat_origin_deg" type="double" value="$(arg moos_lat_origin)"/>
    <param name="moos/lon_origin_deg" type="double" value="$(arg moos_lon_origin)"/>
  </node>
  <node if="$(arg gui)" pkg="rviz" type="rviz" name="topside_rviz"
        args="-d $(find can_fleet)/rviz/topside.rviz"/>
</launch>
