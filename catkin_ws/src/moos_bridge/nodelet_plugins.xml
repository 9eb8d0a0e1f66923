<library path="lib/libmoos_bridge_nodelet">
  <class name="moos_bridge/MoosBridgeNodelet" type="moos_bridge::MoosBridgeNodelet"
         base_class_type="nodelet::Nodelet">
    <description>MOOS-IvP backseat bridge: can_nav outputs to NAV_*, gated DESIRED_* to the iver3 helm.</description>
  </class>
</library>
