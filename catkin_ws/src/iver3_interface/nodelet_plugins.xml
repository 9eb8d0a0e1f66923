<library path="lib/libiver3_interface_nodelet">
  <class name="iver3_interface/Iver3DriverNodelet" type="iver3_interface::Iver3DriverNodelet"
         base_class_type="nodelet::Nodelet">
    <description>Iver3 frontseat (UVC) Remote Helm driver with a safe backseat helm.</description>
  </class>
</library>
