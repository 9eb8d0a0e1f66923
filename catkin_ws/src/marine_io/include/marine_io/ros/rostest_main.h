/**
 * @file rostest_main.h
 * @brief The main() of a rostest gtest node, for the drivers' and simulators' tests.
 *
 * Spins two threads, so that subscriber callbacks run while a test waits, and calls
 * ros::shutdown() before returning: a rostest node that exits without it can die in
 * boost::lock_error while its spinner threads are torn down.
 */
#pragma once

#include <gtest/gtest.h>
#include <ros/ros.h>

/** Defines main() for a rostest gtest; @p node_name is the test node's ROS name. */
#define MARINE_IO_ROSTEST_MAIN(node_name)   \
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
