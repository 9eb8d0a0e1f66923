/**
 * @file conversions.h
 * @brief The one place where ROS messages meet can_fleet's core types.
 *
 * ROS side: REP-103 (ENU map, FLU base_link), NavSatFix covariance ENU. Core side: east/north in
 * the map frame, depth positive down, heading NED clockwise from north, seconds as double.
 */
#pragma once

#include <can_msgs/NavStatus.h>
#include <can_msgs/VehicleReport.h>
#include <iver3_interface/FrontseatStatus.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/NavSatFix.h>
#include <visualization_msgs/MarkerArray.h>

#include <string>

#include "can_fleet/core/fleet_tracker.h"
#include "can_fleet/core/status_builder.h"

namespace can_fleet {

/**
 * @brief can_nav's odometry (map frame, ENU) -> the estimate: position, depth = -z, the
 * horizontal covariance block (when finite and not all zero), heading and speed over ground
 * (moos_bridge's odomToCore).
 * @return false when the position or the stamp is not finite; heading and speed are marked not
 *         valid when the orientation or twist is unusable
 */
bool odomToEstimate(const nav_msgs::Odometry& msg, core::NavEstimate* out);

/// can_nav's status -> the filter's health.
core::NavHealth statusToHealth(const can_msgs::NavStatus& msg);

/// The Iver3 driver's frontseat status -> the frontseat state.
core::FrontseatState frontseatToCore(const iver3_interface::FrontseatStatus& msg);

/**
 * @brief A report's fix: stamped with the time the estimate refers to, in @p frame_id, with the
 * covariance of its ellipse (ENU, m^2) and @p vertical_variance_m2 for the altitude.
 * @param lat_deg, lon_deg the report's position (WGS-84, deg); altitude = -depth (m)
 * @return false when the report has no position or its time is no ros::Time
 */
bool reportToFix(const core::StatusReport& r, double lat_deg, double lon_deg,
                 const std::string& frame_id, double vertical_variance_m2,
                 sensor_msgs::NavSatFix* out);

/**
 * @brief A vehicle's summary row at host time @p now_s (s).
 * @param lat_deg, lon_deg its last position (deg), @param stale, @param rx_age_s from the tracker
 */
can_msgs::VehicleReport trackToMsg(const core::VehicleTrack& t, double lat_deg, double lon_deg,
                                   bool stale, double rx_age_s, double now_s,
                                   const std::string& frame_id);

/**
 * @brief rviz markers of one vehicle (namespaces "position", "ellipse_3sigma", "label"; id =
 * @p index): a sphere at its position, its 3-sigma ellipse as a flat cylinder, and a text with
 * its name and the age of its report. Red when @p stale. Nothing for a vehicle without a
 * position; DELETE markers then, so that an old one does not linger.
 */
void vehicleMarkers(const can_msgs::VehicleReport& v, int index, const std::string& frame_id,
                    visualization_msgs::MarkerArray* out);

}  // namespace can_fleet
