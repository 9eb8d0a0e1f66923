// Standalone node wrapper: all logic is in ModemDriverRos.
#include <ros/ros.h>

#include "micromodem_driver/ros/modem_driver_ros.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "micromodem");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    micromodem_driver::ModemDriverRos driver(nh, pnh, ros::this_node::getName());
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM(ros::this_node::getName() << ": " << e.what() << "; driver not started");
    return 1;
  }
  return 0;
}
