/**
 * @file conversions.h
 * @brief The one place where ROS messages meet the bridge's core types.
 *
 * ROS side: REP-103 (ENU map, FLU base_link, yaw counter-clockwise from east), except the helm
 * command, whose heading is NED like MOOS's and the UVC's. Core side: NED heading clockwise from
 * north, depth positive down, seconds as double. Heading <-> yaw is marine_io/heading.h.
 */
#pragma once

#include <can_msgs/HelmCommand.h>
#include <can_msgs/NavStatus.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/NavSatFix.h>

#include "moos_bridge/core/helm_gate.h"
#include "moos_bridge/core/mapping.h"

namespace moos_bridge {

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
 * @brief A gated set-point -> the iver3 driver's request (HEADING_DEPTH_SPEED). The heading is
 * copied: the set-point and the message are both NED, clockwise from north (rad).
 * @param max_pitch_rad the request's max_pitch (rad, >= 0; 0 = the driver's default)
 * The stamp is the set-point's local receipt time (wall clock, as the driver expects); one that
 * is no ros::Time becomes 0, which the driver's staleness check refuses.
 */
can_msgs::HelmCommand setpointToHelm(const core::HelmSetpoint& sp, double max_pitch_rad);

}  // namespace moos_bridge
