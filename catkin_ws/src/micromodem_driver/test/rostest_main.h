// gtest main for rostest nodes: ros::shutdown() before exit avoids boost::lock_error.
#pragma once

#include <gtest/gtest.h>
#include <ros/ros.h>

#define MM_ROSTEST_MAIN(node_name)          \
  int main(int argc, char** argv) {         \
    ::testing::InitGoogleTest(&argc, argv); \
    ros::init(argc, argv, node_name);       \
    ros::NodeHandle nh;                     \
    ros::AsyncSpinner spinner(2);           \
    spinner.start();                        \
    const int rc = RUN_ALL_TESTS();         \
    spinner.stop();                         \
    ros::shutdown();                        \
    return rc;                              \
  }
