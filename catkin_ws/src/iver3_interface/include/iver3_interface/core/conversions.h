/**
 * @file conversions.h
 * @brief The one place where wire units, calibrations and frames are converted.
 *
 * - Fin and motor counts <-> fin angles (rad) and propeller speed (rad/s), via a calibration
 *   YAML (zero, gain and sign per fin; a counts->rpm table for the motor).
 * - Knots and feet <-> SI.
 * - NED/FRD (UVC, compass) <-> ENU/FLU (ROS, REP-103).
 *
 * ROS-free on purpose: the glue copies these plain values into messages, and the tests run
 * without a roscore.
 */
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "iver3_interface/protocol/units.h"
#include "marine_io/heading.h"

namespace iver3_interface {

/** @param kn speed (knots) @return (m/s) */
inline double knotsToMps(double kn) {
  return kn * kKnotToMps;
}
/** @param mps speed (m/s) @return (knots) */
inline double mpsToKnots(double mps) {
  return mps / kKnotToMps;
}
/** @param ft length (feet) @return (m) */
inline double feetToM(double ft) {
  return ft * kFootToM;
}
/** @param m length (m) @return (feet) */
inline double mToFeet(double m) {
  return m / kFootToM;
}

// Heading <-> yaw and the angle wraps are marine_io's, the one copy for every package
// (marine_io/heading.h: headings NED clockwise from north, yaws ENU counter-clockwise from east).
using marine_io::headingNedToYawEnu;
using marine_io::wrapPi;
using marine_io::wrapTwoPi;
using marine_io::yawEnuToHeadingNed;

/** Unit quaternion (w, x, y, z), Hamilton convention. */
struct Quaternion {
  double w = 1.0;
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

/**
 * @brief Attitude of the FRD body in NED (Z-Y-X Euler) to the FLU body in ENU.
 * @param roll_frd_rad roll, starboard-down positive (rad).
 * @param pitch_frd_rad pitch, nose-up positive (rad).
 * @param heading_ned_rad heading, clockwise from north (rad).
 * @return q_enu_flu, rotating FLU vectors into ENU.
 */
Quaternion attitudeNedFrdToEnuFlu(double roll_frd_rad, double pitch_frd_rad,
                                  double heading_ned_rad);

/** @brief Body vector FRD -> FLU (x, -y, -z); also FLU -> FRD. */
std::array<double, 3> frdToFlu(const std::array<double, 3>& v_frd);
/** @brief World vector NED -> ENU (e = y, n = x, u = -z). */
std::array<double, 3> nedToEnu(const std::array<double, 3>& v_ned);
/** @brief World vector ENU -> NED. */
std::array<double, 3> enuToNed(const std::array<double, 3>& v_enu);

/** Linear map of one fin: angle = sign * gain * (counts - zero). */
struct FinCalibration {
  double zero_counts = 128.0;                      ///< counts at zero deflection
  double gain_rad_per_count = 0.3529 * kDegToRad;  ///< (rad/count), > 0
  double sign = 1.0;                               ///< +1 or -1, so that angles follow FORMAT.md
};

/** Fin order everywhere: yaw-top, yaw-bottom, pitch-left (port), pitch-right (starboard). */
enum FinIndex { kFinTop = 0, kFinBottom = 1, kFinPort = 2, kFinStarboard = 3 };

/** Calibration of the four fins and the motor. */
struct Calibration {
  std::array<FinCalibration, 4> fins;
  /** (counts, rpm) points, counts strictly increasing, rpm non-decreasing. */
  std::vector<std::pair<double, double>> motor_counts_rpm{
      {0.0, -1500.0}, {128.0, 0.0}, {255.0, 1500.0}};
  double max_fin_rad = 15.0 * kDegToRad;  ///< fins saturate here (rad); FORMAT.md: 15 deg
};

/**
 * @brief Parse a calibration from YAML text (see config/calibration_default.yaml).
 * @param yaml_text document text.
 * @param out filled on success.
 * @param error reason on failure (missing key, gain <= 0, sign not +-1, bad motor table).
 * @return true on success.
 */
bool parseCalibrationYaml(const std::string& yaml_text, Calibration* out, std::string* error);
/** @brief As parseCalibrationYaml, from a file path. */
bool loadCalibrationFile(const std::string& path, Calibration* out, std::string* error);

/** @return fin angle (rad, FORMAT.md sign) of raw @p counts for fin @p i (FinIndex). */
double finCountsToRad(const Calibration& cal, int i, uint8_t counts);
/**
 * @brief Fin angle to counts, rounded and clamped to 0-255.
 * @param angle_rad FORMAT.md sign convention (rad).
 * @param saturated set true when the result was clamped (may be null).
 */
uint8_t finRadToCounts(const Calibration& cal, int i, double angle_rad, bool* saturated);
/** @return propeller speed (rad/s, positive ahead) for motor @p counts (linear in the table). */
double motorCountsToRadPerSec(const Calibration& cal, uint8_t counts);
/**
 * @brief Propeller speed to motor counts by inverting the table.
 * @param prop_rad_s propeller speed (rad/s); outside the table it saturates.
 * @param saturated set true when clamped (may be null).
 */
uint8_t motorRadPerSecToCounts(const Calibration& cal, double prop_rad_s, bool* saturated);

}  // namespace iver3_interface
