<launch>
  <!-- One Micro-Modem driver. use_nodelets:=true loads the nodelet into its own manager
       (a crash-prone serial driver should not share a manager with the estimator). -->
  <arg name="role" default="vehicle"/>
  <arg name="name" default="$(arg role)_modem"/>
  <arg name="port" default="/dev/ttyUSB0"/>
  <arg name="use_nodelets" default="false"/>
  <arg name="config" default="$(find micromodem_driver)/config/micromodem_$(arg role)_default.yaml"/>
  <arg name="overlay" default=""/>

  <group if="$(arg use_nodelets)">
    <node pkg="nodelet" type="nodelet" name="$(arg name)_manager" args="manager" output="screen"/>
    <node pkg="nodelet" type="nodelet" name="$(arg name)" clear_params="true" output="screen"
          args="load micromodem_driver/ModemNodelet $(arg name)_manager">
      <rosparam command="load" file="$(arg config)"/>
      <rosparam if="$(eval overlay != '')" command="load" file="$(arg overlay)"/>
      <param name="port" value="$(arg port)"/>
    </node>
  </group>
  <group unless="$(arg use_nodelets)">
    <node pkg="micromodem_driver" type="micromodem_node" name="$(arg name)" clear_params="true"
          output="screen">
      <rosparam command="load" file="$(arg config)"/>
      <rosparam if="$(eval overlay != '')" command="load" file="$(arg overlay)"/>
      <param name="port" value="$(arg port)"/>
    </node>
  </group>
</launch>
