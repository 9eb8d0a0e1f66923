/**
 * @file heading.h
 * @brief The one heading <-> yaw conversion of the repository (ROS-free, header-only).
 *
 * Devices and MOOS speak a compass heading: NED, clockwise from north. ROS messages (REP-103)
 * carry a yaw: ENU, counter-clockwise from east. Both are the same rotation of the body about
 * the vertical, so yaw = pi/2 - heading; only the wrap differs, and it is done here once.
 *
 * Not finite in, NaN out: the callers' finiteness checks (the helm safety checker, message
 * validation) refuse it with their own reason rather than see a wrapped number.
 */
#pragma once

#include <cmath>

namespace marine_io {

constexpr double kHeadingPi = 3.14159265358979323846;

/** @return @p a (rad) wrapped to (-pi, pi] (rad); NaN when @p a is not finite. */
inline double wrapPi(double a) {
  double r = std::fmod(a + kHeadingPi, 2.0 * kHeadingPi);
  if (r <= 0.0) r += 2.0 * kHeadingPi;
  return r - kHeadingPi;
}

/** @return @p a (rad) wrapped to [0, 2 pi) (rad); NaN when @p a is not finite. */
inline double wrapTwoPi(double a) {
  double r = std::fmod(a, 2.0 * kHeadingPi);
  if (r < 0.0) r += 2.0 * kHeadingPi;
  // fmod of a tiny negative number plus 2 pi rounds to 2 pi itself.
  if (r >= 2.0 * kHeadingPi) r -= 2.0 * kHeadingPi;
  return r;
}

/**
 * @param heading_ned_rad heading of the body, NED, clockwise from north (rad), any range.
 * @return yaw of the FLU body in ENU, counter-clockwise from east, in (-pi, pi] (rad).
 */
inline double headingNedToYawEnu(double heading_ned_rad) {
  return wrapPi(kHeadingPi / 2.0 - heading_ned_rad);
}

/**
 * @param yaw_enu_rad yaw of the FLU body in ENU, counter-clockwise from east (rad), any range.
 * @return heading, NED, clockwise from north, in [0, 2 pi) (rad).
 */
inline double yawEnuToHeadingNed(double yaw_enu_rad) {
  return wrapTwoPi(kHeadingPi / 2.0 - yaw_enu_rad);
}

}  // namespace marine_io
