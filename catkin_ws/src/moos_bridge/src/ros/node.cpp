// Standalone node wrapper: all logic is in MoosBridgeRos.
#include <ros/ros.h>

#include "moos_bridge/ros/moos_bridge_ros.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "moos_bridge");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    moos_bridge::MoosBridgeRos bridge(nh, pnh, ros::this_node::getName());
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM(ros::this_node::getName() << ": " << e.what() << "; bridge not started");
    return 1;
  }
  return 0;
}
