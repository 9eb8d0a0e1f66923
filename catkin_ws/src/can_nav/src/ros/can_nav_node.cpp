#include <ros/ros.h>

#include "can_nav/ros/nav_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "can_nav");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  can_nav::ros_glue::NavNode node(nh, pnh, ros::this_node::getName());
  if (!node.ok()) return 1;
  ros::spin();
  return 0;
}
