#include "can_fleet/core/ellipse.h"

#include <algorithm>
#include <cmath>

#include "marine_io/heading.h"

namespace can_fleet {
namespace core {

bool ellipseFromCovariance(double a, double b, double c, Ellipse* out) {
  if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(c) || a < 0.0 || c < 0.0) {
    return false;
  }
  const double mean = 0.5 * (a + c);
  const double half_diff = 0.5 * (a - c);
  const double r = std::hypot(half_diff, b);
  const double l1 = mean + r;
  double l2 = mean - r;
  // Relative tolerance: a filter's covariance that is singular up to rounding is still PSD.
  if (l2 < 0.0) {
    if (l2 < -1e-9 * std::max(l1, 1e-12)) return false;
    l2 = 0.0;
  }
  double o = 0.5 * std::atan2(2.0 * b, a - c);
  if (o < 0.0) o += marine_io::kHeadingPi;
  if (o >= marine_io::kHeadingPi) o -= marine_io::kHeadingPi;
  out->major_m = std::sqrt(l1);
  out->minor_m = std::sqrt(l2);
  out->orientation_rad = o;
  return true;
}

void covarianceFromEllipse(const Ellipse& e, double* var_east_m2, double* cov_en_m2,
                           double* var_north_m2) {
  const double c = std::cos(e.orientation_rad), s = std::sin(e.orientation_rad);
  const double l1 = e.major_m * e.major_m, l2 = e.minor_m * e.minor_m;
  *var_east_m2 = l1 * c * c + l2 * s * s;
  *var_north_m2 = l1 * s * s + l2 * c * c;
  *cov_en_m2 = (l1 - l2) * c * s;
}

}  // namespace core
}  // namespace can_fleet
