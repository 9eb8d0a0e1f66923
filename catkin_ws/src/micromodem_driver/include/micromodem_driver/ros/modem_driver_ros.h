/**
 * @file modem_driver_ros.h
 * @brief ROS glue for one Micro-Modem (ship or vehicle role). The nodelet and the node are thin
 * wrappers around this class.
 *
 * Threads: the link thread (marine_io::LineLink) delivers modem lines, the TDMA runner thread
 * starts slots, a clock thread times the clock-set command; ROS callbacks run on the caller's
 * queue. All engine access is serialised by one mutex. Nothing here blocks the constructor.
 */
#pragma once

#include <diagnostic_msgs/DiagnosticArray.h>
#include <ros/ros.h>
#include <sensor_msgs/NavSatFix.h>
#include <std_msgs/Float64.h>

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "marine_io/line_link.h"
#include "marine_io/ros/raw_sentence.h"
#include "micromodem_driver/protocol/modem_engine.h"
#include "micromodem_driver/protocol/tdma.h"

namespace micromodem_driver {

/// Glue-level options (everything that is not protocol state).
struct DriverOptions {
  std::string transport = "serial";  ///< "serial" or "replay"
  std::string port = "/dev/ttyUSB0";
  int baud = 19200;
  double reconnect_period_sec = 1.0;
  std::string replay_file;
  bool replay_realtime = true;
  double replay_rate = 1.0;
  bool replay_wait_for_subscribers = true;
  bool tdma_enabled = true;
  bool set_clock = true;
  double allowed_clock_skew_sec = 1.0;
  double keepalive_period_sec = 10.0;
  double diagnostics_period_sec = 1.0;
  double toa_age_warn_sec = 120.0;
  std::string frame_id = "modem";
  std::string sound_speed_source = "param";  ///< "param", "topic" or "ts"
};

/**
 * @brief Read every parameter under @p pnh (see the config/ defaults and the README).
 * @param error set when a required key is missing or a value is out of range
 * @return false on error; the caller must not start the driver then
 */
bool loadParams(const ros::NodeHandle& pnh, protocol::EngineParams* engine,
                protocol::TdmaConfig* tdma, DriverOptions* opt, std::string* error);

/// One modem driver instance.
class ModemDriverRos {
 public:
  /**
   * @param nh public handle (topics), @param pnh private handle (parameters)
   * @param name logger / diagnostics name (nodelet getName() or node name)
   */
  ModemDriverRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);
  ///< @throws std::runtime_error with loadParams()' message when a parameter is missing or bad;
  ///< nothing is started then.
  /// Stops and joins all threads before any member is destroyed; publishes nothing.
  ~ModemDriverRos();

 private:
  void onLine(const std::string& line, double host_sec);
  void onLink(bool up, const std::string& why = "");
  void onSlot(const protocol::SlotEvent& ev);
  void onFix(const sensor_msgs::NavSatFixConstPtr& msg);
  void onSoundSpeed(const std_msgs::Float64ConstPtr& msg);
  void onDiagTimer(const ros::WallTimerEvent&);
  void onKeepAlive(const ros::WallTimerEvent&);
  void clockLoop();
  void requestClockSet();
  void sendLine(const std::string& line);
  void shutdown();

  std::string name_;
  ros::NodeHandle nh_, pnh_;
  DriverOptions opt_;
  protocol::EngineParams eparams_;
  protocol::TdmaConfig tdma_cfg_;

  ros::Publisher owtt_pub_, status_pub_, diag_pub_;
  marine_io::RawSentencePublisher raw_rx_pub_, raw_tx_pub_;
  ros::Subscriber fix_sub_, sound_speed_sub_;
  ros::WallTimer diag_timer_, keepalive_timer_;

  std::mutex engine_mtx_;
  std::unique_ptr<protocol::ModemEngine> engine_;
  std::unique_ptr<marine_io::LineLink> link_;
  std::unique_ptr<protocol::TdmaRunner> tdma_;

  std::mutex clock_mtx_;
  std::condition_variable clock_cv_;
  bool clock_request_ = false;
  int clock_attempts_ = 0;
  std::atomic<bool> running_{false};
  std::atomic<uint64_t> tx_lines_{0};  // every line written, engine-made or not
  std::thread clock_thread_;
};

}  // namespace micromodem_driver
