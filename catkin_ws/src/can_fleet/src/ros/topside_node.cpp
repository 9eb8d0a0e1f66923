// Standalone topside: all logic is in TopsideRos.
#include "can_fleet/ros/run_node.h"
#include "can_fleet/ros/topside_ros.h"

int main(int argc, char** argv) {
  return can_fleet::runNode<can_fleet::TopsideRos>(argc, argv, "topside");
}
