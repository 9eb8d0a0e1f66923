#pragma once

/// @file
/// WGS-84 <-> local NED tangent plane at a geodetic origin (GeographicLib LocalCartesian).

#include <Eigen/Core>
#include <GeographicLib/LocalCartesian.hpp>

namespace can_nav {
namespace core {

class LocalFrame {
 public:
  /// @param lat_deg, lon_deg origin (deg, WGS-84); @param height_m origin height (m).
  LocalFrame(double lat_deg, double lon_deg, double height_m = 0.0)
      : lc_(lat_deg, lon_deg, height_m) {}
  /// @return north, east, down (m) of a point given in degrees and depth (m, positive down).
  Eigen::Vector3d toNed(double lat_deg, double lon_deg, double depth_m = 0.0) const {
    double e, n, u;
    lc_.Forward(lat_deg, lon_deg, -depth_m, e, n, u);
    return Eigen::Vector3d(n, e, -u);
  }
  /// Inverse of toNed. @param ned (m); @param lat_deg, lon_deg (deg); @param depth_m (m, down).
  void toGeodetic(const Eigen::Vector3d& ned, double* lat_deg, double* lon_deg,
                  double* depth_m) const {
    double h;
    lc_.Reverse(ned(1), ned(0), -ned(2), *lat_deg, *lon_deg, h);
    *depth_m = -h;
  }

 private:
  GeographicLib::LocalCartesian lc_;
};

}  // namespace core
}  // namespace can_nav
