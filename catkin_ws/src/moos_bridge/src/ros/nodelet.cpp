#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "moos_bridge/ros/moos_bridge_ros.h"

namespace moos_bridge {

/// Nodelet wrapper; the bridge's MOOS client runs its own thread, so onInit() returns at once.
class MoosBridgeNodelet : public nodelet::Nodelet {
 public:
  ~MoosBridgeNodelet() override { bridge_.reset(); }

 private:
  void onInit() override {
    bridge_.reset(new MoosBridgeRos(getNodeHandle(), getPrivateNodeHandle(), getName()));
    if (!bridge_->ok()) NODELET_FATAL("moos_bridge not started: bad parameters");
  }
  std::unique_ptr<MoosBridgeRos> bridge_;
};

}  // namespace moos_bridge

PLUGINLIB_EXPORT_CLASS(moos_bridge::MoosBridgeNodelet, nodelet::Nodelet)
