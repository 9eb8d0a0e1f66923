/**
 * @file node_report.h
 * @brief A vehicle's report in MOOS-IvP's topside vocabulary: the NODE_REPORT string that
 * NodeRecord parses (lib_contacts' string2NodeRecordCSP), and the map origin's geodesy that
 * gives it LAT/LON. ROS-free.
 *
 * NodeRecord's rules the formatter follows: comma-separated KEY=value pairs; NAME, TYPE and
 * MODE are taken as text, and may hold no ',' or '=' (nor blanks, which are trimmed); every
 * numeric field is read only when MBUtils' isNumber accepts it: decimal digits with at most one
 * '.', a '-' only in front, no exponent, no "nan"/"inf". Numbers are therefore written in fixed
 * notation, and a report with a non-finite number is refused rather than written.
 */
#pragma once

#include <memory>
#include <string>

#include "can_fleet/core/status_packet.h"

namespace GeographicLib {
class LocalCartesian;
}

namespace can_fleet {
namespace core {

/// The fields of one NODE_REPORT, in MOOS's units.
struct NodeReport {
  std::string name;  ///< NAME: the vehicle's namespace (auv1, ...)
  std::string type = "UUV";
  std::string mode;             ///< MODE: the helm state
  double x_m = 0.0, y_m = 0.0;  ///< X, Y on the MOOS local grid (m east, m north)
  double speed_mps = 0.0;       ///< SPD (m/s)
  double heading_deg = 0.0;     ///< HDG: compass heading, clockwise from north, [0, 360) (deg)
  double depth_m = 0.0;         ///< DEP, positive down (m)
  double lat_deg = 0.0, lon_deg = 0.0;  ///< LAT, LON (WGS-84, deg)
  double time_s = 0.0;                  ///< TIME: UTC epoch time of the estimate (s)
};

/**
 * @brief "NAME=auv1,X=..,Y=..,SPD=..,HDG=..,DEP=..,LAT=..,LON=..,TYPE=UUV,MODE=..,TIME=..".
 * @return false with the reason in @p error when a text field is empty or holds ',', '=' or a
 *         blank, or a number is not finite
 */
bool formatNodeReport(const NodeReport& r, std::string* out, std::string* error);

/// MODE of a report: "BACKSEAT" while the backseat commands the UVC, else the UVC mode's name
/// in capitals ("MISSION", "NORMAL", ...; "UNKNOWN" without frontseat status).
std::string nodeReportMode(const StatusReport& r);

/// The map frame's origin: east/north/depth on its local tangent plane <-> WGS-84.
class MapOrigin {
 public:
  /// @param lat_deg, lon_deg the origin (WGS-84, deg), height 0 on the ellipsoid
  MapOrigin(double lat_deg, double lon_deg);
  ~MapOrigin();
  MapOrigin(MapOrigin&&) noexcept;
  MapOrigin& operator=(MapOrigin&&) noexcept;
  /// false when the origin is not finite or out of range.
  bool valid() const { return valid_; }
  /**
   * @param east_m, north_m map frame (ENU) position (m); @param depth_m positive down (m)
   * @return false (outputs untouched) for an invalid origin or non-finite input
   */
  bool toGeodetic(double east_m, double north_m, double depth_m, double* lat_deg,
                  double* lon_deg) const;

 private:
  std::unique_ptr<GeographicLib::LocalCartesian> lc_;
  bool valid_ = false;
};

}  // namespace core
}  // namespace can_fleet
