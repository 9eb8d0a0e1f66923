#include "can_fleet/ros/topside_ros.h"

#include <can_msgs/FleetSummary.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <sensor_msgs/NavSatFix.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <stdexcept>

#include "can_fleet/ros/conversions.h"
#include "marine_io/heading.h"
#include "marine_io/ros/diagnostics.h"
#include "marine_io/ros/params.h"
#include "marine_io/ros/time.h"

namespace can_fleet {

bool loadTopsideParams(const ros::NodeHandle& pnh, TopsideParams* p, std::string* error) {
  marine_io::ParamReader r(pnh, "topside");
  const std::string vehicles = r.required<std::string>("vehicles");
  std::string why;
  if (r.ok() && !core::parseVehicleList(vehicles, &p->vehicles, &why)) {
    r.check(false, "vehicles", why);
  }
  p->cycle_s = r.optional("cycle_s", p->cycle_s);
  p->stale_cycles = r.optional("stale_cycles", p->stale_cycles);
  p->origin_lat_deg = r.optional("origin_lat_deg", p->origin_lat_deg);
  p->origin_lon_deg = r.optional("origin_lon_deg", p->origin_lon_deg);
  p->map_frame = r.optional("map_frame", p->map_frame);
  p->summary_period_s = r.optional("summary_period_s", p->summary_period_s);
  p->vertical_variance_m2 = r.optional("vertical_variance_m2", p->vertical_variance_m2);
  p->moos_enabled = r.optional("moos/enabled", p->moos_enabled);
  auto& c = p->moos;
  c.name = "can_fleet_topside";
  c.host = r.optional("moos/host", c.host);
  c.port = r.optional("moos/port", c.port);
  c.name = r.optional("moos/name", c.name);
  p->moos_lat_origin_deg = r.optional("moos/lat_origin_deg", p->origin_lat_deg);
  p->moos_lon_origin_deg = r.optional("moos/lon_origin_deg", p->origin_lon_deg);
  p->moos_vehicle_type = r.optional("moos/vehicle_type", p->moos_vehicle_type);
  r.check(p->cycle_s > 0.0, "cycle_s", "must be > 0");
  r.check(p->stale_cycles >= 1, "stale_cycles", "must be >= 1");
  r.check(core::MapOrigin(p->origin_lat_deg, p->origin_lon_deg).valid(), "origin_lat_deg",
          "with origin_lon_deg, out of range");
  r.check(p->summary_period_s > 0.0, "summary_period_s", "must be > 0");
  r.check(p->vertical_variance_m2 >= 0.0, "vertical_variance_m2", "must be >= 0");
  r.check(c.port >= 1 && c.port <= 65535, "moos/port", "must be in [1, 65535]");
  r.check(!c.name.empty(), "moos/name", "must not be empty");
  r.check(moos_bridge::core::MoosGrid(p->moos_lat_origin_deg, p->moos_lon_origin_deg,
                                      moos_bridge::core::GridKind::kLocalGrid)
              .valid(),
          "moos/lat_origin_deg", "with moos/lon_origin_deg, out of range");
  core::NodeReport probe;
  probe.name = "probe";
  probe.mode = "probe";
  probe.type = p->moos_vehicle_type;
  std::string unused;
  r.check(core::formatNodeReport(probe, &unused, &why), "moos/vehicle_type",
          "must be non-empty, without ',', '=' or blanks");
  return r.finish(error);
}

TopsideRos::TopsideRos(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
    : nh_(nh),
      pnh_(pnh),
      name_(name),
      origin_(0.0, 0.0),
      grid_(0.0, 0.0, moos_bridge::core::GridKind::kLocalGrid) {
  std::string error;
  if (!loadTopsideParams(pnh_, &p_, &error)) throw std::runtime_error(error);
  origin_ = core::MapOrigin(p_.origin_lat_deg, p_.origin_lon_deg);
  grid_ = moos_bridge::core::MoosGrid(p_.moos_lat_origin_deg, p_.moos_lon_origin_deg,
                                      moos_bridge::core::GridKind::kLocalGrid);
  tracker_.reset(
      new core::FleetTracker(p_.vehicles, p_.cycle_s, p_.stale_cycles, ros::Time::now().toSec()));
  lat_deg_.assign(p_.vehicles.size(), 0.0);
  lon_deg_.assign(p_.vehicles.size(), 0.0);
  for (const auto& v : p_.vehicles) {
    pub_fix_.push_back(nh_.advertise<sensor_msgs::NavSatFix>("topside/" + v.name + "/fix", 10));
  }
  pub_summary_ = nh_.advertise<can_msgs::FleetSummary>("topside/summary", 2);
  pub_markers_ = nh_.advertise<visualization_msgs::MarkerArray>("topside/markers", 2);
  pub_diag_ = nh_.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
  if (p_.moos_enabled) {
    moos_.reset(new moos_bridge::protocol::MoosClient(p_.moos));
    moos_->start();
  }
  sub_uplink_ = nh_.subscribe("modem/uplink", 20, &TopsideRos::onUplink, this);
  summary_timer_ = nh_.createTimer(ros::Duration(p_.summary_period_s),
                                   [this](const ros::TimerEvent&) { publishSummary(); });
  ROS_INFO_STREAM_NAMED(
      name_,
      name_ << ": " << p_.vehicles.size() << " vehicles, cycle " << p_.cycle_s << " s, stale after "
            << p_.stale_cycles << " cycles"
            << (p_.moos_enabled ? ", NODE_REPORTs to MOOSDB port " + std::to_string(p_.moos.port)
                                : std::string()));
}

TopsideRos::~TopsideRos() {
  if (moos_) moos_->stop();
  summary_timer_.stop();
}

void TopsideRos::onUplink(const can_msgs::ModemData::ConstPtr& msg) {
  const double rx_s =
      msg->header.stamp.isZero() ? ros::Time::now().toSec() : msg->header.stamp.toSec();
  std::lock_guard<std::mutex> lk(mutex_);
  const core::UplinkOutcome o =
      tracker_->onUplink(msg->src, msg->data.data(), msg->data.size(), rx_s);
  if (o.kind == core::UplinkOutcome::kMalformed) {
    ROS_WARN_STREAM_THROTTLE_NAMED(10.0, name_,
                                   name_ << ": uplink from modem " << msg->src
                                         << " dropped: " << core::statusErrorName(o.error));
  }
  if (o.kind != core::UplinkOutcome::kAccepted) return;
  const core::VehicleTrack& t = tracker_->vehicles()[o.vehicle];
  const core::StatusReport& r = t.last;
  double lat = 0, lon = 0;
  if (!r.position_valid ||
      !origin_.toGeodetic(r.east_m, r.north_m, r.depth_valid ? r.depth_m : 0.0, &lat, &lon)) {
    return;
  }
  lat_deg_[o.vehicle] = lat;
  lon_deg_[o.vehicle] = lon;
  sensor_msgs::NavSatFix fix;
  if (reportToFix(r, lat, lon, p_.map_frame, p_.vertical_variance_m2, &fix)) {
    pub_fix_[o.vehicle].publish(fix);
    ++fixes_;
  }
  if (moos_) postNodeReport(t, lat, lon);
}

void TopsideRos::postNodeReport(const core::VehicleTrack& t, double lat_deg, double lon_deg) {
  const core::StatusReport& r = t.last;
  core::NodeReport n;
  n.name = t.id.name;
  n.type = p_.moos_vehicle_type;
  n.mode = core::nodeReportMode(r);
  n.lat_deg = lat_deg;
  n.lon_deg = lon_deg;
  n.speed_mps = r.speed_valid ? r.speed_mps : NAN;
  n.heading_deg = r.heading_valid ? r.heading_rad * 180.0 / marine_io::kHeadingPi : NAN;
  n.depth_m = r.depth_valid ? r.depth_m : 0.0;
  n.time_s = r.time_s;
  if (!grid_.forward(lat_deg, lon_deg, &n.x_m, &n.y_m)) n.x_m = NAN;
  std::string text, why;
  // NodeRecord needs SPD and HDG: a report without them is no NODE_REPORT.
  if (!core::formatNodeReport(n, &text, &why)) {
    ++node_reports_refused_;
    last_refusal_ = why;
    return;
  }
  if (moos_->notify("NODE_REPORT", text)) ++node_reports_;
}

void TopsideRos::publishSummary() {
  using diagnostic_msgs::DiagnosticStatus;
  const double now = ros::Time::now().toSec();
  can_msgs::FleetSummary::Ptr s(new can_msgs::FleetSummary(
      marine_io::stampedMessage<can_msgs::FleetSummary>(ros::Time::now(), p_.map_frame)));
  visualization_msgs::MarkerArray::Ptr markers(new visualization_msgs::MarkerArray);
  diagnostic_msgs::DiagnosticArray::Ptr diag(new diagnostic_msgs::DiagnosticArray);
  diag->header.stamp = s->header.stamp;
  std::lock_guard<std::mutex> lk(mutex_);
  s->cycle = p_.cycle_s;
  s->stale_cycles = static_cast<uint32_t>(p_.stale_cycles);
  s->foreign_packets = tracker_->foreign();
  for (const auto& d : tracker_->dropped()) {
    s->dropped.push_back(d.first + "=" + std::to_string(d.second));
  }
  marine_io::DiagnosticBuilder link(name_ + ": uplink", "can_fleet");
  link.level(DiagnosticStatus::OK, "decoding");
  link.add("fixes", fixes_).add("foreign_packets", tracker_->foreign());
  for (const auto& d : tracker_->dropped()) link.add("dropped/" + d.first, d.second);
  if (moos_) {
    const auto st = moos_->status();
    link.add("moos_connected", st.connected)
        .add("node_reports", node_reports_)
        .add("node_reports_refused", node_reports_refused_);
    if (!last_refusal_.empty()) link.add("last_refusal", last_refusal_);
    if (!st.connected) link.raise(DiagnosticStatus::WARN, "MOOSDB not connected");
  }
  diag->status.push_back(link.status());

  const auto& tracks = tracker_->vehicles();
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    const bool stale = tracker_->stale(i, now);
    const double rx_age = tracker_->rxAge(i, now);
    s->vehicles.push_back(
        trackToMsg(tracks[i], lat_deg_[i], lon_deg_[i], stale, rx_age, now, p_.map_frame));
    const can_msgs::VehicleReport& v = s->vehicles.back();
    vehicleMarkers(v, static_cast<int>(i), p_.map_frame, markers.get());

    marine_io::DiagnosticBuilder d(name_ + ": " + v.name, "modem " + std::to_string(v.modem_id));
    d.level(DiagnosticStatus::OK, "reporting");
    if (stale) {
      d.raise(DiagnosticStatus::WARN, v.received ? "stale: no report for more than " +
                                                       std::to_string(p_.stale_cycles) + " cycles"
                                                 : "stale: never reported");
    }
    if (v.received && v.diverged) d.raise(DiagnosticStatus::WARN, "filter diverged");
    d.add("stale", stale)
        .add("received", static_cast<bool>(v.received))
        .add("rx_age_s", rx_age)
        .add("age_s", v.age)
        .add("estimator", v.estimator)
        .add("initialized", static_cast<bool>(v.initialized))
        .add("diverged", static_cast<bool>(v.diverged))
        .add("helm_mode", v.helm_mode)
        .add("battery_percent", static_cast<int>(v.battery_percent))
        .add("fault", v.fault)
        .add("packets_ok", v.packets_ok)
        .add("packets_bad", v.packets_bad)
        .add("duplicates", v.duplicates)
        .add("missed_cycles", v.missed_cycles);
    diag->status.push_back(d.status());
  }
  pub_summary_.publish(s);
  pub_markers_.publish(markers);
  pub_diag_.publish(diag);
}

}  // namespace can_fleet
