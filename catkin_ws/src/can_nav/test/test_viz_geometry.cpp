// Marker geometry and the latency window, against values worked out by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "can_nav/core/latency_window.h"
#include "can_nav/core/viz_geometry.h"

namespace core = can_nav::core;

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;

// x' P^-1 x for every polyline point: 9 on the 3-sigma contour.
void expectOnContour(const Eigen::Matrix2d& P, const core::Ellipse2& e) {
  const Eigen::Vector2d c(10.0, -20.0);
  const std::vector<Eigen::Vector2d> pts = core::ellipsePoints(c, e, 36);
  ASSERT_EQ(pts.size(), 37u);
  EXPECT_EQ(pts.front(), pts.back());
  const Eigen::Matrix2d Pinv = P.inverse();
  for (const auto& p : pts) EXPECT_NEAR((p - c).dot(Pinv * (p - c)), 9.0, 1e-9);
}

}  // namespace

TEST(VizGeometry, DiagonalCovariance) {
  core::Ellipse2 e;
  Eigen::Matrix2d P;
  P << 4, 0, 0, 1;  // sigma 2 m along the first axis, 1 m along the second
  ASSERT_TRUE(core::covarianceEllipse(P, 3.0, &e));
  EXPECT_DOUBLE_EQ(e.semi_major, 6.0);
  EXPECT_DOUBLE_EQ(e.semi_minor, 3.0);
  EXPECT_DOUBLE_EQ(e.angle, 0.0);
  const std::vector<Eigen::Vector2d> pts = core::ellipsePoints(Eigen::Vector2d::Zero(), e, 4);
  ASSERT_EQ(pts.size(), 5u);
  EXPECT_NEAR(pts[0].x(), 6.0, 1e-12);  // along the major axis
  EXPECT_NEAR(pts[0].y(), 0.0, 1e-12);
  EXPECT_NEAR(pts[1].x(), 0.0, 1e-12);  // a quarter turn on: the minor axis
  EXPECT_NEAR(pts[1].y(), 3.0, 1e-12);
  expectOnContour(P, e);

  P << 1, 0, 0, 4;  // the major axis along the second coordinate
  ASSERT_TRUE(core::covarianceEllipse(P, 3.0, &e));
  EXPECT_DOUBLE_EQ(e.semi_major, 6.0);
  EXPECT_DOUBLE_EQ(e.semi_minor, 3.0);
  EXPECT_NEAR(e.angle, kPi / 2.0, 1e-12);
  expectOnContour(P, e);
}

TEST(VizGeometry, RotatedCovariance) {
  // R(30 deg) diag(9, 1) R': a = 9 cos^2 + sin^2 = 7, c = 9 sin^2 + cos^2 = 3,
  // b = 8 sin cos = 2 sqrt(3). Eigenvalues (a + c)/2 +- sqrt(((a - c)/2)^2 + b^2) = 5 +- 4.
  Eigen::Matrix2d P;
  P << 7, 2 * std::sqrt(3.0), 2 * std::sqrt(3.0), 3;
  core::Ellipse2 e;
  ASSERT_TRUE(core::covarianceEllipse(P, 3.0, &e));
  EXPECT_NEAR(e.semi_major, 9.0, 1e-12);
  EXPECT_NEAR(e.semi_minor, 3.0, 1e-12);
  EXPECT_NEAR(e.angle, 30.0 * kPi / 180.0, 1e-12);
  expectOnContour(P, e);

  // Negative correlation: [[2, -1], [-1, 2]] has eigenvalues 3 and 1, major axis at -45 deg.
  P << 2, -1, -1, 2;
  ASSERT_TRUE(core::covarianceEllipse(P, 3.0, &e));
  EXPECT_NEAR(e.semi_major, 3.0 * std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(e.semi_minor, 3.0, 1e-12);
  EXPECT_NEAR(e.angle, -kPi / 4.0, 1e-12);
  expectOnContour(P, e);

  // Asymmetric input (rounding): the mean of the off-diagonal terms is used.
  P << 2, -0.9, -1.1, 2;
  ASSERT_TRUE(core::covarianceEllipse(P, 3.0, &e));
  EXPECT_NEAR(e.angle, -kPi / 4.0, 1e-12);
}

TEST(VizGeometry, ThreeSigmaHolds989Percent) {
  // The contour at Mahalanobis distance 3 holds 1 - exp(-9/2) = 98.9 % of a 2-D Gaussian.
  Eigen::Matrix2d P;
  P << 7, 2 * std::sqrt(3.0), 2 * std::sqrt(3.0), 3;
  const Eigen::Matrix2d L = P.llt().matrixL();
  std::mt19937 rng(42);
  std::normal_distribution<double> n01;
  const int n = 20000;
  int inside = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d x = L * Eigen::Vector2d(n01(rng), n01(rng));
    if (x.dot(P.inverse() * x) <= 9.0) ++inside;
  }
  EXPECT_NEAR(static_cast<double>(inside) / n, 1.0 - std::exp(-4.5), 0.003);
}

TEST(VizGeometry, DegenerateAndBadCovariance) {
  core::Ellipse2 e;
  ASSERT_TRUE(core::covarianceEllipse(Eigen::Matrix2d::Zero(), 3.0, &e));  // a point
  EXPECT_EQ(e.semi_major, 0.0);
  EXPECT_EQ(e.semi_minor, 0.0);
  Eigen::Matrix2d P;
  P << 1, 1, 1, 1;  // rank 1: a line segment along 45 deg
  ASSERT_TRUE(core::covarianceEllipse(P, 3.0, &e));
  EXPECT_NEAR(e.semi_major, 3.0 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(e.semi_minor, 0.0, 1e-6);
  EXPECT_NEAR(e.angle, kPi / 4.0, 1e-12);
  P << 1, 0, 0, -1e-12;  // rounding below zero: clamped
  ASSERT_TRUE(core::covarianceEllipse(P, 3.0, &e));
  EXPECT_EQ(e.semi_minor, 0.0);
  P << 4, 0, 0, 4;  // isotropic: any axis, 0 by convention
  ASSERT_TRUE(core::covarianceEllipse(P, 3.0, &e));
  EXPECT_DOUBLE_EQ(e.semi_major, 6.0);
  EXPECT_DOUBLE_EQ(e.semi_minor, 6.0);
  EXPECT_EQ(e.angle, 0.0);

  const core::Ellipse2 before = e;
  P << -1, 0, 0, 1;  // indefinite
  EXPECT_FALSE(core::covarianceEllipse(P, 3.0, &e));
  P << 1, kNan, kNan, 1;
  EXPECT_FALSE(core::covarianceEllipse(P, 3.0, &e));
  P << std::numeric_limits<double>::infinity(), 0, 0, 1;
  EXPECT_FALSE(core::covarianceEllipse(P, 3.0, &e));
  EXPECT_FALSE(core::covarianceEllipse(Eigen::Matrix2d::Identity(), kNan, &e));
  EXPECT_FALSE(core::covarianceEllipse(Eigen::Matrix2d::Identity(), -1.0, &e));
  EXPECT_EQ(e.semi_major, before.semi_major);  // untouched on failure
}

TEST(VizGeometry, CircleAndHorizontalRange) {
  const std::vector<Eigen::Vector2d> pts = core::circlePoints(Eigen::Vector2d(1, 2), 5.0, 60);
  ASSERT_EQ(pts.size(), 61u);
  for (const auto& p : pts) EXPECT_NEAR((p - Eigen::Vector2d(1, 2)).norm(), 5.0, 1e-12);
  EXPECT_EQ(core::circlePoints(Eigen::Vector2d::Zero(), 1.0, 1).size(), 4u);  // raised to 3
  EXPECT_DOUBLE_EQ(core::horizontalRange(5.0, 3.0), 4.0);
  EXPECT_DOUBLE_EQ(core::horizontalRange(5.0, -3.0), 4.0);
  EXPECT_DOUBLE_EQ(core::horizontalRange(3.0, 5.0), 0.0);  // noise: shorter than the depth gap
  EXPECT_TRUE(std::isnan(core::horizontalRange(kNan, 1.0)));
  EXPECT_TRUE(std::isnan(core::horizontalRange(1.0, kNan)));
}

TEST(VizGeometry, TrackDecimatorIsBounded) {
  core::TrackDecimator t(1.0, 0.5, 3);
  EXPECT_TRUE(t.add(0.0, Eigen::Vector3d(0, 0, 0)));
  EXPECT_FALSE(t.add(0.5, Eigen::Vector3d(10, 0, 0)));   // too soon
  EXPECT_FALSE(t.add(1.0, Eigen::Vector3d(0.1, 0, 0)));  // too close
  EXPECT_TRUE(t.add(1.0, Eigen::Vector3d(1, 0, 0)));
  EXPECT_FALSE(t.add(5.0, Eigen::Vector3d(kNan, 0, 0)));
  EXPECT_TRUE(t.add(2.0, Eigen::Vector3d(2, 0, 0)));
  EXPECT_TRUE(t.add(3.0, Eigen::Vector3d(3, 0, 0)));
  ASSERT_EQ(t.points().size(), 3u);  // the oldest went
  EXPECT_EQ(t.points().front().x(), 1.0);
  EXPECT_EQ(t.points().back().x(), 3.0);
  t.clear();
  EXPECT_TRUE(t.points().empty());
  EXPECT_TRUE(t.add(0.0, Eigen::Vector3d(0, 0, 0)));  // after a clear, time may restart
}

TEST(LatencyWindow, NearestRankPercentiles) {
  std::vector<double> v(100);
  std::iota(v.begin(), v.end(), 1.0);  // 1 .. 100
  std::shuffle(v.begin(), v.end(), std::mt19937(7));
  EXPECT_EQ(core::percentile(v, 50.0), 50.0);
  EXPECT_EQ(core::percentile(v, 99.0), 99.0);
  EXPECT_EQ(core::percentile(v, 100.0), 100.0);
  EXPECT_EQ(core::percentile(v, 0.0), 1.0);
  EXPECT_EQ(core::percentile(v, 150.0), 100.0);  // clamped
  const std::vector<double> ten = {10, 9, 8, 7, 6, 5, 4, 3, 2, 1};
  EXPECT_EQ(core::percentile(ten, 50.0), 5.0);   // rank ceil(5) = 5
  EXPECT_EQ(core::percentile(ten, 90.0), 9.0);   // rank 9
  EXPECT_EQ(core::percentile(ten, 99.0), 10.0);  // rank ceil(9.9) = 10
  EXPECT_EQ(core::percentile({0.25}, 99.0), 0.25);
  EXPECT_TRUE(std::isnan(core::percentile({}, 50.0)));

  core::LatencyWindow w(3);
  EXPECT_TRUE(std::isnan(w.percentile(50.0)));
  EXPECT_TRUE(std::isnan(w.max()));
  for (double x : {1.0, 2.0, 3.0, kNan, 4.0}) w.add(x);
  EXPECT_EQ(w.size(), 3u);   // 2, 3, 4
  EXPECT_EQ(w.total(), 4u);  // the NaN is not a sample
  EXPECT_EQ(w.max(), 4.0);
  EXPECT_EQ(w.percentile(50.0), 3.0);
  EXPECT_EQ(w.percentile(0.0), 2.0);
}
