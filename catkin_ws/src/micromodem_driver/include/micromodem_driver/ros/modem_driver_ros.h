/**
 * @file modem_driver_ros.h
 * @brief ROS glue for one Micro-Modem (ship or vehicle role). The nodelet and the node are thin
 * wrappers around this class.
 *
 * Parameters, publishers, subscribers and diagnostics only: the transport, the line link, the
 * TDMA runner, the clock thread and the reboot handling are driver::ModemDriver's, which calls
 * back on its own threads. Nothing here blocks the constructor.
 */
#pragma once

#include <can_msgs/ModemData.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <ros/ros.h>
#include <sensor_msgs/NavSatFix.h>
#include <std_msgs/Float64.h>

#include <memory>
#include <string>

#include "marine_io/ros/raw_sentence.h"
#include "micromodem_driver/driver/modem_driver.h"

namespace micromodem_driver {

/// Glue parameters: the driver's options and what only the glue uses.
struct GlueParams {
  driver::ModemDriverOptions driver;
  bool replay_wait_for_subscribers = true;   ///< vehicle replay: hold playback for a subscriber
  double diagnostics_period_s = 1.0;         ///< (s)
  double toa_age_warn_s = 120.0;             ///< vehicle: WARN when the last TOA is older (s)
  std::string frame_id = "modem";            ///< frame of this modem's transducer
  std::string sound_speed_source = "param";  ///< "param", "topic" or "ts"
};

/**
 * @brief Read every parameter under @p pnh (see the config/ defaults and the README). Keys
 * renamed to the unit-suffix convention are read under their old names too, with a warning.
 * Keys that are not set keep the values @p out holds.
 * @param log_name logger name (the nodelet's getName()).
 * @param error set to a message naming the key when a required key is missing or a value is
 *        out of range.
 * @return false on error; @p out is unchanged then.
 */
bool loadParams(const ros::NodeHandle& pnh, const std::string& log_name, GlueParams* out,
                std::string* error);

/// One modem driver instance.
class ModemDriverRos {
 public:
  /**
   * @param nh public handle (topics), @param pnh private handle (parameters)
   * @param name logger / diagnostics name (nodelet getName() or node name)
   * @throws std::runtime_error with loadParams()' message when a parameter is missing or bad;
   *         nothing is started then.
   */
  ModemDriverRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);
  /// Stops and joins the driver's threads before any publisher is destroyed.
  ~ModemDriverRos();

 private:
  void onRange(const protocol::OwttResult& r);
  void onUplink(const protocol::UplinkFrame& f);
  void onUplinkPayload(const can_msgs::ModemDataConstPtr& msg);
  void onStatus(const std::string& level, const std::string& text);
  void onLink(bool up, const std::string& detail);
  void onFix(const sensor_msgs::NavSatFixConstPtr& msg);
  void onSoundSpeed(const std_msgs::Float64ConstPtr& msg);
  void onDiagTimer(const ros::WallTimerEvent&);

  std::string name_;
  ros::NodeHandle nh_;
  GlueParams p_;

  ros::Publisher owtt_pub_, uplink_pub_, status_pub_, diag_pub_;
  marine_io::RawSentencePublisher raw_rx_pub_, raw_tx_pub_;
  ros::Subscriber fix_sub_, payload_sub_, sound_speed_sub_;
  ros::WallTimer diag_timer_;
  std::unique_ptr<driver::ModemDriver> driver_;  // last: destroyed first
};

}  // namespace micromodem_driver
