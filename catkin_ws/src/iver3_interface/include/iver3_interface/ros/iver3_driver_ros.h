/**
 * @file iver3_driver_ros.h
 * @brief ROS glue of the Iver3 frontseat driver, shared by the nodelet and the node.
 *
 * Owns publishers, the helm subscriber and the diagnostics timer; the transport, the link and
 * all protocol work are driver::FrontseatDriver's, on its own thread. Construction never
 * blocks: the port is opened (and reopened) by the driver thread.
 */
#pragma once

#include <ros/ros.h>

#include <can_msgs/HelmCommand.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "iver3_interface/core/conversions.h"
#include "iver3_interface/driver/frontseat_driver.h"
#include "marine_io/ros/raw_sentence.h"

namespace iver3_interface {

/** Glue parameters, read from the private namespace (see config/iver3_interface_default.yaml). */
struct GlueParams {
  std::string calibration_file;              ///< calibration YAML (required)
  std::string frame_id = "base_link";        ///< actuators, frontseat fix
  std::string imu_frame_id = "base_link";    ///< compass/attitude sensor frame
  std::string depth_frame_id = "base_link";  ///< depth sensor frame
  std::string gps_frame_id = "base_link";    ///< GPS antenna frame
  bool heading_from_osi = true;  ///< true: $OSI true heading; false: $C heading + declination
  double roll_pitch_stddev_rad = 0.5 * kDegToRad;  ///< attitude noise (rad)
  double yaw_stddev_rad = 2.0 * kDegToRad;         ///< heading noise (rad)
  double depth_variance_m2 = 0.01;                 ///< (m^2)
  double gps_stddev_m = 3.0;                       ///< horizontal GPS noise (m)
  double surface_depth_m = 0.5;       ///< GPS fixes are published only shallower than this (m)
  double diagnostics_period_s = 1.0;  ///< (s)
  /** The driver's options; its transport from ~url, or ~transport with ~port/~baud or
   * ~replay_file/~replay_rate/~replay_start_delay_s. */
  driver::DriverConfig driver;
};

/**
 * @brief Read and validate parameters (keys renamed to the unit-suffix convention are also read
 *        under their old names, with a warning). Optional keys log their resolved value.
 * @param pnh private node handle.
 * @param log_name logger name (the nodelet's getName()).
 * @param error set to a message naming the key when a required key is missing or a value is
 *        out of range.
 * @return false on error; @p out is then unspecified.
 */
bool loadGlueParams(const ros::NodeHandle& pnh, const std::string& log_name, GlueParams* out,
                    std::string* error);

/** The glue class. */
class Iver3DriverRos {
 public:
  /**
   * @param nh node handle for topics (relative names).
   * @param pnh private node handle for parameters.
   * @param log_name logger name.
   * @throws std::runtime_error on bad parameters or calibration.
   */
  Iver3DriverRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& log_name);
  /** Stops the driver thread before any publisher goes away. */
  ~Iver3DriverRos();

 private:
  void onRx(const protocol::ParseResult& r, const std::string& line, double stamp_s);
  void onTx(const std::string& line, double stamp_s);
  void onEvent(const protocol::LinkEvent& e);
  void onHelm(const can_msgs::HelmCommand::ConstPtr& msg);
  void onRelease();
  void sendOneShot(protocol::SentenceType type, const std::string& line);
  void publishDiagnostics();
  void publishOsi(const protocol::Osi& o, const ros::Time& stamp);
  void publishCompass(const protocol::Compass& c, const ros::Time& stamp);
  void publishGps(const protocol::Gprmc& g, const ros::Time& stamp);

  std::string name_;
  GlueParams p_;
  Calibration cal_;
  ros::NodeHandle nh_;
  ros::Publisher pub_actuators_, pub_imu_, pub_depth_, pub_gps_, pub_dr_, pub_status_, pub_diag_;
  marine_io::RawSentencePublisher pub_raw_;
  ros::Subscriber sub_helm_, sub_release_, sub_mission_start_, sub_mission_stop_, sub_jump_;
  ros::WallTimer diag_timer_;
  std::mutex mu_;  // guards the fields below (driver thread vs. ROS callbacks)
  std::optional<protocol::Osi> last_osi_;
  double last_osi_s_ = 0.0;
  uint64_t nan_suppressed_ = 0;
  std::string last_event_;
  std::unique_ptr<driver::FrontseatDriver> driver_;  // last: destroyed first
};

}  // namespace iver3_interface
