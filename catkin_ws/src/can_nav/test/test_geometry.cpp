#include <gtest/gtest.h>

#include "can_nav/core/geometry.h"

using namespace can_nav::core;

namespace {
// The paper's passive elementary rotations, eq. (10).
Eigen::Matrix3d rz(double a) {
  Eigen::Matrix3d m;
  m << std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a), 0, 0, 0, 1;
  return m;
}
Eigen::Matrix3d ry(double a) {
  Eigen::Matrix3d m;
  m << std::cos(a), 0, -std::sin(a), 0, 1, 0, std::sin(a), 0, std::cos(a);
  return m;
}
Eigen::Matrix3d rx(double a) {
  Eigen::Matrix3d m;
  m << 1, 0, 0, 0, std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a);
  return m;
}
}  // namespace

TEST(Geometry, WrapAngleAcrossZeroAnd360) {
  EXPECT_NEAR(wrapAngle(2 * kPi + 0.1), 0.1, 1e-12);
  EXPECT_NEAR(wrapAngle(-0.1 - 2 * kPi), -0.1, 1e-12);
  EXPECT_NEAR(wrapAngle(359.0 * kDegToRad - 1.0 * kDegToRad), -2.0 * kDegToRad, 1e-12);
  EXPECT_NEAR(wrapAngle(kPi), kPi, 1e-12);
  EXPECT_NEAR(wrapAngle(-kPi), kPi, 1e-12);
  // The difference of 1 deg and 359 deg is +2 deg, not -358 deg.
  EXPECT_NEAR(wrapAngle(1.0 * kDegToRad - 359.0 * kDegToRad), 2.0 * kDegToRad, 1e-12);
}

TEST(Geometry, BodyToWorldMatchesPaperEq9) {
  const double roll = 0.3, pitch = -0.2, yaw = 2.5;
  const Eigen::Matrix3d expected =
      rz(yaw).transpose() * ry(pitch).transpose() * rx(roll).transpose();
  EXPECT_TRUE(bodyToWorld(roll, pitch, yaw).isApprox(expected, 1e-12));
  // Heading 90 deg: body forward points east.
  const Eigen::Vector3d fwd = bodyToWorld(0.0, 0.0, kPi / 2) * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(fwd(1), 1.0, 1e-12);
  // Nose up (positive pitch): forward velocity climbs, i.e. negative down component.
  const Eigen::Vector3d up = bodyToWorld(0.0, 0.2, 0.0) * Eigen::Vector3d::UnitX();
  EXPECT_LT(up(2), 0.0);
}

TEST(Geometry, EulerRatesMatchNumericalDerivativeOfRotation) {
  // Rotate with body rates w for a short time and compare Euler angle changes with L(phi) w.
  const double roll = 0.2, pitch = 0.4, yaw = -1.0;
  const Eigen::Vector3d w(0.05, -0.03, 0.08);
  const double h = 1e-6;
  const Eigen::Matrix3d r0 = bodyToWorld(roll, pitch, yaw);
  const Eigen::Matrix3d r1 = r0 * (Eigen::Matrix3d::Identity() + skew<double>(w) * h);
  const double yaw1 = std::atan2(r1(1, 0), r1(0, 0));
  const double pitch1 = -std::asin(r1(2, 0));
  const double roll1 = std::atan2(r1(2, 1), r1(2, 2));
  const Eigen::Vector3d numeric((roll1 - roll) / h, (pitch1 - pitch) / h, (yaw1 - yaw) / h);
  EXPECT_TRUE((bodyRatesToEulerRates(roll, pitch) * w).isApprox(numeric, 1e-4));
}

TEST(Geometry, EulerRatesGuardedAtPitch90) {
  const Eigen::Matrix3d l = bodyRatesToEulerRates(0.1, kPi / 2);
  EXPECT_TRUE(l.allFinite());
}
