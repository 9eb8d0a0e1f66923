<library path="lib/libcan_nav_nodelet">
  <class name="can_nav/NavNodelet" type="can_nav::ros_glue::CanNavNodelet"
         base_class_type="nodelet::Nodelet">
    <description>CAN-DYN / CAN-KIN navigation filter: odometry, NavSatFix, tf, innovations, diagnostics.</description>
  </class>
</library>
