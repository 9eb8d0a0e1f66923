#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "micromodem_driver/modem_driver.h"

namespace micromodem_driver {

/// Nodelet wrapper; the driver starts its own threads, so onInit() returns at once.
class ModemNodelet : public nodelet::Nodelet {
 public:
  ~ModemNodelet() override { driver_.reset(); }

 private:
  void onInit() override {
    driver_.reset(new ModemDriver(getNodeHandle(), getPrivateNodeHandle(), getName()));
    if (!driver_->ok()) NODELET_FATAL("micromodem driver not started: bad parameters");
  }
  std::unique_ptr<ModemDriver> driver_;
};

}  // namespace micromodem_driver

PLUGINLIB_EXPORT_CLASS(micromodem_driver::ModemNodelet, nodelet::Nodelet)
