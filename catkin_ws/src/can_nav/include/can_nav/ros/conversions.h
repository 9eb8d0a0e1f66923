#pragma once

/// @file
/// The one place where ROS messages meet the estimator core (DESIGN.md, layering rule 2).
/// ROS side: REP-103, world ENU (x east, y north, z up), body FLU (x forward, y port, z up),
/// time as ros::Time. Core side: world NED, body FRD, heading clockwise from north, depth
/// positive down, time as double UTC seconds. Every function is pure.
///
/// Euler angles on both sides are Z-Y-X (yaw, pitch, roll). Going NED/FRD -> ENU/FLU maps
/// roll -> roll, pitch -> -pitch, heading -> pi/2 - heading, so small attitude errors map through
/// diag(1, -1, -1); position errors through the NED<->ENU axis swap.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <can_msgs/ActuatorState.h>
#include <can_msgs/Depth.h>
#include <can_msgs/Dvl.h>
#include <can_msgs/Innovation.h>
#include <can_msgs/OwttRange.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <visualization_msgs/Marker.h>

#include "can_nav/core/local_frame.h"
#include "can_nav/core/navigator.h"

namespace can_nav {
/// ROS glue of can_nav. Not `can_nav::ros`: that name would hide `::ros` in this package.
namespace ros_glue {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// Variance (m^2 or rad^2) published for a quantity the filter does not estimate.
constexpr double kUnknownVariance = 1e6;

// ---- frames ----

/// Swaps a world vector between NED and ENU (the map is its own inverse). (any unit)
Eigen::Vector3d nedToEnu(const Eigen::Vector3d& v_ned);
Eigen::Vector3d enuToNed(const Eigen::Vector3d& v_enu);
/// Swaps a body vector between FRD and FLU (its own inverse). (any unit)
Eigen::Vector3d frdToFlu(const Eigen::Vector3d& v_frd);
Eigen::Vector3d fluToFrd(const Eigen::Vector3d& v_flu);
/// Rotates a 3x3 world covariance from NED to ENU (units squared, unchanged).
Eigen::Matrix3d nedToEnuCovariance(const Eigen::Matrix3d& cov_ned);

/// Orientation of the FLU body in ENU from NED/FRD Euler angles.
/// @param roll, pitch (rad, FRD, positive starboard-down and nose-up); @param heading (rad,
///        clockwise from north). @return unit quaternion q_enu_flu.
Eigen::Quaterniond rpyNedToQuaternionEnu(double roll, double pitch, double heading);
/// Inverse of rpyNedToQuaternionEnu. @param q_enu_flu any non-zero quaternion (normalized here).
/// @param roll, pitch (rad); @param heading (rad, in (-pi, pi], clockwise from north).
void quaternionEnuToRpyNed(const Eigen::Quaterniond& q_enu_flu, double* roll, double* pitch,
                           double* heading);

/// Pose covariance [n e d roll pitch yaw] (m^2, rad^2, NED/FRD Euler) to ROS Odometry order
/// [x y z rot_x rot_y rot_z] (ENU/FLU Euler).
Matrix6d poseCovarianceNedToEnu(const Matrix6d& cov_ned);
/// Twist covariance [u v w p q r] (body FRD) to [vx vy vz wx wy wz] (body FLU).
Matrix6d twistCovarianceFrdToFlu(const Matrix6d& cov_frd);

// ---- inputs: ROS -> core ----
// Each turns a message into the core measurement it holds, stamped with its header (a range
// with its TOA). They refuse only a message that holds none (a flag, a status, a rotation or a
// position that cannot be converted); the values are checked once, by core::Navigator::add
// (README.md, "Validation").

/// Fin angles (rad) and propeller speed (rad/s), fins in the model's order: top, bottom, port,
/// starboard.
core::Measurement fromActuatorState(const can_msgs::ActuatorState& msg);
/// Attitude from Imu.orientation (FLU body in ENU), as roll, pitch, heading NED/FRD (rad).
/// @return false when the orientation is flagged unavailable (covariance[0] == -1) or is not a
///         rotation (zero or not finite). The core uses its configured sigma_attitude, not the
///         message covariance.
bool fromImu(const sensor_msgs::Imu& msg, core::Measurement* m);
/// Depth (m, positive down).
core::Measurement fromDepth(const can_msgs::Depth& msg);
/// Bottom-track velocity over ground, body FRD (m/s). @return false without bottom lock.
bool fromDvl(const can_msgs::Dvl& msg, core::Measurement* m);
/// @return true when msg is a satellite fix (status >= STATUS_FIX) with finite latitude and
///         longitude. iver3_interface flags its dead-reckoned frontseat/fix with STATUS_NO_FIX.
bool isUsableFix(const sensor_msgs::NavSatFix& msg);
/// A GPS fix in the local frame (m, NED, on the surface), as @param sensor kVehicleGps or
/// kShipGps. @return false when !isUsableFix(msg).
bool fromNavSatFix(const sensor_msgs::NavSatFix& msg, const core::LocalFrame& frame,
                   core::Sensor sensor, core::Measurement* m);
/// A range's time of arrival (s, UTC): msg.toa, or msg.header.stamp when toa is zero.
double toaOf(const can_msgs::OwttRange& msg);
/// OWTT range: TOA from toaOf(msg), TOL from msg.tol; a variance or sound speed <= 0 as unknown.
/// @param frame local frame for the ship position; nullptr (no origin yet) drops the position,
///        as does a position that is not finite.
/// @param range_rate_scaled RangeMeasurement::range_rate_scaled (the node's
///        range_rate_from_doppler).
core::Measurement fromOwttRange(const can_msgs::OwttRange& msg, const core::LocalFrame* frame,
                                bool range_rate_scaled = true);

// ---- outputs: core -> ROS ----

/// Frame ids of the outputs.
struct Frames {
  std::string map = "map";
  std::string base = "base_link";
  std::string ship = "ship";
};

/// Vehicle odometry: pose of `frames.base` in `frames.map` (ENU), twist in `frames.base` (FLU).
/// @param pose_cov_ned Estimate::pose_cov; @param twist_cov_frd Estimate::twist_cov.
/// @return false when the time cannot be a ros::Time.
bool toOdometry(const core::Estimate& est, const Matrix6d& pose_cov_ned,
                const Matrix6d& twist_cov_frd, const Frames& frames, nav_msgs::Odometry* msg);
/// Ship odometry. The filter has no ship attitude: the child frame `frames.ship` is taken
/// parallel to `frames.map`, so the orientation is identity with kUnknownVariance, the twist is
/// the ENU velocity, and z = 0 (sea surface) with kUnknownVariance.
/// @param ship_cov covariance of the ship block [n e v_n v_e] (m^2, m^2/s^2).
bool toShipOdometry(const core::Estimate& est, const Eigen::Matrix4d& ship_cov,
                    const Frames& frames, nav_msgs::Odometry* msg);
/// Geodetic vehicle position, stamped with the estimate's time; altitude = -depth relative to
/// the origin's ellipsoid height (m); position_covariance ENU (m^2), COVARIANCE_TYPE_KNOWN.
bool toNavSatFix(const core::Estimate& est, const core::LocalFrame& frame,
                 const std::string& frame_id, sensor_msgs::NavSatFix* msg);
/// One filter update record.
bool toInnovation(const core::UpdateRecord& rec, can_msgs::Innovation* msg);

/// @return true when every number in msg is finite.
bool isFinite(const nav_msgs::Odometry& msg);
bool isFinite(const sensor_msgs::NavSatFix& msg);
bool isFinite(const visualization_msgs::Marker& msg);

// ---- visualization markers (rviz) ----

/// Marker colour, each channel in [0, 1].
struct Rgba {
  float r = 1.0f, g = 1.0f, b = 1.0f, a = 1.0f;
};

/// Identity and look of one marker.
struct MarkerStyle {
  std::string ns;        ///< marker namespace
  int id = 0;            ///< id within ns; an ADD with the same ns and id replaces the marker
  Rgba color;            ///<
  double width = 1.0;    ///< line width (m)
  std::string frame_id;  ///< the map frame (ENU)
};

/// A LINE_STRIP through points given in local NED (m); published in ENU (x = e, y = n,
/// z = -d). @param stamp_s the estimate's time (s, UTC).
/// @return false, *msg unusable, when a point or the stamp is not finite, or fewer than 2 points.
bool toLineStrip(const std::vector<Eigen::Vector3d>& points_ned, double stamp_s,
                 const MarkerStyle& style, visualization_msgs::Marker* msg);
/// The 3-sigma ellipse (core/viz_geometry.h: Mahalanobis distance 3 of the horizontal
/// covariance) as a closed LINE_STRIP at one depth.
/// @param center_ne (m, NED); @param depth (m, positive down); @param cov_ne horizontal
///        position covariance [n e] (m^2); @param segments polyline segments.
/// @return false when anything is non-finite or cov_ne is not positive semi-definite.
bool toEllipseMarker(const Eigen::Vector2d& center_ne, double depth, const Eigen::Matrix2d& cov_ne,
                     double stamp_s, const MarkerStyle& style, int segments,
                     visualization_msgs::Marker* msg);
/// A horizontal circle as a closed LINE_STRIP. @param center_ne (m, NED); @param depth (m,
/// positive down); @param radius (m, >= 0). @return false when anything is non-finite or the
/// radius negative.
bool toCircleMarker(const Eigen::Vector2d& center_ne, double depth, double radius, double stamp_s,
                    const MarkerStyle& style, int segments, visualization_msgs::Marker* msg);

}  // namespace ros_glue
}  // namespace can_nav
