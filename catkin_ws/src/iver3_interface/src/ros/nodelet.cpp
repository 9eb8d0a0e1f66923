// Nodelet wrapper: all logic is in Iver3DriverRos.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "iver3_interface/ros/iver3_driver_ros.h"

namespace iver3_interface {

/** Nodelet "iver3_interface/Iver3DriverNodelet". */
class Iver3DriverNodelet : public nodelet::Nodelet {
 public:
  ~Iver3DriverNodelet() override { glue_.reset(); }

 private:
  void onInit() override {
    try {
      glue_ = std::make_unique<Iver3DriverRos>(getNodeHandle(), getPrivateNodeHandle(), getName());
    } catch (const std::exception& e) {
      // A misconfigured driver must not take the other nodelets in the manager down with it.
      NODELET_FATAL_STREAM("not started: " << e.what());
    }
  }
  std::unique_ptr<Iver3DriverRos> glue_;
};

}  // namespace iver3_interface

PLUGINLIB_EXPORT_CLASS(iver3_interface::Iver3DriverNodelet, nodelet::Nodelet)
