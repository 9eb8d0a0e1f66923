// Shared main for the ROS-free gtests (catkin's gtest target does not bring one).
#include <gtest/gtest.h>

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
