/**
 * @file run_node.h
 * @brief main() of can_fleet's nodes: build the glue class, spin; a bad parameter is
 * ROS_FATAL and exit code 1 (CONTRIBUTING.md 4).
 */
#pragma once

#include <ros/ros.h>

#include <exception>

namespace can_fleet {

template <typename Glue>
int runNode(int argc, char** argv, const char* default_name) {
  ros::init(argc, argv, default_name);
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    Glue glue(nh, pnh, ros::this_node::getName());
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM(ros::this_node::getName() << ": " << e.what() << "; not started");
    return 1;
  }
  return 0;
}

}  // namespace can_fleet
