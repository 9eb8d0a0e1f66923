// Nodelet wrapper: all logic is in MoosBridgeRos.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "moos_bridge/ros/moos_bridge_ros.h"

namespace moos_bridge {

/// Nodelet "moos_bridge/MoosBridgeNodelet"; the bridge's MOOS client runs its own thread, so
/// onInit() returns at once.
class MoosBridgeNodelet : public nodelet::Nodelet {
 public:
  ~MoosBridgeNodelet() override { bridge_.reset(); }

 private:
  void onInit() override {
    try {
      bridge_ = std::make_unique<MoosBridgeRos>(getNodeHandle(), getPrivateNodeHandle(), getName());
    } catch (const std::exception& e) {
      // A misconfigured bridge must not take the other nodelets in the manager down with it.
      NODELET_FATAL_STREAM("moos_bridge not started: " << e.what());
    }
  }
  std::unique_ptr<MoosBridgeRos> bridge_;
};

}  // namespace moos_bridge

PLUGINLIB_EXPORT_CLASS(moos_bridge::MoosBridgeNodelet, nodelet::Nodelet)
