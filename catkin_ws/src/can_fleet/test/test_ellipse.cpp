// The error ellipse against covariances built in closed form, R diag(a^2, b^2) R^T.
#include <gtest/gtest.h>

#include <cmath>

#include "can_fleet/core/ellipse.h"

namespace cf = can_fleet::core;

namespace {
constexpr double kPi = 3.14159265358979323846;

void closedForm(double a, double b, double theta, double* ee, double* en, double* nn) {
  const double c = std::cos(theta), s = std::sin(theta);
  // Columns of R are the axes' directions (east, north components).
  *ee = a * a * c * c + b * b * s * s;
  *nn = a * a * s * s + b * b * c * c;
  *en = (a * a - b * b) * s * c;
}
}  // namespace

TEST(Ellipse, AxisAligned) {
  cf::Ellipse e;
  ASSERT_TRUE(cf::ellipseFromCovariance(4.0, 0.0, 1.0, &e));
  EXPECT_NEAR(e.major_m, 2.0, 1e-12);
  EXPECT_NEAR(e.minor_m, 1.0, 1e-12);
  EXPECT_NEAR(e.orientation_rad, 0.0, 1e-12);
  ASSERT_TRUE(cf::ellipseFromCovariance(1.0, 0.0, 9.0, &e));
  EXPECT_NEAR(e.major_m, 3.0, 1e-12);
  EXPECT_NEAR(e.orientation_rad, kPi / 2, 1e-12);
}

TEST(Ellipse, RotatedRecoversAxesAndAngle) {
  for (double theta : {0.1, 0.5236, 1.2, 2.0, 3.0}) {
    double ee, en, nn;
    closedForm(5.0, 2.0, theta, &ee, &en, &nn);
    cf::Ellipse e;
    ASSERT_TRUE(cf::ellipseFromCovariance(ee, en, nn, &e));
    EXPECT_NEAR(e.major_m, 5.0, 1e-9);
    EXPECT_NEAR(e.minor_m, 2.0, 1e-9);
    EXPECT_NEAR(e.orientation_rad, theta, 1e-9);
    double ee2, en2, nn2;
    cf::covarianceFromEllipse(e, &ee2, &en2, &nn2);
    EXPECT_NEAR(ee2, ee, 1e-9);
    EXPECT_NEAR(en2, en, 1e-9);
    EXPECT_NEAR(nn2, nn, 1e-9);
  }
}

TEST(Ellipse, SingularIsAZeroMinorAxis) {
  cf::Ellipse e;
  ASSERT_TRUE(cf::ellipseFromCovariance(1.0, 1.0, 1.0, &e));  // rank 1 along 45 deg
  EXPECT_NEAR(e.major_m, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(e.minor_m, 0.0, 1e-6);
  EXPECT_NEAR(e.orientation_rad, kPi / 4, 1e-12);
}

TEST(Ellipse, RefusesWhatIsNoCovariance) {
  cf::Ellipse e{7.0, 7.0, 7.0};
  EXPECT_FALSE(cf::ellipseFromCovariance(1.0, 2.0, 1.0, &e));  // eigenvalue -1
  EXPECT_FALSE(cf::ellipseFromCovariance(-1.0, 0.0, 1.0, &e));
  EXPECT_FALSE(cf::ellipseFromCovariance(NAN, 0.0, 1.0, &e));
  EXPECT_FALSE(cf::ellipseFromCovariance(1.0, INFINITY, 1.0, &e));
  EXPECT_EQ(e.major_m, 7.0);
}
