/**
 * @file conversions.h
 * @brief ROS messages <-> the driver's core types: the one place where the glue fills or reads
 * a message (CONTRIBUTING.md layout). Unit, frame and calibration math is the core's
 * (iver3_interface/core/conversions.h); these functions only copy and frame-convert.
 */
#pragma once

#include <can_msgs/ActuatorState.h>
#include <can_msgs/Depth.h>
#include <can_msgs/HelmCommand.h>
#include <ros/time.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>

#include <string>

#include "iver3_interface/FrontseatStatus.h"
#include "iver3_interface/core/conversions.h"
#include "iver3_interface/protocol/helm_safety.h"
#include "iver3_interface/protocol/messages.h"

namespace iver3_interface {

/** @return the A.4 description of a UVC mode code ("N" -> "normal (backseat set-points)"). */
const char* modeDescription(const std::string& mode);

/** Fins (rad) and propeller (rad/s) of an $OSI through @p cal; `commanded` is true: $OSI
 * reports what the UVC commands to the servos, not measured deflections. */
can_msgs::ActuatorState toActuatorState(const protocol::Osi& osi, const Calibration& cal,
                                        const ros::Time& stamp, const std::string& frame_id);

/** Depth (m, positive down) of an $OSI with @p variance_m2 (m^2). */
can_msgs::Depth toDepth(const protocol::Osi& osi, double variance_m2, const ros::Time& stamp,
                        const std::string& frame_id);

/** The UVC's own dead-reckoned position of an $OSI: STATUS_NO_FIX, altitude = -depth (m),
 * covariance unknown. */
sensor_msgs::NavSatFix toFrontseatFix(const protocol::Osi& osi, const ros::Time& stamp,
                                      const std::string& frame_id);

/**
 * @brief Attitude NED/FRD (rad; heading clockwise from north) -> sensor_msgs/Imu ENU/FLU with a
 * diagonal orientation covariance (@p roll_pitch_sd_rad, @p yaw_sd_rad); rates and acceleration
 * are marked unavailable (covariance[0] = -1).
 * @return false (and @p out unchanged) when the quaternion is not finite.
 */
bool toImu(double roll_frd_rad, double pitch_frd_rad, double heading_ned_rad,
           double roll_pitch_sd_rad, double yaw_sd_rad, const ros::Time& stamp,
           const std::string& frame_id, sensor_msgs::Imu* out);

/** A surface GPS fix from $GPRMC (which must hold lat/lon): STATUS_FIX, horizontal 1-sigma
 * @p sigma_m (m), vertical 2 sigma_m. */
sensor_msgs::NavSatFix toGpsFix(const protocol::Gprmc& rmc, double sigma_m, const ros::Time& stamp,
                                const std::string& frame_id);

/** The frontseat status of an $OSI plus the driver's commanding state. */
FrontseatStatus toFrontseatStatus(const protocol::Osi& osi, bool backseat_commanding,
                                  const std::string& last_release_reason, const ros::Time& stamp);

/**
 * @brief HelmCommand -> HelmRequest: a copy, both carry the NED heading (rad, clockwise from
 * north) that $OMS sends; a NaN stays NaN, so that the helm safety checker refuses it.
 * @return false for an unknown mode (then @p out is unchanged).
 */
bool fromHelmCommand(const can_msgs::HelmCommand& msg, protocol::HelmRequest* out);

}  // namespace iver3_interface
