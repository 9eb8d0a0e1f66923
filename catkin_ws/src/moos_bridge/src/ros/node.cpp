#include <ros/ros.h>

#include "moos_bridge/ros/moos_bridge_ros.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "moos_bridge");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  moos_bridge::MoosBridgeRos bridge(nh, pnh, ros::this_node::getName());
  if (!bridge.ok()) return 1;
  ros::spin();
  return 0;
}
