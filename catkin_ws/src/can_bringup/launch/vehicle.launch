<!-- The vehicle's backseat: Iver3 frontseat driver, Micro-Modem driver (role vehicle) and the
     can_nav estimator. By default all three are nodelets in ONE manager, so the drivers'
     messages reach the estimator as shared pointers; standalone:=true runs each as its own
     node instead (a driver crash then cannot take the estimator with it).

     Topic wiring: all three live in this launch file's namespace. The drivers publish
     actuators, imu/data, depth, gps/fix (iver3_interface) and owtt (micromodem_driver) relative
     to it, which are exactly can_nav's input names. can_nav's ship GPS input ship/fix is
     remapped to ship_fix_topic. Outputs: can_nav/odom, can_nav/ship/odom, can_nav/fix, ...

     moos:=true adds the MOOS-IvP bridge (moos_bridge, in the same manager): can_nav's outputs
     to NAV_* on the MOOSDB at moos_host:moos_port, and DESIRED_* (gated by IVPHELM_STATE) to
     helm/command of the iver3 driver. The MOOS origin (moos_lat_origin, moos_long_origin, the
     mission's LatOrigin/LongOrigin) defaults to origin_lat/origin_lon; one of them is required. -->
<launch>
  <arg name="standalone" default="false"/>
  <arg name="manager" default="vehicle_manager"/>
  <!-- Serial ports (or pty symlinks of the simulators). -->
  <arg name="iver3_port" default="/dev/ttyUSB0"/>
  <arg name="remote_helm_version" default="5"/>
  <arg name="modem_port" default="/dev/ttyUSB1"/>
  <!-- Estimator: variant (can_dyn | can_kin | can_kin_dvl | can_dyn_dvl | dr) and model file. -->
  <arg name="estimator" default="can_dyn"/>
  <arg name="model" default="$(find can_nav)/config/remus_prior_model.yaml"/>
  <!-- ship_gps: the ship's GPS on ship_fix_topic; packet: the position in each CAN packet. -->
  <arg name="ship_position_source" default="ship_gps"/>
  <arg name="ship_fix_topic" default="ship/fix"/>
  <!-- Geodetic origin of can_nav's map frame (deg); empty: the first GPS fix. -->
  <arg name="origin_lat" default=""/>
  <arg name="origin_lon" default=""/>
  <!-- Configuration files: each package's defaults, plus optional overlays. -->
  <arg name="iver3_config" default="$(find iver3_interface)/config/iver3_interface_default.yaml"/>
  <arg name="iver3_overlay" default=""/>
  <arg name="modem_config" default="$(find micromodem_driver)/config/micromodem_vehicle_default.yaml"/>
  <arg name="modem_overlay" default=""/>
  <arg name="nav_node_config" default="$(find can_nav)/config/can_nav_node_default.yaml"/>
  <arg name="nav_config" default="$(find can_nav)/config/nav_default.yaml"/>
  <arg name="nav_overlay" default="$(find can_bringup)/config/can_nav_vehicle.yaml"/>
  <!-- MOOS-IvP backseat bridge. -->
  <arg name="moos" default="false"/>
  <arg name="moos_host" default="localhost"/>
  <arg name="moos_port" default="9000"/>
  <arg name="moos_name" default="can_dyn_bridge"/>
  <arg name="moos_lat_origin" default="$(arg origin_lat)"/>
  <arg name="moos_long_origin" default="$(arg origin_lon)"/>
  <arg name="moos_config" default="$(find moos_bridge)/config/moos_bridge_default.yaml"/>
  <arg name="moos_overlay" default=""/>

  <arg name="use_nodelets" value="$(eval not standalone)"/>
  <node if="$(arg use_nodelets)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager"
        output="screen" required="true"/>

  <!-- Iver3 frontseat driver. -->
  <node if="$(arg use_nodelets)" pkg="nodelet" type="nodelet" name="iver3_driver"
        args="load iver3_interface/Iver3DriverNodelet $(arg manager)" output="screen"
        clear_params="true">
    <rosparam command="load" file="$(arg iver3_config)" subst_value="true"/>
    <rosparam if="$(eval iver3_overlay != '')" command="load" file="$(arg iver3_overlay)"
              subst_value="true"/>
    <param name="port" value="$(arg iver3_port)"/>
    <param name="remote_helm_version" value="$(arg remote_helm_version)"/>
  </node>
  <node unless="$(arg use_nodelets)" pkg="iver3_interface" type="iver3_driver_node"
        name="iver3_driver" output="screen" clear_params="true">
    <rosparam command="load" file="$(arg iver3_config)" subst_value="true"/>
    <rosparam if="$(eval iver3_overlay != '')" command="load" file="$(arg iver3_overlay)"
              subst_value="true"/>
    <param name="port" value="$(arg iver3_port)"/>
    <param name="remote_helm_version" value="$(arg remote_helm_version)"/>
  </node>

  <!-- Micro-Modem driver, vehicle role: OWTT ranges on owtt. -->
  <node if="$(arg use_nodelets)" pkg="nodelet" type="nodelet" name="vehicle_modem"
        args="load micromodem_driver/ModemNodelet $(arg manager)" output="screen"
        clear_params="true">
    <rosparam command="load" file="$(arg modem_config)"/>
    <rosparam if="$(eval modem_overlay != '')" command="load" file="$(arg modem_overlay)"/>
    <param name="role" value="vehicle"/>
    <param name="port" value="$(arg modem_port)"/>
  </node>
  <node unless="$(arg use_nodelets)" pkg="micromodem_driver" type="micromodem_node"
        name="vehicle_modem" output="screen" clear_params="true">
    <rosparam command="load" file="$(arg modem_config)"/>
    <rosparam if="$(eval modem_overlay != '')" command="load" file="$(arg modem_overlay)"/>
    <param name="role" value="vehicle"/>
    <param name="port" value="$(arg modem_port)"/>
  </node>

  <!-- The estimator, through can_nav's own launch file (into the shared manager). -->
  <remap from="ship/fix" to="$(arg ship_fix_topic)"/>
  <include file="$(find can_nav)/launch/can_nav.launch">
    <arg name="use_nodelets" value="$(arg use_nodelets)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="start_manager" value="false"/>
    <arg name="config" value="$(arg nav_node_config)"/>
    <arg name="nav_config" value="$(arg nav_config)"/>
    <arg name="model" value="$(arg model)"/>
    <arg name="overlay" value="$(arg nav_overlay)"/>
  </include>
  <!-- Set after can_nav.launch's files (later declarations win; clear_params runs before any
       parameter is set), so these arguments override the files. -->
  <param name="can_nav/nav/estimator" value="$(arg estimator)"/>
  <param name="can_nav/nav/ship_position_source" value="$(arg ship_position_source)"/>
  <group if="$(eval origin_lat != '' and origin_lon != '')">
    <param name="can_nav/origin/from_first_fix" value="false"/>
    <param name="can_nav/origin/latitude_deg" value="$(arg origin_lat)"/>
    <param name="can_nav/origin/longitude_deg" value="$(arg origin_lon)"/>
  </group>

  <group if="$(arg moos)">
    <include if="$(arg use_nodelets)" file="$(find moos_bridge)/launch/moos_bridge.launch">
      <arg name="moos_host" value="$(arg moos_host)"/>
      <arg name="moos_port" value="$(arg moos_port)"/>
      <arg name="moos_name" value="$(arg moos_name)"/>
      <arg name="lat_origin" value="$(arg moos_lat_origin)"/>
      <arg name="long_origin" value="$(arg moos_long_origin)"/>
      <arg name="config" value="$(arg moos_config)"/>
      <arg name="overlay" value="$(arg moos_overlay)"/>
      <arg name="manager" value="$(arg manager)"/>
    </include>
    <include unless="$(arg use_nodelets)" file="$(find moos_bridge)/launch/moos_bridge.launch">
      <arg name="moos_host" value="$(arg moos_host)"/>
      <arg name="moos_port" value="$(arg moos_port)"/>
      <arg name="moos_name" value="$(arg moos_name)"/>
      <arg name="lat_origin" value="$(arg moos_lat_origin)"/>
      <arg name="long_origin" value="$(arg moos_long_origin)"/>
      <arg name="config" value="$(arg moos_config)"/>
      <arg name="overlay" value="$(arg moos_overlay)"/>
    </include>
  </group>
</launch>
