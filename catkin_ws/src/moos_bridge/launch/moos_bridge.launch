<!-- The MOOS-IvP backseat bridge: can_nav's outputs to NAV_* on a MOOSDB, gated DESIRED_* to
     the iver3 driver's helm/command. Topics are relative to the including namespace, where
     vehicle.launch puts can_nav and the iver3 driver.
     manager:=NAME loads it as a nodelet into that (running) manager; empty: a plain node. -->
<launch>
  <arg name="moos_host" default="localhost"/>
  <arg name="moos_port" default="9000"/>
  <arg name="moos_name" default="can_dyn_bridge"/>
  <!-- MOOS LatOrigin/LongOrigin (deg): must be the mission file's. -->
  <arg name="lat_origin"/>
  <arg name="long_origin"/>
  <arg name="config" default="$(find moos_bridge)/config/moos_bridge_default.yaml"/>
  <arg name="overlay" default=""/>
  <arg name="manager" default=""/>

  <node if="$(eval manager != '')" pkg="nodelet" type="nodelet" name="moos_bridge"
        args="load moos_bridge/MoosBridgeNodelet $(arg manager)" output="screen"
        clear_params="true">
    <rosparam command="load" file="$(arg config)"/>
    <rosparam if="$(eval overlay != '')" command="load" file="$(arg overlay)"/>
    <param name="moos/host" type="str" value="$(arg moos_host)"/>
    <param name="moos/port" type="int" value="$(arg moos_port)"/>
    <param name="moos/name" type="str" value="$(arg moos_name)"/>
    <param name="moos/lat_origin_deg" type="double" value="$(arg lat_origin)"/>
    <param name="moos/long_origin_deg" type="double" value="$(arg long_origin)"/>
  </node>
  <node unless="$(eval manager != '')" pkg="moos_bridge" type="moos_bridge_node"
        name="moos_bridge" output="screen" clear_params="true">
    <rosparam command="load" file="$(arg config)"/>
    <rosparam if="$(eval overlay != '')" command="load" file="$(arg overlay)"/>
    <param name="moos/host" type="str" value="$(arg moos_host)"/>
    <param name="moos/port" type="int" value="$(arg moos_port)"/>
    <param name="moos/name" type="str" value="$(arg moos_name)"/>
    <param name="moos/lat_origin_deg" type="double" value="$(arg lat_origin)"/>
    <param name="moos/long_origin_deg" type="double" value="$(arg long_origin)"/>
  </node>
</launch>
