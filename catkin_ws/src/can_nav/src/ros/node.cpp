#include <ros/ros.h>

#include <memory>
#include <stdexcept>

#include "can_nav/ros/can_nav_ros.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "can_nav");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  std::unique_ptr<can_nav::ros_glue::CanNavRos> node;
  try {
    node.reset(new can_nav::ros_glue::CanNavRos(nh, pnh, ros::this_node::getName()));
  } catch (const std::runtime_error& e) {
    ROS_FATAL("can_nav not started: %s", e.what());
    return 1;
  }
  ros::spin();
  return 0;
}
