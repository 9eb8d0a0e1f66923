/**
 * @file status_reporter_ros.h
 * @brief Vehicle side of the status uplink: can_nav's odometry and status and the frontseat's
 * state -> one 32-byte status packet (can_fleet/core/status_packet.h) on modem/uplink_payload
 * every period_s; the modem driver sends the latest in the vehicle's slot.
 */
#pragma once

#include <ros/ros.h>

#include <can_msgs/NavStatus.h>
#include <iver3_interface/FrontseatStatus.h>
#include <nav_msgs/Odometry.h>

#include <map>
#include <mutex>
#include <string>

#include "can_fleet/core/status_builder.h"

namespace can_fleet {

/// Everything read from the parameter server.
struct ReporterParams {
  std::string vehicle_name;  ///< for logs and diagnostics
  int modem_id = 0;          ///< ModemData.src
  int dest_modem_id = 0;     ///< ModemData.dest, 0 = broadcast
  double period_s = 1.0;
  std::string map_frame = "map";  ///< odometry in another frame is refused
  double diagnostics_period_s = 1.0;
};

/// @param error the first problem (missing or bad parameter), naming the key
bool loadReporterParams(const ros::NodeHandle& pnh, ReporterParams* p, std::string* error);

class StatusReporterRos {
 public:
  /// @throws std::runtime_error with the loader's message on a missing or bad parameter
  StatusReporterRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);

 private:
  void onOdom(const nav_msgs::Odometry::ConstPtr& msg);
  void onStatus(const can_msgs::NavStatus::ConstPtr& msg);
  void onFrontseat(const iver3_interface::FrontseatStatus::ConstPtr& msg);
  void report();
  void publishDiagnostics();

  ros::NodeHandle nh_, pnh_;
  std::string name_;
  ReporterParams p_;
  core::StatusBuilder builder_;
  std::map<std::string, uint64_t> refused_;  // reason -> count
  uint64_t encoded_ = 0;
  std::mutex mutex_;
  ros::Subscriber sub_odom_, sub_status_, sub_frontseat_;
  ros::Publisher pub_payload_, pub_diag_;
  ros::Timer report_timer_, diag_timer_;
};

}  // namespace can_fleet
