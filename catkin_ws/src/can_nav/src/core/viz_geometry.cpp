#include "can_nav/core/viz_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "can_nav/core/geometry.h"

namespace can_nav {
namespace core {

bool covarianceEllipse(const Eigen::Matrix2d& cov, double k, Ellipse2* e) {
  if (!cov.allFinite() || !std::isfinite(k) || k < 0.0) return false;
  const double a = cov(0, 0), c = cov(1, 1), b = 0.5 * (cov(0, 1) + cov(1, 0));
  const double mean = 0.5 * (a + c);
  const double half_diff = 0.5 * (a - c);
  const double radius = std::hypot(half_diff, b);
  double l1 = mean + radius, l2 = mean - radius;
  const double tol = 1e-9 * std::max(std::abs(a) + std::abs(c), 1e-300);
  if (l2 < -tol) return false;
  l1 = std::max(l1, 0.0);
  l2 = std::max(l2, 0.0);
  // atan2 of the doubled angle gives the major axis for any sign of a - c; the isotropic case
  // (radius 0) has no preferred axis and gets 0.
  double angle = radius > 0.0 ? 0.5 * std::atan2(2.0 * b, a - c) : 0.0;
  if (angle <= -kPi / 2.0) angle += kPi;
  e->semi_major = k * std::sqrt(l1);
  e->semi_minor = k * std::sqrt(l2);
  e->angle = angle;
  return true;
}

std::vector<Eigen::Vector2d> ellipsePoints(const Eigen::Vector2d& center, const Ellipse2& e,
                                           int n) {
  n = std::max(n, 3);
  const Eigen::Vector2d major(std::cos(e.angle), std::sin(e.angle));
  const Eigen::Vector2d minor(-major(1), major(0));
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(n + 1);
  for (int i = 0; i < n; ++i) {
    const double th = 2.0 * kPi * i / n;
    pts.push_back(center + e.semi_major * std::cos(th) * major +
                  e.semi_minor * std::sin(th) * minor);
  }
  pts.push_back(pts.front());
  return pts;
}

std::vector<Eigen::Vector2d> circlePoints(const Eigen::Vector2d& center, double radius, int n) {
  Ellipse2 e;
  e.semi_major = e.semi_minor = radius;
  return ellipsePoints(center, e, n);
}

double horizontalRange(double slant, double dz) {
  if (!std::isfinite(slant) || !std::isfinite(dz)) return std::numeric_limits<double>::quiet_NaN();
  const double h2 = slant * slant - dz * dz;
  return h2 > 0.0 ? std::sqrt(h2) : 0.0;
}

TrackDecimator::TrackDecimator(double min_period, double min_distance, size_t max_points)
    : min_period_(min_period),
      min_distance_(min_distance),
      max_points_(std::max<size_t>(max_points, 2)) {}

bool TrackDecimator::add(double t, const Eigen::Vector3d& p) {
  if (!std::isfinite(t) || !p.allFinite()) return false;
  if (!points_.empty() &&
      (t - last_time_ < min_period_ || (p - points_.back()).norm() < min_distance_))
    return false;
  points_.push_back(p);
  last_time_ = t;
  while (points_.size() > max_points_) points_.pop_front();
  return true;
}

}  // namespace core
}  // namespace can_nav
