// Nodelet wrapper: all logic is in ModemDriverRos.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "micromodem_driver/ros/modem_driver_ros.h"

namespace micromodem_driver {

/// Nodelet "micromodem_driver/ModemNodelet" (the plugin keeps its name, which launch files
/// use); the driver starts its own threads, so onInit() returns at once.
class ModemDriverNodelet : public nodelet::Nodelet {
 public:
  ~ModemDriverNodelet() override { driver_.reset(); }

 private:
  void onInit() override {
    try {
      driver_ =
          std::make_unique<ModemDriverRos>(getNodeHandle(), getPrivateNodeHandle(), getName());
    } catch (const std::exception& e) {
      // A misconfigured driver must not take the other nodelets in the manager down with it.
      NODELET_FATAL_STREAM("micromodem driver not started: " << e.what());
    }
  }
  std::unique_ptr<ModemDriverRos> driver_;
};

}  // namespace micromodem_driver

PLUGINLIB_EXPORT_CLASS(micromodem_driver::ModemDriverNodelet, nodelet::Nodelet)
