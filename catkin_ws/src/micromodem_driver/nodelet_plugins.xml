<library path="lib/libmicromodem_driver_nodelet">
  <class name="micromodem_driver/ModemNodelet" type="micromodem_driver::ModemDriverNodelet"
         base_class_type="nodelet::Nodelet">
    <description>WHOI Micro-Modem driver (ship or vehicle role): TDMA, CAN packets, OWTT ranges.</description>
  </class>
</library>
