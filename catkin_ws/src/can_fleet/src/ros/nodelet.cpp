// Nodelet wrappers: all logic is in StatusReporterRos and TopsideRos.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "can_fleet/ros/status_reporter_ros.h"
#include "can_fleet/ros/topside_ros.h"

namespace can_fleet {

/// Nodelets "can_fleet/StatusReporterNodelet" and "can_fleet/TopsideNodelet".
template <typename Glue>
class GlueNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      glue_ = std::make_unique<Glue>(getNodeHandle(), getPrivateNodeHandle(), getName());
    } catch (const std::exception& e) {
      // A misconfigured node must not take the other nodelets in the manager down with it.
      NODELET_FATAL_STREAM(getName() << " not started: " << e.what());
    }
  }
  std::unique_ptr<Glue> glue_;
};

using StatusReporterNodelet = GlueNodelet<StatusReporterRos>;
using TopsideNodelet = GlueNodelet<TopsideRos>;

}  // namespace can_fleet

PLUGINLIB_EXPORT_CLASS(can_fleet::StatusReporterNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(can_fleet::TopsideNodelet, nodelet::Nodelet)
