/**
 * @file ellipse.h
 * @brief The horizontal 1-sigma error ellipse of a 2x2 ENU position covariance and back.
 * ROS-free.
 */
#pragma once

namespace can_fleet {
namespace core {

/// An error ellipse: semi-axes (m) and the major axis' direction.
struct Ellipse {
  double major_m = 0.0;          ///< 1-sigma semi-major axis (m)
  double minor_m = 0.0;          ///< 1-sigma semi-minor axis (m), <= major_m
  double orientation_rad = 0.0;  ///< major axis, ENU, counter-clockwise from east, [0, pi)
};

/**
 * @brief The ellipse of the covariance [[var_east, cov_en], [cov_en, var_north]] (m^2, ENU).
 * @return false (out unchanged) when an entry is not finite or the matrix is not positive
 *         semi-definite; an eigenvalue that rounding made slightly negative counts as 0.
 */
bool ellipseFromCovariance(double var_east_m2, double cov_en_m2, double var_north_m2, Ellipse* out);

/// The covariance (m^2, ENU) whose ellipse is @p e.
void covarianceFromEllipse(const Ellipse& e, double* var_east_m2, double* cov_en_m2,
                           double* var_north_m2);

}  // namespace core
}  // namespace can_fleet
