#include "moos_bridge/ros/conversions.h"

#include <cmath>

#include "marine_io/heading.h"
#include "marine_io/ros/time.h"

namespace moos_bridge {

bool fixToCore(const sensor_msgs::NavSatFix& msg, core::NavFix* out) {
  if (!std::isfinite(msg.latitude) || !std::isfinite(msg.longitude) ||
      !std::isfinite(msg.altitude) || msg.status.status < sensor_msgs::NavSatStatus::STATUS_FIX) {
    return false;
  }
  out->lat_deg = msg.latitude;
  out->lon_deg = msg.longitude;
  out->depth_m = -msg.altitude;
  if (msg.position_covariance_type == sensor_msgs::NavSatFix::COVARIANCE_TYPE_UNKNOWN) {
    out->var_east_m2 = out->var_north_m2 = -1.0;
    out->cov_en_m2 = 0.0;
  } else {
    // NavSatFix covariance is ENU, row-major.
    out->var_east_m2 = msg.position_covariance[0];
    out->var_north_m2 = msg.position_covariance[4];
    out->cov_en_m2 = msg.position_covariance[1];
  }
  return true;
}

bool odomToCore(const nav_msgs::Odometry& msg, core::NavMotion* out) {
  const auto& q = msg.pose.pose.orientation;
  const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  const auto& v = msg.twist.twist.linear;
  if (!std::isfinite(n) || n < 1e-9 || !std::isfinite(v.x) || !std::isfinite(v.y) ||
      !std::isfinite(v.z)) {
    return false;
  }
  const double w = q.w / n, x = q.x / n, y = q.y / n, z = q.z / n;
  // Rotation body (FLU) -> map (ENU), first two rows.
  const double r00 = 1 - 2 * (y * y + z * z), r01 = 2 * (x * y - w * z), r02 = 2 * (x * z + w * y);
  const double r10 = 2 * (x * y + w * z), r11 = 1 - 2 * (x * x + z * z), r12 = 2 * (y * z - w * x);
  const double yaw_enu = std::atan2(r10, r00);
  const double ve = r00 * v.x + r01 * v.y + r02 * v.z;
  const double vn = r10 * v.x + r11 * v.y + r12 * v.z;
  out->heading_rad = marine_io::yawEnuToHeadingNed(yaw_enu);
  out->speed_mps = std::hypot(ve, vn);
  return true;
}

core::FilterHealth statusToCore(const can_msgs::NavStatus& msg) {
  // The message's bools are uint8 (ROS msg bool).
  return core::FilterHealth{true,
                            msg.estimator,
                            msg.initialized != 0,
                            msg.diverged != 0,
                            msg.ranges_used,
                            msg.ranges_rejected};
}

can_msgs::HelmCommand setpointToHelm(const core::HelmSetpoint& sp, double max_pitch_rad) {
  can_msgs::HelmCommand c;
  c.header.stamp = marine_io::toRosTimeOr(sp.stamp_s);
  c.mode = can_msgs::HelmCommand::HEADING_DEPTH_SPEED;
  c.heading = sp.heading_rad;
  c.depth = sp.depth_m;
  c.speed = sp.speed_mps;
  c.max_pitch = max_pitch_rad;
  return c;
}

}  // namespace moos_bridge
