#pragma once

/// @file
/// Geometry behind the visualization markers, ROS-free so it can be tested on its own:
/// covariance ellipses, range circles and a bounded, decimated track. Works in any 2-D Cartesian
/// frame; can_nav passes local NED (north, east) in metres and the ROS conversions swap to ENU.
///
/// "3-sigma ellipse" here means the contour at Mahalanobis distance k = 3 of the 2-D position
/// covariance P, i.e. {x : x' P^-1 x = 9}: each principal semi-axis is 3 standard deviations
/// along that axis (3 sqrt(lambda_i)). For a 2-D Gaussian it holds 1 - exp(-9/2) = 98.9 % of the
/// probability (chi-square, 2 degrees of freedom), the same contour can_tools draws in figures.

#include <cstddef>
#include <deque>
#include <vector>

#include <Eigen/Core>

namespace can_nav {
namespace core {

/// The k-sigma contour of a 2x2 covariance.
struct Ellipse2 {
  double semi_major = 0.0;  ///< k sqrt(largest eigenvalue) (m)
  double semi_minor = 0.0;  ///< k sqrt(smallest eigenvalue) (m)
  /// Direction of the major axis from the first coordinate axis towards the second (rad, in
  /// (-pi/2, pi/2]); in NED (n, e) that is clockwise from north.
  double angle = 0.0;
};

/// Eigen-decomposition of a 2x2 covariance (closed form), scaled by k.
/// @param cov covariance (m^2); the mean of the off-diagonal terms is used. @param k number of
///        standard deviations (3 for the markers). Eigenvalues between -1e-9 (relative to the
///        trace) and 0 are rounding and clamped to 0, so a degenerate (rank-deficient or zero)
///        covariance gives a flat ellipse or a point.
/// @return false, *e unchanged, when cov or k is not finite, k < 0, or cov is not positive
///         semi-definite.
bool covarianceEllipse(const Eigen::Matrix2d& cov, double k, Ellipse2* e);

/// Closed polyline around an ellipse: n + 1 points, the last equal to the first.
/// @param center (m); @param n segments, at least 3 (fewer are raised to 3).
std::vector<Eigen::Vector2d> ellipsePoints(const Eigen::Vector2d& center, const Ellipse2& e, int n);

/// Closed polyline around a circle, n + 1 points. @param center, @param radius (m).
std::vector<Eigen::Vector2d> circlePoints(const Eigen::Vector2d& center, double radius, int n);

/// Horizontal distance between two points whose slant range and depth difference are known,
/// sqrt(slant^2 - dz^2); 0 when |dz| >= slant (a range shorter than the depth difference, noise).
/// @param slant (m), @param dz depth difference (m). @return NaN when either is not finite.
double horizontalRange(double slant, double dz);

/// A track for display: keeps a point when at least `min_period` of time has passed since the
/// last kept one and it has moved at least `min_distance`, and at most `max_points` points (the
/// oldest are dropped), so memory stays bounded over a dive of any length.
class TrackDecimator {
 public:
  /// @param min_period (s); @param min_distance (m); @param max_points at least 2.
  TrackDecimator(double min_period, double min_distance, size_t max_points);
  /// @param t time (s); @param p position (m, 3-D, any frame). Non-finite input is ignored.
  /// @return true when the point was kept.
  bool add(double t, const Eigen::Vector3d& p);
  void clear() { points_.clear(); }
  const std::deque<Eigen::Vector3d>& points() const { return points_; }

 private:
  double min_period_, min_distance_;
  size_t max_points_;
  double last_time_ = 0.0;
  std::deque<Eigen::Vector3d> points_;
};

}  // namespace core
}  // namespace can_nav
