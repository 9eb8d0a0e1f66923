<launch>
  <!-- The can_nav estimator. use_nodelets:=true loads it into `manager` (started here unless
       start_manager:=false, e.g. to share the vehicle manager); false runs can_nav_node. -->
  <arg name="name" default="can_nav"/>
  <arg name="use_nodelets" default="false"/>
  <arg name="manager" default="$(arg name)_manager"/>
  <arg name="start_manager" default="true"/>
  <arg name="config" default="$(find can_nav)/config/can_nav_node_default.yaml"/>
  <arg name="nav_config" default="$(find can_nav)/config/nav_default.yaml"/>
  <arg name="model" default="$(find can_nav)/config/remus_prior_model.yaml"/>
  <!-- The shipped prior model navigates best with its own filter overlay (nav_prior_model.yaml;
       the defaults suit identified models): loaded when `model` is that file. '' turns it off. -->
  <arg name="prior_model_file" value="$(find can_nav)/config/remus_prior_model.yaml"/>
  <arg name="model_overlay" default="$(eval find('can_nav') + '/config/nav_prior_model.yaml' if arg('model') == arg('prior_model_file') else '')"/>
  <!-- Optional overlay of node parameters; filter keys go under `nav:` in it. -->
  <arg name="overlay" default=""/>

  <group if="$(arg use_nodelets)">
    <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)"
          args="manager" output="screen"/>
    <node pkg="nodelet" type="nodelet" name="$(arg name)" clear_params="true" output="screen"
          args="load can_nav/NavNodelet $(arg manager)">
      <rosparam command="load" file="$(arg config)"/>
      <rosparam command="load" ns="nav" file="$(arg nav_config)"/>
      <param name="model_file" value="$(arg model)"/>
      <rosparam if="$(eval model_overlay != '')" command="load" file="$(arg model_overlay)"/>
      <rosparam if="$(eval overlay != '')" command="load" file="$(arg overlay)"/>
    </node>
  </group>
  <group unless="$(arg use_nodelets)">
    <node pkg="can_nav" type="can_nav_node" name="$(arg name)" clear_params="true" output="screen">
      <rosparam command="load" file="$(arg config)"/>
      <rosparam command="load" ns="nav" file="$(arg nav_config)"/>
      <param name="model_file" value="$(arg model)"/>
      <rosparam if="$(eval model_overlay != '')" command="load" file="$(arg model_overlay)"/>
      <rosparam if="$(eval overlay != '')" command="load" file="$(arg overlay)"/>
    </node>
  </group>
</launch>
