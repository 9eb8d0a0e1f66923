<!-- Navigate a recorded bag: rosbag play (with /clock) into can_nav, under /use_sim_time.
     The bag holds can_nav's input topics in the root namespace (what can_tools' import writes
     from a dive folder, see can_tools/README.md, or a recording of the vehicle stack's
     inputs). The launch ENDS when the bag has played: the player is required,
     and it waits `tail` seconds of wall time after the last message so that can_nav flushes
     its reorder buffer (after its idle_flush_timeout_s, 2 s of wall time by default) and its last
     outputs are published and recorded before everything is torn down.

     roslaunch can_bringup replay.launch bag:=dive.bag [rate:=10] [gui:=true] [record:=out.bag]
         [estimator:=can_dyn] [model:=MODEL.yaml] [start:=S] [duration:=S] [tail:=S] -->
<launch>
  <arg name="bag"/>
  <arg name="rate" default="1"/>
  <arg name="start" default="0"/>
  <!-- Play only this many seconds of the bag (0: all of it). -->
  <arg name="duration" default="0"/>
  <!-- Wall seconds between advertising and playing; playback already waits for a subscriber on
       every topic of the bag (can_nav subscribes to all of its inputs). -->
  <arg name="delay" default="0"/>
  <arg name="tail" default="4"/>
  <!-- false: the launch does not end with the bag (e.g. a test decides when it is done). -->
  <arg name="required" default="true"/>
  <arg name="gui" default="false"/>
  <arg name="rviz_config" default="$(find can_bringup)/rviz/can_nav.rviz"/>
  <arg name="record" default=""/>
  <arg name="estimator" default="can_dyn"/>
  <arg name="model" default="$(find can_nav)/config/remus_prior_model.yaml"/>
  <arg name="nav_config" default="$(find can_nav)/config/nav_default.yaml"/>
  <arg name="nav_overlay" default=""/>
  <arg name="use_nodelets" default="true"/>
  <!-- can_nav's reorder buffer (s of message time); 0 = none. Inputs on different topics reach
       the subscriber callbacks with tens of ms of wall jitter, so at rate R some arrive a few
       tenths of a second of message time late: can_nav re-filters them in time order
       (nav/max_input_delay_s, 10 s of message time, 0.5 s of wall time at 20x) instead of
       holding every input back. -->
  <arg name="reorder_window" default="0.0"/>
  <!-- Geodetic origin of can_nav's map frame (deg); empty: the first GPS fix. -->
  <arg name="origin_lat" default=""/>
  <arg name="origin_lon" default=""/>

  <param name="/use_sim_time" value="true"/>

  <include file="$(find can_nav)/launch/can_nav.launch">
    <arg name="use_nodelets" value="$(arg use_nodelets)"/>
    <arg name="nav_config" value="$(arg nav_config)"/>
    <arg name="model" value="$(arg model)"/>
    <arg name="overlay" value="$(arg nav_overlay)"/>
  </include>
  <!-- After can_nav.launch's files, so the argument wins over them. -->
  <param name="can_nav/nav/estimator" value="$(arg estimator)"/>
  <param name="can_nav/nav/reorder_window_s" value="$(arg reorder_window)"/>
  <!-- A bag that can_tools' import made from a dive folder carries the dive's range_rate_mps,
       a d(range)/dt that no sound speed touched (a recording of a real modem: set true). -->
  <arg name="range_rate_from_doppler" default="false"/>
  <param name="can_nav/range_rate_from_doppler" value="$(arg range_rate_from_doppler)"/>
  <group if="$(eval origin_lat != '' and origin_lon != '')">
    <param name="can_nav/origin/from_first_fix" value="false"/>
    <param name="can_nav/origin/latitude_deg" value="$(arg origin_lat)"/>
    <param name="can_nav/origin/longitude_deg" value="$(arg origin_lon)"/>
  </group>

  <node pkg="can_bringup" type="play_bag" name="replay_player" output="screen"
        required="$(arg required)"
        args="--tail $(arg tail) --duration $(arg duration) --clock --wait-for-subscribers --quiet -r $(arg rate) -s $(arg start) -d $(arg delay) $(arg bag)"/>

  <node if="$(eval record != '')" pkg="rosbag" type="record" name="replay_record" output="screen"
        args="-O $(arg record) /can_nav/odom /can_nav/ship/odom /can_nav/fix /can_nav/status /can_nav/innovation /tf /diagnostics"/>

  <node if="$(arg gui)" pkg="rviz" type="rviz" name="rviz" args="-d $(arg rviz_config)"/>
</launch>
