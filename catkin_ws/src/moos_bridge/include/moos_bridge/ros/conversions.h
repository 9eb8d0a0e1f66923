/**
 * @file conversions.h
 * @brief The one place where ROS messages meet the bridge's core types.
 *
 * ROS side: REP-103 (ENU map, FLU base_link, yaw counter-clockwise from east). Core side: NED
 * heading clockwise from north, depth positive down, seconds as double.
 */
#pragma once

#include <can_msgs/NavStatus.h>
#include <iver3_interface/HelmCommand.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <sensor_msgs/NavSatFix.h>

#include "moos_bridge/core/helm_gate.h"
#include "moos_bridge/core/mapping.h"

namespace moos_bridge {

/// ENU yaw of base_link (rad, counter-clockwise from east) -> NED heading [0, 2 pi).
double yawEnuToHeadingNed(double yaw_enu_rad);
/// NED heading (rad, clockwise from north) -> ENU yaw in [-pi, pi).
double headingNedToYawEnu(double heading_ned_rad);

/**
 * @brief can_nav's fix -> core fix. depth = -altitude (m); ENU covariance kept when known.
 * @return false when latitude, longitude or altitude is not finite, or status < STATUS_FIX
 */
bool fixToCore(const sensor_msgs::NavSatFix& msg, core::NavFix* out);

/**
 * @brief can_nav's odometry -> heading and speed over ground. Heading from the orientation
 * (base_link in the ENU map); speed is the horizontal norm of the FLU twist rotated into ENU.
 * @return false when the orientation or twist is not finite or the quaternion has zero norm
 */
bool odomToCore(const nav_msgs::Odometry& msg, core::NavMotion* out);

/// can_nav's status -> the fields of the status string.
core::FilterHealth statusToCore(const can_msgs::NavStatus& msg);

/**
 * @brief A gated set-point -> the iver3 driver's request (HEADING_DEPTH_SPEED).
 * @param max_pitch_rad the request's max_pitch (rad, >= 0; 0 = the driver's default)
 * The stamp is the set-point's local receipt time (wall clock, as the driver expects).
 */
iver3_interface::HelmCommand setpointToHelm(const core::HelmSetpoint& sp, double max_pitch_rad);

/// Seconds <-> ros::Time (no clock source involved).
inline ros::Time secToRos(double sec) {
  return ros::Time(sec);
}
inline double rosToSec(const ros::Time& t) {
  return t.toSec();
}

}  // namespace moos_bridge
