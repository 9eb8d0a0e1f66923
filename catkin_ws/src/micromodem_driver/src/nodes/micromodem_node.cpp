#include <ros/ros.h>

#include "micromodem_driver/modem_driver.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "micromodem");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  micromodem_driver::ModemDriver driver(nh, pnh, ros::this_node::getName());
  if (!driver.ok()) return 1;
  ros::spin();
  return 0;
}
