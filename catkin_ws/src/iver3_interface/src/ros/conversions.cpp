#include "iver3_interface/ros/conversions.h"

#include <cmath>

#include "marine_io/ros/time.h"

namespace iver3_interface {
using marine_io::stampedMessage;

const char* modeDescription(const std::string& m) {
  if (m == "N") return "normal (backseat set-points)";
  if (m == "S") return "stopped";
  if (m == "P") return "parking";
  if (m == "M") return "manual override";
  if (m == "mP" || m == "Mp") return "manual parking";
  if (m == "A") return "servo";
  if (m == "W") return "mission";
  return "unknown";
}

can_msgs::ActuatorState toActuatorState(const protocol::Osi& o, const Calibration& cal,
                                        const ros::Time& stamp, const std::string& frame_id) {
  auto a = stampedMessage<can_msgs::ActuatorState>(stamp, frame_id);
  a.fin_top = finCountsToRad(cal, kFinTop, o.fins_raw[0]);
  a.fin_bottom = finCountsToRad(cal, kFinBottom, o.fins_raw[1]);
  a.fin_port = finCountsToRad(cal, kFinPort, o.fins_raw[2]);
  a.fin_starboard = finCountsToRad(cal, kFinStarboard, o.fins_raw[3]);
  a.prop_speed = motorCountsToRadPerSec(cal, o.motor_raw);
  a.commanded = true;
  return a;
}

can_msgs::Depth toDepth(const protocol::Osi& o, double variance_m2, const ros::Time& stamp,
                        const std::string& frame_id) {
  auto d = stampedMessage<can_msgs::Depth>(stamp, frame_id);
  d.depth = o.depth_m;
  d.variance = variance_m2;
  return d;
}

sensor_msgs::NavSatFix toFrontseatFix(const protocol::Osi& o, const ros::Time& stamp,
                                      const std::string& frame_id) {
  auto f = stampedMessage<sensor_msgs::NavSatFix>(stamp, frame_id);
  // STATUS_NO_FIX flags this as the UVC's own dead reckoning, not a satellite fix; the GPS fix
  // at the surface is on gps/fix with STATUS_FIX.
  f.status.status = sensor_msgs::NavSatStatus::STATUS_NO_FIX;
  f.status.service = 0;
  f.latitude = o.lat_deg;
  f.longitude = o.lon_deg;
  f.altitude = -o.depth_m;
  f.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_UNKNOWN;
  return f;
}

bool toImu(double roll_frd_rad, double pitch_frd_rad, double heading_ned_rad,
           double roll_pitch_sd_rad, double yaw_sd_rad, const ros::Time& stamp,
           const std::string& frame_id, sensor_msgs::Imu* out) {
  const Quaternion q = attitudeNedFrdToEnuFlu(roll_frd_rad, pitch_frd_rad, heading_ned_rad);
  if (!std::isfinite(q.w) || !std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) {
    return false;
  }
  auto m = stampedMessage<sensor_msgs::Imu>(stamp, frame_id);
  m.orientation.w = q.w;
  m.orientation.x = q.x;
  m.orientation.y = q.y;
  m.orientation.z = q.z;
  const double rp = roll_pitch_sd_rad * roll_pitch_sd_rad;
  m.orientation_covariance = {rp, 0, 0, 0, rp, 0, 0, 0, yaw_sd_rad * yaw_sd_rad};
  m.angular_velocity_covariance[0] = -1.0;  // not provided by the UVC
  m.linear_acceleration_covariance[0] = -1.0;
  *out = m;
  return true;
}

sensor_msgs::NavSatFix toGpsFix(const protocol::Gprmc& g, double sigma_m, const ros::Time& stamp,
                                const std::string& frame_id) {
  auto f = stampedMessage<sensor_msgs::NavSatFix>(stamp, frame_id);
  f.status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
  f.status.service = sensor_msgs::NavSatStatus::SERVICE_GPS;
  f.latitude = g.lat_deg.value_or(NAN);
  f.longitude = g.lon_deg.value_or(NAN);
  f.altitude = 0.0;
  const double v = sigma_m * sigma_m;
  f.position_covariance = {v, 0, 0, 0, v, 0, 0, 0, 4 * v};
  f.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_APPROXIMATED;
  return f;
}

FrontseatStatus toFrontseatStatus(const protocol::Osi& o, bool backseat_commanding,
                                  const std::string& last_release_reason, const ros::Time& stamp) {
  FrontseatStatus s;
  s.header.stamp = stamp;
  s.mode = o.mode;
  s.mode_description = modeDescription(o.mode);
  s.error = o.error;
  s.error_description = protocol::safetyErrorName(o.error);
  s.next_waypoint = o.next_wp;
  s.mission = o.mission;
  s.battery_percent = o.battery_pct ? *o.battery_pct : -1.0;
  s.backseat_commanding = backseat_commanding;
  s.last_release_reason = last_release_reason;
  return s;
}

bool fromHelmCommand(const can_msgs::HelmCommand& msg, protocol::HelmRequest* out) {
  using can_msgs::HelmCommand;
  protocol::HelmRequest r;
  r.stamp_s = msg.header.stamp.toSec();
  if (msg.mode == HelmCommand::HEADING_DEPTH_SPEED) {
    r.kind = protocol::HelmRequest::Kind::kHeadingDepthSpeed;
    r.heading_rad = msg.heading;
    r.depth_m = msg.depth;
    r.speed_mps = msg.speed;
    r.max_pitch_rad = msg.max_pitch;
  } else if (msg.mode == HelmCommand::FINS_PROP) {
    r.kind = protocol::HelmRequest::Kind::kFinsProp;
    r.fins_rad = {{msg.fin_top, msg.fin_bottom, msg.fin_port, msg.fin_starboard}};
    r.prop_rad_s = msg.prop_speed;
  } else {
    return false;
  }
  *out = r;
  return true;
}

}  // namespace iver3_interface
