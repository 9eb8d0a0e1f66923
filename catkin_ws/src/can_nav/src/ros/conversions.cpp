#include "can_nav/ros/conversions.h"

#include <algorithm>
#include <cmath>

#include <marine_io/ros/time.h>

#include "can_nav/core/observations.h"
#include "can_nav/core/process_model.h"
#include "can_nav/core/viz_geometry.h"

namespace can_nav {
namespace ros_glue {
namespace {

// R_enu_ned and R_frd_flu: axis permutations, each its own inverse.
Eigen::Matrix3d enuFromNed() {
  Eigen::Matrix3d m;
  m << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  return m;
}
Eigen::Matrix3d frdFromFlu() {
  return Eigen::Vector3d(1, -1, -1).asDiagonal();
}

Matrix6d poseJacobianNedToEnu() {
  Matrix6d j = Matrix6d::Zero();
  j.topLeftCorner<3, 3>() = enuFromNed();
  j.bottomRightCorner<3, 3>() = frdFromFlu();  // roll, -pitch, pi/2 - yaw
  return j;
}

bool finite(double v) {
  return std::isfinite(v);
}

template <size_t N>
bool allFinite(const boost::array<double, N>& a) {
  return std::all_of(a.begin(), a.end(), finite);
}

void copyCovariance(const Matrix6d& c, boost::array<double, 36>* out) {
  // Symmetrize: rounding in the rotations must not hand consumers an asymmetric matrix.
  const Matrix6d s = 0.5 * (c + c.transpose());
  for (int r = 0; r < 6; ++r)
    for (int k = 0; k < 6; ++k) (*out)[6 * r + k] = s(r, k);
}

}  // namespace

Eigen::Vector3d nedToEnu(const Eigen::Vector3d& v_ned) {
  return enuFromNed() * v_ned;
}
Eigen::Vector3d enuToNed(const Eigen::Vector3d& v_enu) {
  return enuFromNed() * v_enu;
}
Eigen::Vector3d frdToFlu(const Eigen::Vector3d& v_frd) {
  return frdFromFlu() * v_frd;
}
Eigen::Vector3d fluToFrd(const Eigen::Vector3d& v_flu) {
  return frdFromFlu() * v_flu;
}

Eigen::Matrix3d nedToEnuCovariance(const Eigen::Matrix3d& cov_ned) {
  const Eigen::Matrix3d m = enuFromNed();
  return m * cov_ned * m.transpose();
}

Eigen::Quaterniond rpyNedToQuaternionEnu(double roll, double pitch, double heading) {
  const Eigen::Matrix3d r_ned_frd = (Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()) *
                                     Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                                     Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                        .toRotationMatrix();
  const Eigen::Matrix3d r_enu_flu = enuFromNed() * r_ned_frd * frdFromFlu();
  return Eigen::Quaterniond(r_enu_flu).normalized();
}

void quaternionEnuToRpyNed(const Eigen::Quaterniond& q_enu_flu, double* roll, double* pitch,
                           double* heading) {
  const Eigen::Matrix3d r = enuFromNed() * q_enu_flu.normalized().toRotationMatrix() * frdFromFlu();
  *heading = std::atan2(r(1, 0), r(0, 0));
  *pitch = std::asin(std::max(-1.0, std::min(1.0, -r(2, 0))));
  *roll = std::atan2(r(2, 1), r(2, 2));
}

Matrix6d poseCovarianceNedToEnu(const Matrix6d& cov_ned) {
  const Matrix6d j = poseJacobianNedToEnu();
  return j * cov_ned * j.transpose();
}

Matrix6d twistCovarianceFrdToFlu(const Matrix6d& cov_frd) {
  Matrix6d j = Matrix6d::Zero();
  j.topLeftCorner<3, 3>() = frdFromFlu();
  j.bottomRightCorner<3, 3>() = frdFromFlu();
  return j * cov_frd * j.transpose();
}

core::Measurement fromActuatorState(const can_msgs::ActuatorState& msg) {
  core::VehicleInput in;
  in.fin = {{msg.fin_top, msg.fin_bottom, msg.fin_port, msg.fin_starboard}};
  in.prop_speed = msg.prop_speed;
  return core::Measurement::actuators(msg.header.stamp.toSec(), in);
}

bool fromImu(const sensor_msgs::Imu& msg, core::Measurement* m) {
  const auto& o = msg.orientation;
  if (msg.orientation_covariance[0] == -1.0) return false;
  const Eigen::Quaterniond q(o.w, o.x, o.y, o.z);
  // Zero, NaN or infinite: not a rotation to take angles from.
  const double norm = q.norm();
  if (!std::isfinite(norm) || norm < 1e-6) return false;
  double roll = 0.0, pitch = 0.0, heading = 0.0;
  quaternionEnuToRpyNed(q, &roll, &pitch, &heading);
  *m = core::Measurement::attitude(msg.header.stamp.toSec(), roll, pitch, heading);
  return true;
}

core::Measurement fromDepth(const can_msgs::Depth& msg) {
  return core::Measurement::depth(msg.header.stamp.toSec(), msg.depth);
}

bool fromDvl(const can_msgs::Dvl& msg, core::Measurement* m) {
  if (!msg.valid) return false;
  const Eigen::Vector3d v_flu(msg.velocity.x, msg.velocity.y, msg.velocity.z);
  *m = core::Measurement::dvl(msg.header.stamp.toSec(), fluToFrd(v_flu));
  return true;
}

bool isUsableFix(const sensor_msgs::NavSatFix& msg) {
  return msg.status.status >= sensor_msgs::NavSatStatus::STATUS_FIX && finite(msg.latitude) &&
         finite(msg.longitude) && std::abs(msg.latitude) <= 90.0 &&
         std::abs(msg.longitude) <= 360.0;
}

bool fromNavSatFix(const sensor_msgs::NavSatFix& msg, const core::LocalFrame& frame,
                   core::Sensor sensor, core::Measurement* m) {
  if (!isUsableFix(msg)) return false;
  const Eigen::Vector3d p = frame.toNed(msg.latitude, msg.longitude, 0.0);
  const double t = msg.header.stamp.toSec();
  *m = sensor == core::Sensor::kShipGps ? core::Measurement::shipGps(t, p(0), p(1))
                                        : core::Measurement::vehicleGps(t, p(0), p(1));
  return true;
}

double toaOf(const can_msgs::OwttRange& msg) {
  return (msg.toa.isZero() ? msg.header.stamp : msg.toa).toSec();
}

core::Measurement fromOwttRange(const can_msgs::OwttRange& msg, const core::LocalFrame* frame,
                                bool range_rate_scaled) {
  core::RangeMeasurement r;
  r.toa = toaOf(msg);
  r.tol = msg.tol.toSec();
  r.range = msg.range;
  r.range_variance = msg.range_variance;
  r.sound_speed = msg.sound_speed;
  r.has_range_rate = msg.range_rate_valid;
  r.range_rate = msg.range_rate;
  r.range_rate_variance = msg.range_rate_variance;
  r.range_rate_scaled = range_rate_scaled;
  if (msg.ship_position_valid && frame) {
    const Eigen::Vector3d p = frame->toNed(msg.ship_latitude, msg.ship_longitude, 0.0);
    if (p.allFinite()) {
      r.has_ship_position = true;
      r.ship_n = p(0);
      r.ship_e = p(1);
      r.ship_depth = msg.ship_depth;
    }
  }
  return core::Measurement::owtt(r);
}

bool toOdometry(const core::Estimate& est, const Matrix6d& pose_cov_ned,
                const Matrix6d& twist_cov_frd, const Frames& frames, nav_msgs::Odometry* msg) {
  if (!marine_io::toRosTime(est.time, &msg->header.stamp)) return false;
  msg->header.frame_id = frames.map;
  msg->child_frame_id = frames.base;
  const Eigen::Vector3d p = nedToEnu(est.position);
  msg->pose.pose.position.x = p.x();
  msg->pose.pose.position.y = p.y();
  msg->pose.pose.position.z = p.z();
  const Eigen::Quaterniond q =
      rpyNedToQuaternionEnu(est.attitude(0), est.attitude(1), est.attitude(2));
  msg->pose.pose.orientation.w = q.w();
  msg->pose.pose.orientation.x = q.x();
  msg->pose.pose.orientation.y = q.y();
  msg->pose.pose.orientation.z = q.z();
  copyCovariance(poseCovarianceNedToEnu(pose_cov_ned), &msg->pose.covariance);
  const Eigen::Vector3d v = frdToFlu(est.velocity_ground);
  const Eigen::Vector3d w = frdToFlu(est.rates);
  msg->twist.twist.linear.x = v.x();
  msg->twist.twist.linear.y = v.y();
  msg->twist.twist.linear.z = v.z();
  msg->twist.twist.angular.x = w.x();
  msg->twist.twist.angular.y = w.y();
  msg->twist.twist.angular.z = w.z();
  copyCovariance(twistCovarianceFrdToFlu(twist_cov_frd), &msg->twist.covariance);
  return true;
}

bool toShipOdometry(const core::Estimate& est, const Eigen::Matrix4d& ship_cov,
                    const Frames& frames, nav_msgs::Odometry* msg) {
  if (!marine_io::toRosTime(est.time, &msg->header.stamp)) return false;
  msg->header.frame_id = frames.map;
  msg->child_frame_id = frames.ship;
  msg->pose.pose.position.x = est.ship(1);
  msg->pose.pose.position.y = est.ship(0);
  msg->pose.pose.position.z = 0.0;
  msg->pose.pose.orientation.w = 1.0;
  msg->pose.pose.orientation.x = msg->pose.pose.orientation.y = msg->pose.pose.orientation.z = 0.0;
  // [n e] -> [x y] = [e n]: the same swap for the position and the velocity blocks.
  Eigen::Matrix4d swap = Eigen::Matrix4d::Zero();
  swap(0, 1) = swap(1, 0) = swap(2, 3) = swap(3, 2) = 1.0;
  const Eigen::Matrix4d c = swap * ship_cov * swap.transpose();
  Matrix6d pose = Matrix6d::Identity() * kUnknownVariance;
  Matrix6d twist = Matrix6d::Identity() * kUnknownVariance;
  pose.topLeftCorner<2, 2>() = c.topLeftCorner<2, 2>();
  twist.topLeftCorner<2, 2>() = c.bottomRightCorner<2, 2>();
  copyCovariance(pose, &msg->pose.covariance);
  copyCovariance(twist, &msg->twist.covariance);
  msg->twist.twist.linear.x = est.ship(3);
  msg->twist.twist.linear.y = est.ship(2);
  msg->twist.twist.linear.z = 0.0;
  msg->twist.twist.angular.x = msg->twist.twist.angular.y = msg->twist.twist.angular.z = 0.0;
  return true;
}

bool toNavSatFix(const core::Estimate& est, const core::LocalFrame& frame,
                 const std::string& frame_id, sensor_msgs::NavSatFix* msg) {
  if (!marine_io::toRosTime(est.time, &msg->header.stamp)) return false;
  msg->header.frame_id = frame_id;
  double lat = 0.0, lon = 0.0, depth = 0.0;
  frame.toGeodetic(est.position, &lat, &lon, &depth);
  msg->latitude = lat;
  msg->longitude = lon;
  msg->altitude = -depth;
  msg->status.status = sensor_msgs::NavSatStatus::STATUS_FIX;
  msg->status.service = 0;  // not from a satellite receiver: an acoustic/inertial estimate
  const Eigen::Matrix3d c = nedToEnuCovariance(est.position_cov);
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) msg->position_covariance[3 * r + k] = 0.5 * (c(r, k) + c(k, r));
  msg->position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_KNOWN;
  return true;
}

bool toInnovation(const core::UpdateRecord& rec, can_msgs::Innovation* msg) {
  if (!marine_io::toRosTime(rec.time, &msg->header.stamp)) return false;
  msg->sensor = core::sensorName(rec.sensor);
  msg->innovation.assign(rec.innovation.data(), rec.innovation.data() + rec.innovation.size());
  msg->innovation_variance.assign(rec.innovation_variance.data(),
                                  rec.innovation_variance.data() + rec.innovation_variance.size());
  msg->nis = rec.nis;
  msg->gate = rec.gate;
  msg->accepted = rec.accepted;
  msg->reason = rec.reason;
  return true;
}

bool isFinite(const nav_msgs::Odometry& msg) {
  const auto& p = msg.pose.pose;
  const auto& t = msg.twist.twist;
  const double v[] = {p.position.x,    p.position.y,    p.position.z,    p.orientation.w,
                      p.orientation.x, p.orientation.y, p.orientation.z, t.linear.x,
                      t.linear.y,      t.linear.z,      t.angular.x,     t.angular.y,
                      t.angular.z};
  return std::all_of(std::begin(v), std::end(v), finite) && allFinite(msg.pose.covariance) &&
         allFinite(msg.twist.covariance);
}

bool isFinite(const sensor_msgs::NavSatFix& msg) {
  return finite(msg.latitude) && finite(msg.longitude) && finite(msg.altitude) &&
         allFinite(msg.position_covariance);
}

bool isFinite(const visualization_msgs::Marker& msg) {
  const auto& q = msg.pose.orientation;
  const double v[] = {
      msg.pose.position.x, msg.pose.position.y, msg.pose.position.z, q.w, q.x, q.y, q.z,
      msg.scale.x,         msg.scale.y,         msg.scale.z};
  if (!std::all_of(std::begin(v), std::end(v), finite)) return false;
  return std::all_of(msg.points.begin(), msg.points.end(), [](const geometry_msgs::Point& p) {
    return finite(p.x) && finite(p.y) && finite(p.z);
  });
}

bool toLineStrip(const std::vector<Eigen::Vector3d>& points_ned, double stamp_s,
                 const MarkerStyle& style, visualization_msgs::Marker* msg) {
  if (points_ned.size() < 2 || !std::isfinite(style.width)) return false;
  if (!marine_io::toRosTime(stamp_s, &msg->header.stamp)) return false;
  msg->header.frame_id = style.frame_id;
  msg->ns = style.ns;
  msg->id = style.id;
  msg->type = visualization_msgs::Marker::LINE_STRIP;
  msg->action = visualization_msgs::Marker::ADD;
  msg->pose.orientation.w = 1.0;
  msg->scale.x = style.width;
  msg->color.r = style.color.r;
  msg->color.g = style.color.g;
  msg->color.b = style.color.b;
  msg->color.a = style.color.a;
  msg->lifetime = ::ros::Duration(0);  // until replaced: the glue re-sends the whole set
  msg->frame_locked = false;
  msg->points.clear();
  msg->points.reserve(points_ned.size());
  for (const Eigen::Vector3d& p_ned : points_ned) {
    if (!p_ned.allFinite()) return false;
    const Eigen::Vector3d p = nedToEnu(p_ned);
    geometry_msgs::Point pt;
    pt.x = p(0);
    pt.y = p(1);
    pt.z = p(2);
    msg->points.push_back(pt);
  }
  return true;
}

namespace {
std::vector<Eigen::Vector3d> atDepth(const std::vector<Eigen::Vector2d>& ne, double depth) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(ne.size());
  for (const auto& p : ne) out.emplace_back(p(0), p(1), depth);
  return out;
}
}  // namespace

bool toEllipseMarker(const Eigen::Vector2d& center_ne, double depth, const Eigen::Matrix2d& cov_ne,
                     double stamp_s, const MarkerStyle& style, int segments,
                     visualization_msgs::Marker* msg) {
  core::Ellipse2 e;
  if (!center_ne.allFinite() || !finite(depth) || !core::covarianceEllipse(cov_ne, 3.0, &e))
    return false;
  return toLineStrip(atDepth(core::ellipsePoints(center_ne, e, segments), depth), stamp_s, style,
                     msg);
}

bool toCircleMarker(const Eigen::Vector2d& center_ne, double depth, double radius, double stamp_s,
                    const MarkerStyle& style, int segments, visualization_msgs::Marker* msg) {
  if (!center_ne.allFinite() || !finite(depth) || !finite(radius) || radius < 0.0) return false;
  return toLineStrip(atDepth(core::circlePoints(center_ne, radius, segments), depth), stamp_s,
                     style, msg);
}

}  // namespace ros_glue
}  // namespace can_nav
