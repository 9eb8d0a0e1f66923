<launch>
  <!-- Simulator + ship driver + vehicle driver. Publish NavSatFix on
       sim/modem_1/fix (ship, also remapped to the ship driver's gps/fix) and sim/modem_2/fix. -->
  <arg name="use_nodelets" default="true"/>
  <node pkg="can_sim" type="modem_sim" name="modem_sim" clear_params="true" output="screen">
    <rosparam command="load" file="$(find can_sim)/config/modem_sim_default.yaml"/>
  </node>
  <group ns="ship">
    <include file="$(find micromodem_driver)/launch/micromodem.launch">
      <arg name="role" value="ship"/>
      <arg name="port" value="/tmp/micromodem_sim_ship"/>
      <arg name="use_nodelets" value="false"/>
    </include>
  </group>
  <group ns="vehicle">
    <include file="$(find micromodem_driver)/launch/micromodem.launch">
      <arg name="role" value="vehicle"/>
      <arg name="port" value="/tmp/micromodem_sim_vehicle"/>
      <arg name="use_nodelets" value="$(arg use_nodelets)"/>
    </include>
  </group>
</launch>
