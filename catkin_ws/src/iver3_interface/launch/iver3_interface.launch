<!-- Iver3 frontseat driver. use_nodelets:=true loads it into its own manager (a serial driver
     with reconnect loops gets its own manager, STYLE.md pitfall 17). -->
<launch>
  <arg name="port" default="/dev/ttyUSB0"/>
  <arg name="remote_helm_version" default="5"/>
  <arg name="use_nodelets" default="true"/>
  <arg name="manager" default="iver3_manager"/>
  <arg name="config" default="$(find iver3_interface)/config/iver3_interface_default.yaml"/>
  <arg name="overlay" default=""/>

  <node if="$(arg use_nodelets)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager"
        output="screen" respawn="true"/>
  <node if="$(arg use_nodelets)" pkg="nodelet" type="nodelet" name="iver3_driver"
        args="load iver3_interface/Iver3DriverNodelet $(arg manager)" output="screen"
        clear_params="true">
    <rosparam command="load" file="$(arg config)" subst_value="true"/>
    <rosparam if="$(eval overlay != '')" command="load" file="$(arg overlay)" subst_value="true"/>
    <param name="port" value="$(arg port)"/>
    <param name="remote_helm_version" value="$(arg remote_helm_version)"/>
  </node>
  <node unless="$(arg use_nodelets)" pkg="iver3_interface" type="iver3_driver_node"
        name="iver3_driver" output="screen" clear_params="true">
    <rosparam command="load" file="$(arg config)" subst_value="true"/>
    <rosparam if="$(eval overlay != '')" command="load" file="$(arg overlay)" subst_value="true"/>
    <param name="port" value="$(arg port)"/>
    <param name="remote_helm_version" value="$(arg remote_helm_version)"/>
  </node>
</launch>
