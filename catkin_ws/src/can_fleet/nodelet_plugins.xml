<library path="lib/libcan_fleet_nodelet">
  <class name="can_fleet/StatusReporterNodelet" type="can_fleet::StatusReporterNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Vehicle status uplink: can_nav's estimate and health and the frontseat state as one 32-byte packet on modem/uplink_payload.</description>
  </class>
  <class name="can_fleet/TopsideNodelet" type="can_fleet::TopsideNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Ship topside: decodes modem/uplink, publishes each vehicle's fix, the fleet summary, markers and diagnostics, optionally NODE_REPORTs to a MOOSDB.</description>
  </class>
</library>
