/**
 * @file topside_ros.h
 * @brief Ship side of the status uplink: decodes every modem/uplink packet, publishes each
 * vehicle's fix, a fleet summary, rviz markers and /diagnostics (stale vehicles warned), and
 * with moos/enabled posts a NODE_REPORT per vehicle and report to a MOOSDB through
 * moos_bridge's MoosClient.
 *
 * Threads: ROS callbacks on the caller's queue, the MOOS client's worker posts the outbox. One
 * mutex guards the tracker.
 */
#pragma once

#include <ros/ros.h>

#include <can_msgs/ModemData.h>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "can_fleet/core/fleet_tracker.h"
#include "can_fleet/core/node_report.h"
#include "moos_bridge/core/moos_grid.h"
#include "moos_bridge/protocol/moos_client.h"

namespace can_fleet {

/// Everything read from the parameter server.
struct TopsideParams {
  std::vector<core::VehicleId> vehicles;  ///< from "vehicles": "auv1:2,auv2:3"
  double cycle_s = 30.0;
  int stale_cycles = 2;
  double origin_lat_deg = 41.5;  ///< the map frame's origin (the vehicles' can_nav origin)
  double origin_lon_deg = -70.6;
  std::string map_frame = "map";
  double summary_period_s = 1.0;
  double vertical_variance_m2 = 1.0;  ///< the fixes' altitude variance: the packet has none
  bool moos_enabled = false;
  moos_bridge::protocol::ClientConfig moos;
  double moos_lat_origin_deg = 41.5;  ///< the MOOS grid's LatOrigin (the mission file's)
  double moos_lon_origin_deg = -70.6;
  std::string moos_vehicle_type = "UUV";
};

/// @param error the first problem (missing or bad parameter), naming the key
bool loadTopsideParams(const ros::NodeHandle& pnh, TopsideParams* p, std::string* error);

class TopsideRos {
 public:
  /// @throws std::runtime_error with the loader's message on a missing or bad parameter
  TopsideRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);
  ~TopsideRos();

 private:
  void onUplink(const can_msgs::ModemData::ConstPtr& msg);
  void postNodeReport(const core::VehicleTrack& t, double lat_deg, double lon_deg);
  void publishSummary();

  ros::NodeHandle nh_, pnh_;
  std::string name_;
  TopsideParams p_;
  core::MapOrigin origin_;
  moos_bridge::core::MoosGrid grid_;
  std::unique_ptr<core::FleetTracker> tracker_;
  std::vector<double> lat_deg_, lon_deg_;  // per vehicle, its last position
  uint64_t fixes_ = 0, node_reports_ = 0, node_reports_refused_ = 0;
  std::string last_refusal_;
  std::mutex mutex_;
  ros::Subscriber sub_uplink_;
  std::vector<ros::Publisher> pub_fix_;
  ros::Publisher pub_summary_, pub_markers_, pub_diag_;
  ros::Timer summary_timer_;
  // Last: destroyed first, so its worker thread stops before the rest goes.
  std::unique_ptr<moos_bridge::protocol::MoosClient> moos_;
};

}  // namespace can_fleet
