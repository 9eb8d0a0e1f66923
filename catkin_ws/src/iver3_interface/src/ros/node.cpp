// Standalone node wrapper: all logic is in Iver3DriverRos.
#include <ros/ros.h>

#include "iver3_interface/ros/iver3_driver_ros.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "iver3_driver");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    iver3_interface::Iver3DriverRos glue(nh, pnh, ros::this_node::getName());
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM(ros::this_node::getName() << ": " << e.what());
    return 1;
  }
  return 0;
}
