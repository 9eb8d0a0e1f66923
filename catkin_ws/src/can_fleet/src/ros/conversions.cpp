#include "can_fleet/ros/conversions.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "can_fleet/core/ellipse.h"
#include "marine_io/ros/time.h"
#include "moos_bridge/ros/conversions.h"

namespace can_fleet {

bool odomToEstimate(const nav_msgs::Odometry& msg, core::NavEstimate* out) {
  const auto& p = msg.pose.pose.position;
  const double t = msg.header.stamp.toSec();
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || t <= 0.0) return false;
  core::NavEstimate e;
  e.time_s = t;
  e.east_m = p.x;
  e.north_m = p.y;
  e.depth_m = -p.z;
  const auto& c = msg.pose.covariance;
  e.var_east_m2 = c[0];
  e.cov_en_m2 = c[1];
  e.var_north_m2 = c[7];
  // ROS's convention for "covariance unknown" is all zeros.
  e.covariance_valid = c[0] != 0.0 || c[7] != 0.0 || c[1] != 0.0;
  moos_bridge::core::NavMotion m;
  if (moos_bridge::odomToCore(msg, &m)) {
    e.heading_valid = e.speed_valid = true;
    e.heading_rad = m.heading_rad;
    e.speed_mps = m.speed_mps;
  }
  *out = e;
  return true;
}

core::NavHealth statusToHealth(const can_msgs::NavStatus& msg) {
  core::NavHealth h;
  h.estimator = msg.estimator;
  h.initialized = msg.initialized != 0;
  h.diverged = msg.diverged != 0;
  h.ranges_used = msg.ranges_used;
  h.ranges_rejected = msg.ranges_rejected;
  return h;
}

core::FrontseatState frontseatToCore(const iver3_interface::FrontseatStatus& msg) {
  core::FrontseatState f;
  f.mode = msg.mode;
  f.error = msg.error;
  f.battery_percent = msg.battery_percent;
  f.backseat_commanding = msg.backseat_commanding != 0;
  return f;
}

bool reportToFix(const core::StatusReport& r, double lat_deg, double lon_deg,
                 const std::string& frame_id, double vertical_variance_m2,
                 sensor_msgs::NavSatFix* out) {
  ros::Time stamp;
  if (!r.position_valid || !marine_io::toRosTime(r.time_s, &stamp)) return false;
  auto f = marine_io::stampedMessage<sensor_msgs::NavSatFix>(stamp, frame_id);
  f.status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
  f.status.service = 0;
  f.latitude = lat_deg;
  f.longitude = lon_deg;
  f.altitude = r.depth_valid ? -r.depth_m : 0.0;
  if (r.ellipse_valid) {
    core::Ellipse e{r.sigma_major_m, r.sigma_minor_m, r.orientation_rad};
    double ee = 0, en = 0, nn = 0;
    core::covarianceFromEllipse(e, &ee, &en, &nn);
    f.position_covariance = {ee, en, 0.0, en, nn, 0.0, 0.0, 0.0, vertical_variance_m2};
    f.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_KNOWN;
  } else {
    f.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_UNKNOWN;
  }
  *out = f;
  return true;
}

can_msgs::VehicleReport trackToMsg(const core::VehicleTrack& t, double lat_deg, double lon_deg,
                                   bool stale, double rx_age_s, double now_s,
                                   const std::string& frame_id) {
  const core::StatusReport& r = t.last;
  can_msgs::VehicleReport v = marine_io::stampedMessage<can_msgs::VehicleReport>(
      t.received ? marine_io::toRosTimeOr(r.time_s) : ros::Time(), frame_id);
  v.name = t.id.name;
  v.modem_id = t.id.modem_id;
  v.received = t.received;
  v.stale = stale;
  v.rx_age = rx_age_s;
  v.packets_ok = t.packets_ok;
  v.packets_bad = t.packets_bad;
  v.duplicates = t.duplicates;
  v.missed_cycles = t.missed_cycles;
  v.battery_percent = -1;
  if (!t.received) return v;
  v.age = now_s - r.time_s;
  v.sequence = r.seq;
  v.position_valid = r.position_valid;
  v.east = r.east_m;
  v.north = r.north_m;
  v.latitude = lat_deg;
  v.longitude = lon_deg;
  v.ellipse_valid = r.ellipse_valid;
  v.sigma_major = r.sigma_major_m;
  v.sigma_minor = r.sigma_minor_m;
  v.ellipse_orientation = r.orientation_rad;
  v.depth_valid = r.depth_valid;
  v.depth = r.depth_m;
  v.heading_valid = r.heading_valid;
  v.heading = r.heading_rad;
  v.speed_valid = r.speed_valid;
  v.speed = r.speed_mps;
  v.estimator = core::estimatorName(r.estimator);
  v.initialized = r.initialized;
  v.diverged = r.diverged;
  v.ranges_used = t.ranges_used_since;
  v.ranges_rejected = t.ranges_rejected_since;
  v.ranges_used_total = t.ranges_used_total;
  v.ranges_rejected_total = t.ranges_rejected_total;
  v.helm_mode = core::helmModeName(r.helm);
  v.backseat_commanding = r.backseat_commanding;
  v.battery_percent = static_cast<int16_t>(r.battery_percent);
  v.fault = core::faultCode(r.fault);
  v.clamped = r.clamped;
  return v;
}

void vehicleMarkers(const can_msgs::VehicleReport& v, int index, const std::string& frame_id,
                    visualization_msgs::MarkerArray* out) {
  constexpr double kLabelHeightM = 8.0;
  using visualization_msgs::Marker;
  const bool show = v.received && v.position_valid;
  auto make = [&](const char* ns, int type) {
    Marker m = marine_io::stampedMessage<Marker>(ros::Time(), frame_id);
    m.ns = ns;
    m.id = index;
    m.type = type;
    m.action = show ? Marker::ADD : Marker::DELETE;
    m.pose.position.x = v.east;
    m.pose.position.y = v.north;
    m.pose.position.z = v.depth_valid ? -v.depth : 0.0;
    m.pose.orientation.w = 1.0;
    m.color.a = 1.0;
    m.color.r = v.stale ? 1.0f : 0.1f;
    m.color.g = v.stale ? 0.1f : 0.8f;
    m.color.b = v.stale ? 0.1f : 1.0f;
    return m;
  };
  Marker dot = make("position", Marker::SPHERE);
  dot.scale.x = dot.scale.y = dot.scale.z = 3.0;
  out->markers.push_back(dot);

  Marker ell = make("ellipse_3sigma", Marker::CYLINDER);
  if (!v.ellipse_valid) ell.action = Marker::DELETE;
  // A cylinder's scale is its diameter: 2 * 3 sigma along each axis.
  ell.scale.x = std::max(6.0 * v.sigma_major, 0.01);
  ell.scale.y = std::max(6.0 * v.sigma_minor, 0.01);
  ell.scale.z = 0.1;
  ell.pose.orientation.z = std::sin(0.5 * v.ellipse_orientation);
  ell.pose.orientation.w = std::cos(0.5 * v.ellipse_orientation);
  ell.color.a = 0.35;
  out->markers.push_back(ell);

  Marker label = make("label", Marker::TEXT_VIEW_FACING);
  char text[96];
  std::snprintf(text, sizeof(text), "%s %.0f s%s", v.name.c_str(), v.age, v.stale ? " STALE" : "");
  label.text = text;
  // Read from a ship's view of a fleet hundreds of metres across: text about the height of a
  // small ellipse, north of the vehicle's 3-sigma disc, not on it.
  label.scale.z = kLabelHeightM;
  label.pose.position.y += (v.ellipse_valid ? 3.0 * v.sigma_major : 0.0) + kLabelHeightM;
  out->markers.push_back(label);
}

}  // namespace can_fleet
