#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "can_nav/ros/nav_node.h"

namespace can_nav {
namespace ros_glue {

/// Nodelet wrapper. NavNode only reads parameters and starts its worker, so onInit() returns
/// at once; the ST handles suffice because the callbacks only queue.
class NavNodelet : public nodelet::Nodelet {
 public:
  ~NavNodelet() override { node_.reset(); }

 private:
  void onInit() override {
    node_.reset(new NavNode(getNodeHandle(), getPrivateNodeHandle(), getName()));
    if (!node_->ok()) NODELET_FATAL("can_nav not started: bad parameters (see above)");
  }
  std::unique_ptr<NavNode> node_;
};

}  // namespace ros_glue
}  // namespace can_nav

PLUGINLIB_EXPORT_CLASS(can_nav::ros_glue::NavNodelet, nodelet::Nodelet)
