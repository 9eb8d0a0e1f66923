#include "can_nav/ros/can_nav_ros.h"

#include "can_nav/ros/nav_diagnostics.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include <can_msgs/ActuatorState.h>
#include <can_msgs/Depth.h>
#include <can_msgs/Dvl.h>
#include <can_msgs/Innovation.h>
#include <can_msgs/NavStatus.h>
#include <can_msgs/OwttRange.h>
#include <can_msgs/SoundSpeedProfile.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>  // NODELET_* macros, named by getName()
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <visualization_msgs/MarkerArray.h>

#include <marine_io/ros/time.h>

namespace can_nav {
namespace ros_glue {
namespace {

using Clock = std::chrono::steady_clock;

const char* const kInputNames[] = {"actuators", "imu", "depth", "dvl", "gps", "ship_gps", "range"};

double secondsBetween(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

double secondsSinceEpoch(Clock::time_point t) {
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}

// An input's stamp: its header's, a range's TOA.
template <class M>
double stampOf(const M& msg) {
  return msg.header.stamp.toSec();
}
double stampOf(const can_msgs::OwttRange& msg) {
  return toaOf(msg);
}

}  // namespace

CanNavRos::CanNavRos(const ::ros::NodeHandle& nh, const ::ros::NodeHandle& pnh,
                     const std::string& name)
    : name_(name), nh_(nh), pnh_(pnh) {
  std::string error;
  if (!loadNodeParams(pnh_, name_, &node_params_, &nav_params_, &model_, &error))
    throw std::runtime_error(error);
  nav_.reset(new core::NavigatorBank(nav_params_, model_));
  if (!nav_->configError().empty())
    throw std::runtime_error("filter configuration: " + nav_->configError());
  nav_->setUpdateCallback([this](const core::UpdateRecord& r) { onUpdate(r); });
  profile_ = node_params_.sound_speed_profile;
  applySoundSpeedProfile();
  if (!node_params_.origin_from_first_fix) {
    frame_ = std::make_shared<const core::LocalFrame>(
        node_params_.origin_latitude, node_params_.origin_longitude, node_params_.origin_height);
    out_frame_ = frame_;
  }

  odom_pub_ = pnh_.advertise<nav_msgs::Odometry>("odom", 10);
  ship_odom_pub_ = pnh_.advertise<nav_msgs::Odometry>("ship/odom", 10);
  fix_pub_ = pnh_.advertise<sensor_msgs::NavSatFix>("fix", 10);
  innovation_pub_ = pnh_.advertise<can_msgs::Innovation>("innovation", 50);
  status_pub_ = pnh_.advertise<can_msgs::NavStatus>("status", 1, true);
  diag_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 1);
  // Latched, and every message carries the whole set, so an rviz started late sees it all.
  if (node_params_.publish_markers)
    marker_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
  markers_.reset(new NavMarkers(node_params_));
  if (node_params_.publish_tf) tf_.reset(new tf2_ros::TransformBroadcaster());

  subscribe();  // before the worker starts: it reads the topic names
  last_report_ = last_markers_ = Clock::now();
  running_ = true;
  worker_ = std::thread(&CanNavRos::run, this);
  NODELET_INFO("can_nav running: estimator %s, origin %s",
               core::variantName(nav_params_.variant).c_str(),
               out_frame_ ? "from parameters" : "from the first GPS fix");
}

CanNavRos::~CanNavRos() {
  // Subscribers first, so no callback can queue while the worker winds down.
  for (auto& s : subs_) s.shutdown();
  running_ = false;
  cv_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void CanNavRos::enqueue(Item item) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (queue_.size() >= static_cast<size_t>(node_params_.max_queue)) {
      queue_.pop_front();
      ++dropped_in_queue_;
    }
    queue_.push_back(std::move(item));
  }
  cv_.notify_one();
}

std::shared_ptr<const core::LocalFrame> CanNavRos::frameFor(const sensor_msgs::NavSatFix* fix) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!frame_ && fix && isUsableFix(*fix)) {
    frame_ = std::make_shared<const core::LocalFrame>(fix->latitude, fix->longitude, 0.0);
    NODELET_INFO("origin from the first fix: %.8f, %.8f", fix->latitude, fix->longitude);
  }
  return frame_;
}

template <class M, class Convert>
void CanNavRos::subscribeInput(Input input, const std::string& name, Convert convert) {
  stats_[input].topic = nh_.resolveName(name);
  subs_.push_back(nh_.subscribe<M>(name, node_params_.queue_size,
                                   [this, input, convert](const boost::shared_ptr<const M>& msg) {
                                     Item item;
                                     item.input = input;
                                     item.received = Clock::now();
                                     item.stamp = stampOf(*msg);
                                     convert(*msg, &item);
                                     item.m.received_s = secondsSinceEpoch(item.received);
                                     enqueue(std::move(item));
                                   }));
}

void CanNavRos::subscribe() {
  using core::Sensor;
  subscribeInput<can_msgs::ActuatorState>(
      kActuators, "actuators",
      [](const can_msgs::ActuatorState& msg, Item* it) { it->m = fromActuatorState(msg); });
  subscribeInput<sensor_msgs::Imu>(kImu, "imu/data", [](const sensor_msgs::Imu& msg, Item* it) {
    if (!fromImu(msg, &it->m)) it->refused = "invalid";
  });
  subscribeInput<can_msgs::Depth>(
      kDepth, "depth", [](const can_msgs::Depth& msg, Item* it) { it->m = fromDepth(msg); });
  subscribeInput<can_msgs::Dvl>(kDvl, "dvl", [](const can_msgs::Dvl& msg, Item* it) {
    if (!fromDvl(msg, &it->m)) it->refused = "invalid";
  });
  for (const Input in : {kGps, kShipGps}) {
    const Sensor sensor = in == kGps ? Sensor::kVehicleGps : Sensor::kShipGps;
    subscribeInput<sensor_msgs::NavSatFix>(
        in, in == kGps ? "gps/fix" : "ship/fix",
        [this, sensor](const sensor_msgs::NavSatFix& msg, Item* it) {
          const std::shared_ptr<const core::LocalFrame> frame = frameFor(&msg);
          if (!frame || !fromNavSatFix(msg, *frame, sensor, &it->m)) it->refused = "no_fix";
        });
  }
  subscribeInput<can_msgs::OwttRange>(
      kRange, "owtt", [this](const can_msgs::OwttRange& msg, Item* it) {
        const std::shared_ptr<const core::LocalFrame> frame = frameFor(nullptr);
        it->m = fromOwttRange(msg, frame.get(), node_params_.range_rate_from_doppler);
        if (msg.ship_position_valid && !it->m.range.has_ship_position) it->noted = "no_origin";
      });
  // A CTD on the vehicle (or a cast from the ship) may send a new profile at any time; the
  // worker takes the newest at its next batch.
  subs_.push_back(nh_.subscribe<can_msgs::SoundSpeedProfile>(
      "sound_speed_profile", 1, [this](const can_msgs::SoundSpeedProfile::ConstPtr& m) {
        std::unique_ptr<marine_io::SoundSpeedProfile> p(new marine_io::SoundSpeedProfile);
        std::string why;
        const bool ok = marine_io::makeSoundSpeedProfile(m->depth, m->sound_speed, p.get(), &why);
        std::lock_guard<std::mutex> lock(mutex_);
        if (!ok) {
          ++profiles_rejected_;
          NODELET_WARN_THROTTLE(10.0, "sound_speed_profile refused (%s): kept the last one",
                                why.c_str());
          return;
        }
        p->source = nh_.resolveName("sound_speed_profile");
        incoming_profile_ = std::move(p);
        cv_.notify_one();
      }));
  for (int i = 0; i < kNumInputs; ++i)
    NODELET_INFO("input %s: %s", kInputNames[i], stats_[i].topic.c_str());
}

void CanNavRos::applySoundSpeedProfile() {
  if (!nav_->setSoundSpeedProfile(profile_)) {
    NODELET_WARN("the filter refused the sound-speed profile from %s", profile_.source.c_str());
    profile_ = marine_io::SoundSpeedProfile();
  } else if (!profile_.depth_m.empty()) {
    NODELET_INFO("sound speed from the profile %s (%zu depths)", profile_.source.c_str(),
                 profile_.depth_m.size());
  }
}

void CanNavRos::run() {
  Clock::time_point last_input = Clock::now();
  while (running_) {
    std::deque<Item> batch;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait_for(lock, std::chrono::milliseconds(50),
                   [this] { return !queue_.empty() || !running_; });
      batch.swap(queue_);
      dropped_ += dropped_in_queue_;
      dropped_in_queue_ = 0;
      out_frame_ = frame_;
      if (incoming_profile_) {
        profile_ = std::move(*incoming_profile_);
        incoming_profile_.reset();
        applySoundSpeedProfile();
      }
    }
    if (!running_) break;
    const Clock::time_point now = Clock::now();
    if (!batch.empty()) {
      for (const Item& item : batch) handle(item);
      nav_->processReady();
      last_input = now;
      flushed_ = false;
    } else if (!flushed_ && secondsBetween(last_input, now) > node_params_.idle_flush_timeout) {
      // The reorder buffer holds the last reorder_window of inputs until newer ones arrive; at
      // the end of a bag or during a sensor outage nothing newer comes, so flush it.
      nav_->processUntil(newest_stamp_);
      flushed_ = true;
    }
    publishEstimate();
    if (node_params_.publish_markers && markers_->dirty() &&
        secondsBetween(last_markers_, now) >= node_params_.marker_period) {
      last_markers_ = now;
      publishMarkers();
    }
    if (secondsBetween(last_report_, now) >= node_params_.diagnostics_period)
      publishStatusAndDiagnostics(now);
  }
}

void CanNavRos::glueReject(const std::string& reason, const std::string& sensor) {
  ++glue_rejections_[reason + ":" + sensor];
}

void CanNavRos::resetFilter(const std::string& why) {
  NODELET_WARN("resetting the filter: %s", why.c_str());
  nav_.reset(new core::NavigatorBank(nav_params_, model_));
  nav_->setUpdateCallback([this](const core::UpdateRecord& r) { onUpdate(r); });
  applySoundSpeedProfile();
  newest_stamp_ = -1e300;
  last_output_time_ = -1e300;
  ++resets_;
  clearDisplayState();
}

void CanNavRos::clearDisplayState() {
  awaiting_odom_.clear();
  if (markers_) markers_->clear();
}

void CanNavRos::handle(const Item& item) {
  InputStats& st = stats_[item.input];
  const char* sensor = kInputNames[item.input];
  ++st.count;
  st.seen = true;
  st.last_received = item.received;
  const double t = item.stamp;
  const double previous = st.last_stamp;
  st.last_stamp = t;
  // The glue's one check of its own: the time-jump reset below needs a stamp that was set.
  if (!std::isfinite(t) || t <= 0.0) {
    glueReject("bad_stamp", sensor);
    return;
  }
  // A looping bag or a restarted simulator sends time backwards: start over rather than reject
  // everything until the clock catches up with the old newest stamp. The jump must show in this
  // sensor's own stamps too, so one sensor with a clock far ahead cannot reset the filter on
  // every message of the others.
  const double jump = node_params_.time_jump_threshold;
  if (t < newest_stamp_ - jump && t < previous - jump) {
    std::ostringstream why;
    why << std::fixed << std::setprecision(3) << sensor << " stamp " << t << " is "
        << newest_stamp_ - t << " s behind the newest input";
    resetFilter(why.str());
  }
  newest_stamp_ = std::max(newest_stamp_, t);
  if (item.refused) {
    glueReject(item.refused, sensor);
    return;
  }
  if (item.noted) glueReject(item.noted, sensor);
  nav_->add(item.m);  // the core checks it and counts what it refuses
}

void CanNavRos::onUpdate(const core::UpdateRecord& rec) {
  if (rec.sensor == core::Sensor::kRange && rec.measurement.sensor == core::Sensor::kRange) {
    // The range as fused (its TOA repaired, if it was), and inside the update the reporting
    // member's state is the one right after it.
    awaiting_odom_.push_back(rec.measurement.received_s);
    markers_->addRange(rec.time, nav_->best().rangeGeometry(rec.measurement.range), rec.accepted);
  }
  can_msgs::Innovation::Ptr msg(new can_msgs::Innovation);
  auto finite = [](double v) { return std::isfinite(v); };
  if (!toInnovation(rec, msg.get()) ||
      !std::all_of(msg->innovation.begin(), msg->innovation.end(), finite) ||
      !std::all_of(msg->innovation_variance.begin(), msg->innovation_variance.end(), finite) ||
      !finite(msg->nis) || !finite(msg->gate)) {
    ++nan_outputs_;
    return;
  }
  innovation_pub_.publish(msg);
}

void CanNavRos::publishEstimate() {
  if (!nav_->initialized() || !out_frame_) return;
  const core::Estimate est = nav_->estimate();
  // A fused range is the correction a helm waits for: it goes out at once, not at the next
  // output_period tick (that alone was 0-100 ms of range -> odometry latency).
  const bool range_fused = !awaiting_odom_.empty();
  // A range that came after a later-stamped input is re-filtered into the estimate at that
  // input's stamp, already published: publish the corrected estimate again at the same stamp
  // (odometry and fix; tf refuses a repeated stamp) rather than wait for the next input.
  const bool repeat = range_fused && est.time == last_output_time_;
  if (!repeat && (est.time <= last_output_time_ ||
                  (!range_fused && !(est.time >= last_output_time_ + node_params_.output_period))))
    return;
  last_output_time_ = est.time;

  nav_msgs::Odometry::Ptr odom(new nav_msgs::Odometry);
  nav_msgs::Odometry::Ptr ship(new nav_msgs::Odometry);
  sensor_msgs::NavSatFix::Ptr fix(new sensor_msgs::NavSatFix);
  const bool converted =
      toOdometry(est, est.pose_cov, est.twist_cov, node_params_.frames, odom.get()) &&
      toShipOdometry(est, est.ship_cov, node_params_.frames, ship.get()) &&
      toNavSatFix(est, *out_frame_, node_params_.frames.base, fix.get());
  // One bad number poisons every consumer downstream; skip the whole output set instead.
  if (!converted || !isFinite(*odom) || !isFinite(*ship) || !isFinite(*fix)) {
    ++nan_outputs_;
    NODELET_WARN_THROTTLE(5.0, "estimate at %.3f is not finite; not published (%llu so far)",
                          est.time, static_cast<unsigned long long>(nan_outputs_));
    return;
  }
  odom_pub_.publish(odom);
  const double published_s = secondsSinceEpoch(Clock::now());
  for (const double received_s : awaiting_odom_) range_latency_.add(published_s - received_s);
  awaiting_odom_.clear();
  ship_odom_pub_.publish(ship);
  fix_pub_.publish(fix);
  markers_->addEstimate(est, nav_->shipInitialized());
  if (tf_ && !repeat) {
    geometry_msgs::TransformStamped tf;
    tf.header = odom->header;
    tf.child_frame_id = odom->child_frame_id;
    tf.transform.translation.x = odom->pose.pose.position.x;
    tf.transform.translation.y = odom->pose.pose.position.y;
    tf.transform.translation.z = odom->pose.pose.position.z;
    tf.transform.rotation = odom->pose.pose.orientation;
    tf_->sendTransform(tf);
  }
}

void CanNavRos::publishMarkers() {
  const bool have_estimate = nav_->initialized() && last_output_time_ > -1e299;
  visualization_msgs::MarkerArray::Ptr array(new visualization_msgs::MarkerArray(
      markers_->build(nav_->estimate(), have_estimate, nav_->shipInitialized())));
  if (!array->markers.empty()) marker_pub_.publish(array);
}

void CanNavRos::publishStatusAndDiagnostics(Clock::time_point now) {
  const double dt = secondsBetween(last_report_, now);
  last_report_ = now;
  const core::Estimate est = nav_->estimate();

  can_msgs::NavStatus::Ptr status(new can_msgs::NavStatus);
  status->header.stamp = marine_io::toRosTimeOr(est.time);
  status->header.frame_id = node_params_.frames.map;
  status->estimator = core::variantName(nav_params_.variant);
  status->initialized = nav_->initialized();
  status->diverged = nav_->diverged();
  status->nis_window_mean = nav_->rangeNisMean();
  status->ranges_used = static_cast<uint32_t>(nav_->rangesUsed());
  status->ranges_rejected = static_cast<uint32_t>(nav_->rangesRejected());
  status->heading_bias = est.heading_bias;
  status->current_east = est.current(1);
  status->current_north = est.current(0);
  std::map<std::string, uint64_t> all = nav_->rejections();
  for (const auto& kv : glue_rejections_) all[kv.first] += kv.second;
  if (dropped_) all["queue_overflow:input"] = dropped_;
  if (nan_outputs_) all["nan:output"] = nan_outputs_;
  if (markers_->nanMarkers()) all["nan:marker"] = markers_->nanMarkers();
  if (!node_params_.sound_speed_profile_error.empty()) all["bad_profile:param"] = 1;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (profiles_rejected_) all["bad_profile:topic"] = profiles_rejected_;
  }
  for (const auto& kv : all)
    status->rejection_reasons.push_back(kv.first + "=" + std::to_string(kv.second));
  if (!std::isfinite(status->nis_window_mean)) status->nis_window_mean = 0.0;
  if (std::isfinite(status->heading_bias) && std::isfinite(status->current_east) &&
      std::isfinite(status->current_north)) {
    status_pub_.publish(status);
  } else {
    ++nan_outputs_;
  }

  diagnostic_msgs::DiagnosticArray::Ptr diag(new diagnostic_msgs::DiagnosticArray);
  diag->header.stamp = ::ros::Time::now();
  FilterReport r;
  r.node_name = name_;
  r.estimator = status->estimator;
  r.initialized = status->initialized;
  r.diverged = status->diverged;
  r.filter_time = est.time;
  r.ranges_used = nav_->rangesUsed();
  r.ranges_rejected = nav_->rangesRejected();
  r.ranges_fused_late = nav_->lateRanges();
  r.inputs_refiltered = nav_->refiltered();
  r.ship_manoeuvres = nav_->shipManoeuvres();
  r.clock_second_repairs = nav_->best().clockSecondRepairs();
  r.range_scale = est.range_scale;
  r.range_scale_sigma = est.range_scale_sigma;
  r.sound_speed_source = profile_.depth_m.empty() ? "ranges" : profile_.source;
  r.range_nis_window_mean = status->nis_window_mean;
  for (int i = 0; i < nav_->size(); ++i) r.hypothesis_names.push_back(nav_->hypothesisName(i));
  r.hypothesis_weights = nav_->weights();
  r.resets = resets_;
  r.nan_outputs = nan_outputs_;
  r.queue_dropped = dropped_;
  r.nan_markers = markers_->nanMarkers();
  r.range_circles_without_clone = markers_->rangesWithoutClone();
  r.latency_p50 = range_latency_.percentile(50.0);
  r.latency_p99 = range_latency_.percentile(99.0);
  r.latency_max = range_latency_.max();
  r.latency_window = range_latency_.size();
  r.latency_count = range_latency_.total();
  r.rejections = all;
  diag->status.push_back(filterDiagnostics(r));

  // The filter cannot run without these three; the others are optional or intermittent.
  const bool required[kNumInputs] = {
      nav_params_.dynamic_model, true, true, nav_params_.use_dvl, false, false, false};
  for (int i = 0; i < kNumInputs; ++i) {
    InputStats& st = stats_[i];
    const double rate = dt > 0.0 ? static_cast<double>(st.count - st.count_at_last_report) / dt : 0;
    st.count_at_last_report = st.count;
    const double age = st.seen ? secondsBetween(st.last_received, now) : -1.0;
    diag->status.push_back(inputDiagnostics(name_, kInputNames[i], st.topic, st.count, rate, age,
                                            st.last_stamp, required[i],
                                            node_params_.input_timeout));
  }
  diag_pub_.publish(diag);
}

}  // namespace ros_glue
}  // namespace can_nav
