/**
 * @file moos_grid.h
 * @brief MOOS-IvP's local X/Y grid around LatOrigin/LongOrigin.
 *
 * kLocalGrid is the formula of MOOS-IvP's CMOOSGeodesy::LatLong2LocalGrid (what pHelmIvP,
 * pMarineViewer and uSimMarine use without UTM): with a = 6378137 m, b = 6356752 m and the
 * point's latitude phi,
 *
 *   R = b sqrt(1 + tan^2 phi) / sqrt(b^2/a^2 + tan^2 phi)
 *   x = R sin(lon - lon0) cos(phi)     (metres east)
 *   y = R sin(phi - phi0)              (metres north)
 *
 * kUtm is MOOS-IvP's UTM variant (LatLong2LocalUTM): WGS-84 UTM easting/northing in the
 * origin's zone, minus the origin's. Latitude and longitude in degrees, x and y in metres.
 */
#pragma once

namespace moos_bridge {
namespace core {

/// Which grid NAV_X/NAV_Y are on.
enum class GridKind { kLocalGrid, kUtm };

/// The grid at one origin.
class MoosGrid {
 public:
  /**
   * @param lat0_deg LatOrigin (deg, [-90, 90]; |lat| < 84 for UTM)
   * @param lon0_deg LongOrigin (deg, [-180, 180])
   */
  MoosGrid(double lat0_deg, double lon0_deg, GridKind kind);
  /// false when the origin is out of range or non-finite.
  bool valid() const { return valid_; }
  /**
   * @brief Geodetic position to grid.
   * @param x_m metres east of the origin; @param y_m metres north of it
   * @return false (outputs untouched) for non-finite or out-of-range input
   */
  bool forward(double lat_deg, double lon_deg, double* x_m, double* y_m) const;
  GridKind kind() const { return kind_; }

 private:
  double lat0_deg_, lon0_deg_;
  GridKind kind_;
  bool valid_ = false;
  int zone_ = 0;
  bool north_ = true;
  double e0_ = 0.0, n0_ = 0.0;  // the origin's UTM coordinates (m)
};

}  // namespace core
}  // namespace moos_bridge
