#include "moos_bridge/core/moos_grid.h"

#include <GeographicLib/UTMUPS.hpp>

#include <cmath>

namespace moos_bridge {
namespace core {
namespace {
constexpr double kDeg = M_PI / 180.0;
constexpr double kA = 6378137.0;  // MOOS-IvP's values, b rounded to the metre as there
constexpr double kB = 6356752.0;

bool latLonOk(double lat, double lon) {
  return std::isfinite(lat) && std::isfinite(lon) && std::fabs(lat) <= 90.0 &&
         std::fabs(lon) <= 180.0;
}
}  // namespace

MoosGrid::MoosGrid(double lat0_deg, double lon0_deg, GridKind kind)
    : lat0_deg_(lat0_deg), lon0_deg_(lon0_deg), kind_(kind) {
  if (!latLonOk(lat0_deg, lon0_deg)) return;
  if (kind_ == GridKind::kUtm) {
    if (std::fabs(lat0_deg) >= 84.0) return;
    try {
      double gamma, k;
      GeographicLib::UTMUPS::Forward(lat0_deg, lon0_deg, zone_, north_, e0_, n0_, gamma, k);
    } catch (const std::exception&) {
      return;
    }
  }
  valid_ = true;
}

bool MoosGrid::forward(double lat_deg, double lon_deg, double* x_m, double* y_m) const {
  if (!valid_ || !latLonOk(lat_deg, lon_deg)) return false;
  if (kind_ == GridKind::kLocalGrid) {
    const double t2 = std::pow(std::tan(lat_deg * kDeg), 2);
    const double r = kB * std::sqrt(1.0 + t2) / std::sqrt(kB * kB / (kA * kA) + t2);
    const double x = r * std::sin((lon_deg - lon0_deg_) * kDeg) * std::cos(lat_deg * kDeg);
    const double y = r * std::sin((lat_deg - lat0_deg_) * kDeg);
    if (!std::isfinite(x) || !std::isfinite(y)) return false;
    *x_m = x;
    *y_m = y;
    return true;
  }
  try {
    int zone;
    bool north;
    double e, n, gamma, k;
    // Forced into the origin's zone, as MOOS-IvP keeps the origin's zone for the whole mission.
    GeographicLib::UTMUPS::Forward(lat_deg, lon_deg, zone, north, e, n, gamma, k, zone_);
    // A point across the equator from the origin is still on the origin's false northing.
    if (north != north_) n += north_ ? -10000000.0 : 10000000.0;
    *x_m = e - e0_;
    *y_m = n - n0_;
    return std::isfinite(*x_m) && std::isfinite(*y_m);
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace core
}  // namespace moos_bridge
