#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>
#include <stdexcept>

#include "can_nav/ros/can_nav_ros.h"

namespace can_nav {
namespace ros_glue {

/// Nodelet wrapper (plugin can_nav/NavNodelet). CanNavRos only reads parameters and starts its
/// worker, so onInit() returns at once; the ST handles suffice because the callbacks only queue.
/// Bad parameters: FATAL, and the manager and its other nodelets live on.
class CanNavNodelet : public nodelet::Nodelet {
 public:
  ~CanNavNodelet() override { node_.reset(); }

 private:
  void onInit() override {
    try {
      node_.reset(new CanNavRos(getNodeHandle(), getPrivateNodeHandle(), getName()));
    } catch (const std::runtime_error& e) {
      NODELET_FATAL("can_nav not started: %s", e.what());
    }
  }
  std::unique_ptr<CanNavRos> node_;
};

}  // namespace ros_glue
}  // namespace can_nav

PLUGINLIB_EXPORT_CLASS(can_nav::ros_glue::CanNavNodelet, nodelet::Nodelet)
