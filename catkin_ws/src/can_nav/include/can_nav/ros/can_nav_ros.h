#pragma once

/// @file
/// ROS glue around core::NavigatorBank (one Navigator per current hypothesis), shared by the
/// can_nav/NavNodelet nodelet and can_nav_node. Subscriber callbacks convert each message to its
/// core measurement and queue that; one worker thread owned by this class runs the filter and
/// publishes. Topics, parameters, validation and failure behaviour: README.md.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <boost/shared_ptr.hpp>

#include <ros/ros.h>
#include <tf2_ros/transform_broadcaster.h>

#include "can_nav/core/latency_window.h"
#include "can_nav/core/local_frame.h"
#include "can_nav/core/navigator_bank.h"
#include "can_nav/core/params.h"
#include "can_nav/core/vehicle_model.h"
#include "can_nav/core/viz_geometry.h"
#include "can_nav/ros/conversions.h"
#include "can_nav/ros/nav_markers.h"
#include "can_nav/ros/nav_params.h"

namespace can_nav {
namespace ros_glue {

class CanNavRos {
 public:
  /// Reads and checks the parameters, subscribes and starts the worker. Never waits.
  /// @param nh inputs are subscribed relative to it; @param pnh parameters and outputs;
  /// @param name the nodelet's (or node's) name, for logging.
  /// @throws std::runtime_error naming the parameter and why, when they are unusable.
  CanNavRos(const ::ros::NodeHandle& nh, const ::ros::NodeHandle& pnh, const std::string& name);
  /// Stops and joins the worker; publishes nothing.
  ~CanNavRos();
  CanNavRos(const CanNavRos&) = delete;
  CanNavRos& operator=(const CanNavRos&) = delete;

  /// For the NODELET_* logging macros.
  const std::string& getName() const { return name_; }

 private:
  enum Input : int { kActuators, kImu, kDepth, kDvl, kGps, kShipGps, kRange, kNumInputs };
  /// One message, converted in its callback (README.md, "Validation").
  struct Item {
    Input input = kActuators;
    core::Measurement m;            ///< m.received_s: when the callback ran (s, steady clock)
    double stamp = 0.0;             ///< the message's stamp (a range's TOA) (s, UTC)
    const char* refused = nullptr;  ///< why it holds no measurement ("invalid", "no_fix", ...)
    const char* noted = nullptr;    ///< a count for a measurement still used ("no_origin")
    std::chrono::steady_clock::time_point received;
  };
  struct InputStats {
    std::string topic;
    uint64_t count = 0;
    uint64_t count_at_last_report = 0;
    bool seen = false;
    std::chrono::steady_clock::time_point last_received;
    double last_stamp = 0.0;
  };

  void subscribe();
  /// Subscribes `name`; its callback converts each message with convert(msg, &item) and queues
  /// the item.
  template <class M, class Convert>
  void subscribeInput(Input input, const std::string& name, Convert convert);
  void enqueue(Item item);
  /// The local frame, made from this fix when there is none yet and origin/from_first_fix;
  /// null while there is no origin. Called by the callbacks.
  std::shared_ptr<const core::LocalFrame> frameFor(const sensor_msgs::NavSatFix* fix);

  void run();
  void handle(const Item& item);
  void resetFilter(const std::string& why);
  void onUpdate(const core::UpdateRecord& rec);
  void publishEstimate();
  void publishMarkers();
  void publishStatusAndDiagnostics(std::chrono::steady_clock::time_point now);
  void clearDisplayState();
  void glueReject(const std::string& reason, const std::string& sensor);
  /// Gives the filter the profile it should use (node_params_'s, or the newest from the topic).
  void applySoundSpeedProfile();

  const std::string name_;
  ::ros::NodeHandle nh_, pnh_;

  NodeParams node_params_;
  core::NavParams nav_params_;
  core::VehicleModel model_;

  // Worker-thread state: touched only by run() and what it calls.
  std::unique_ptr<core::NavigatorBank> nav_;
  std::shared_ptr<const core::LocalFrame> out_frame_;  ///< frame_ as of the last batch
  double newest_stamp_ = -1e300;
  double last_output_time_ = -1e300;
  bool flushed_ = true;
  uint64_t resets_ = 0, nan_outputs_ = 0, dropped_ = 0;
  std::map<std::string, uint64_t> glue_rejections_;
  InputStats stats_[kNumInputs];
  marine_io::SoundSpeedProfile profile_;  ///< the one in use; empty: the ranges' own speed
  std::chrono::steady_clock::time_point last_report_;

  // Latency from a range's arrival in the callback to the first ~odom that includes it.
  std::vector<double> awaiting_odom_;  ///< received_s of the ranges fused since the last ~odom
  core::LatencyWindow range_latency_{1000};  ///< (s, wall)

  std::unique_ptr<NavMarkers> markers_;  ///< what ~markers shows
  std::chrono::steady_clock::time_point last_markers_;

  ::ros::Publisher odom_pub_, ship_odom_pub_, fix_pub_, innovation_pub_, status_pub_, diag_pub_,
      marker_pub_;
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf_;
  std::vector<::ros::Subscriber> subs_;

  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Item> queue_;
  uint64_t dropped_in_queue_ = 0;  ///< guarded by mutex_
  /// Set once, by the first usable fix or from the parameters; guarded by mutex_ (the callbacks
  /// convert with it).
  std::shared_ptr<const core::LocalFrame> frame_;
  /// A profile from ~sound_speed_profile for the worker to apply (guarded by mutex_).
  std::unique_ptr<marine_io::SoundSpeedProfile> incoming_profile_;
  uint64_t profiles_rejected_ = 0;  ///< guarded by mutex_ (the callback checks them)
  std::atomic<bool> running_{false};
  std::thread worker_;
};

}  // namespace ros_glue
}  // namespace can_nav
