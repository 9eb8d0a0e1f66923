#include "can_fleet/ros/status_reporter_ros.h"

#include <can_msgs/ModemData.h>
#include <diagnostic_msgs/DiagnosticArray.h>

#include <stdexcept>

#include "can_fleet/ros/conversions.h"
#include "marine_io/ros/diagnostics.h"
#include "marine_io/ros/params.h"
#include "marine_io/ros/time.h"

namespace can_fleet {

bool loadReporterParams(const ros::NodeHandle& pnh, ReporterParams* p, std::string* error) {
  marine_io::ParamReader r(pnh, "status_reporter");
  p->vehicle_name = r.optional<std::string>("vehicle_name", pnh.getNamespace());
  p->modem_id = r.required<int>("modem_id");
  p->dest_modem_id = r.optional("dest_modem_id", p->dest_modem_id);
  p->period_s = r.optional("period_s", p->period_s);
  p->map_frame = r.optional("map_frame", p->map_frame);
  p->diagnostics_period_s = r.optional("diagnostics_period_s", p->diagnostics_period_s);
  r.check(p->modem_id >= 0 && p->modem_id <= 255, "modem_id", "must be in [0, 255]");
  r.check(p->dest_modem_id >= 0 && p->dest_modem_id <= 255, "dest_modem_id", "must be in [0, 255]");
  r.check(p->period_s > 0.0, "period_s", "must be > 0");
  r.check(p->diagnostics_period_s > 0.0, "diagnostics_period_s", "must be > 0");
  return r.finish(error);
}

StatusReporterRos::StatusReporterRos(ros::NodeHandle nh, ros::NodeHandle pnh,
                                     const std::string& name)
    : nh_(nh), pnh_(pnh), name_(name) {
  std::string error;
  if (!loadReporterParams(pnh_, &p_, &error)) throw std::runtime_error(error);
  pub_payload_ = nh_.advertise<can_msgs::ModemData>("modem/uplink_payload", 2, true);
  pub_diag_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  sub_odom_ = nh_.subscribe("can_nav/odom", 10, &StatusReporterRos::onOdom, this);
  sub_status_ = nh_.subscribe("can_nav/status", 2, &StatusReporterRos::onStatus, this);
  sub_frontseat_ = nh_.subscribe("frontseat/status", 2, &StatusReporterRos::onFrontseat, this);
  report_timer_ =
      nh_.createTimer(ros::Duration(p_.period_s), [this](const ros::TimerEvent&) { report(); });
  diag_timer_ = nh_.createTimer(ros::Duration(p_.diagnostics_period_s),
                                [this](const ros::TimerEvent&) { publishDiagnostics(); });
  ROS_INFO_STREAM_NAMED(name_, name_ << ": " << p_.vehicle_name << " reports as modem "
                                     << p_.modem_id << " every " << p_.period_s << " s");
}

void StatusReporterRos::onOdom(const nav_msgs::Odometry::ConstPtr& msg) {
  std::lock_guard<std::mutex> lk(mutex_);
  if (msg->header.frame_id != p_.map_frame) {
    ++refused_["odom_frame"];
    return;
  }
  core::NavEstimate e;
  if (!odomToEstimate(*msg, &e)) {
    ++refused_["odom_not_finite"];
    return;
  }
  builder_.setEstimate(e);
}

void StatusReporterRos::onStatus(const can_msgs::NavStatus::ConstPtr& msg) {
  std::lock_guard<std::mutex> lk(mutex_);
  builder_.setHealth(statusToHealth(*msg));
}

void StatusReporterRos::onFrontseat(const iver3_interface::FrontseatStatus::ConstPtr& msg) {
  std::lock_guard<std::mutex> lk(mutex_);
  builder_.setFrontseat(frontseatToCore(*msg));
}

void StatusReporterRos::report() {
  const ros::Time now = ros::Time::now();
  std::lock_guard<std::mutex> lk(mutex_);
  const core::StatusReport r = builder_.next(now.toSec());
  core::StatusBytes bytes;
  const core::StatusError err = core::encodeStatus(r, &bytes);
  if (err != core::StatusError::kNone) {
    ++refused_[std::string("encode_") + core::statusErrorName(err)];
    return;
  }
  ++encoded_;
  can_msgs::ModemData::Ptr m(
      new can_msgs::ModemData(marine_io::stampedMessage<can_msgs::ModemData>(now, "")));
  m->src = p_.modem_id;
  m->dest = p_.dest_modem_id;
  m->rate = 0;  // one FH-FSK frame: the packet's size
  m->data.assign(bytes.begin(), bytes.end());
  pub_payload_.publish(m);
}

void StatusReporterRos::publishDiagnostics() {
  using diagnostic_msgs::DiagnosticStatus;
  diagnostic_msgs::DiagnosticArray::Ptr arr(new diagnostic_msgs::DiagnosticArray);
  arr->header.stamp = ros::Time::now();
  marine_io::DiagnosticBuilder d(name_ + ": status uplink", p_.vehicle_name);
  std::lock_guard<std::mutex> lk(mutex_);
  const auto& c = builder_.counters();
  d.level(DiagnosticStatus::OK, builder_.haveEstimate() ? "reporting" : "no estimate yet");
  if (!builder_.haveEstimate()) d.raise(DiagnosticStatus::WARN, "");
  d.add("modem_id", p_.modem_id)
      .add("reports", c.reports)
      .add("encoded", encoded_)
      .add("bad_estimates", c.bad_estimates)
      .add("bad_covariances", c.bad_covariances);
  for (const auto& r : refused_) d.add("refused/" + r.first, r.second);
  arr->status.push_back(d.status());
  pub_diag_.publish(arr);
}

}  // namespace can_fleet
