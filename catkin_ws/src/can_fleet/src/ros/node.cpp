// Standalone status reporter: all logic is in StatusReporterRos.
#include "can_fleet/ros/run_node.h"
#include "can_fleet/ros/status_reporter_ros.h"

int main(int argc, char** argv) {
  return can_fleet::runNode<can_fleet::StatusReporterRos>(argc, argv, "status_reporter");
}
