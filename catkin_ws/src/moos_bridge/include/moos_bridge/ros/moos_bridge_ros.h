/**
 * @file moos_bridge_ros.h
 * @brief ROS glue of the MOOS bridge: can_nav's outputs to NAV_* on the MOOSDB, and gated
 * DESIRED_* back to the iver3 driver's helm/command. Nodelet and node wrap this one class.
 *
 * Threads: the MOOS client's worker thread delivers mail and link changes; ROS callbacks and
 * wall timers run on the caller's queue. One mutex guards the gate, mapper and publishers'
 * bookkeeping. The constructor only reads parameters and starts the worker: it never blocks.
 */
#pragma once

#include <ros/ros.h>

#include <can_msgs/NavStatus.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/NavSatFix.h>
#include <std_msgs/Float64.h>
#include <std_msgs/String.h>

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "moos_bridge/core/helm_gate.h"
#include "moos_bridge/core/mapping.h"
#include "moos_bridge/protocol/moos_client.h"

namespace moos_bridge {

/// Extra typed row: a std_msgs topic to or from a MOOS variable.
struct TopicRule {
  std::string topic;
  std::string var;
  bool is_string = false;       ///< std_msgs/String (else std_msgs/Float64)
  double min_interval_s = 0.0;  ///< ROS -> MOOS only (s)
};

/// Everything read from the parameter server.
struct BridgeParams {
  protocol::ClientConfig client;
  double lat_origin_deg = 0.0;
  double long_origin_deg = 0.0;
  core::GridKind grid = core::GridKind::kLocalGrid;
  std::vector<core::OutputRule> outputs;
  bool helm_enabled = true;
  core::HelmGateConfig gate;
  double max_pitch_rad = 0.0;
  double evaluate_period_s = 0.1;
  std::vector<TopicRule> ros_to_moos;
  std::vector<TopicRule> moos_to_ros;
  std::string fix_topic = "can_nav/fix";
  std::string odom_topic = "can_nav/odom";
  std::string status_topic = "can_nav/status";
  std::string helm_command_topic = "helm/command";
  std::string helm_release_topic = "helm/release";
  double diagnostics_period_s = 1.0;
};

/**
 * @brief Read and validate every parameter under @p pnh (config/moos_bridge_default.yaml).
 * @param error the first problem (missing required key, bad value)
 */
bool loadParams(const ros::NodeHandle& pnh, BridgeParams* p, std::string* error);

/// The bridge.
class MoosBridgeRos {
 public:
  /**
   * @param nh public handle (topics), @param pnh private handle (parameters)
   * @param name logger / diagnostics name (nodelet getName() or node name)
   * @throws std::runtime_error with loadParams()' message on a missing or bad parameter;
   *         nothing is started then.
   */
  MoosBridgeRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);
  ~MoosBridgeRos();

 private:
  void onFix(const sensor_msgs::NavSatFix::ConstPtr& msg);
  void onOdom(const nav_msgs::Odometry::ConstPtr& msg);
  void onStatus(const can_msgs::NavStatus::ConstPtr& msg);
  void onMail(const std::vector<protocol::MoosMessage>& mail);
  void onLink(bool up, const std::string& why);
  void evaluate();
  void apply(const core::GateAction& a);
  void post(const std::vector<core::Posting>& ps);
  void publishDiagnostics();

  ros::NodeHandle nh_, pnh_;
  std::string name_;
  BridgeParams p_;
  std::unique_ptr<core::NavMapper> mapper_;
  std::unique_ptr<core::HelmGate> gate_;
  core::FilterHealth health_;
  core::RateLimiter topic_limiter_;
  uint64_t fixes_in_ = 0, odoms_in_ = 0, bad_fix_ = 0, bad_odom_ = 0;
  uint64_t helm_commands_ = 0, helm_releases_ = 0;
  std::string last_release_reason_ = "none";
  std::mutex mutex_;

  ros::Subscriber sub_fix_, sub_odom_, sub_status_;
  std::vector<ros::Subscriber> sub_extra_;
  ros::Publisher pub_helm_, pub_release_, pub_diag_;
  std::map<std::string, ros::Publisher> pub_extra_;
  ros::WallTimer eval_timer_, diag_timer_;
  // Last: destroyed first, so its worker thread stops before anything it calls back into.
  std::unique_ptr<protocol::MoosClient> client_;
};

}  // namespace moos_bridge
