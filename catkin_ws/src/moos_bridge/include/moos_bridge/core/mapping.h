/**
 * @file mapping.h
 * @brief The navigation side of the mapping table: which MOOS variable carries which quantity,
 * in MOOS-IvP's units, with per-variable rate limits. Pure: no ROS, no sockets.
 *
 * Units on the MOOS side (MOOS-IvP conventions): NAV_X/NAV_Y metres east/north on the grid
 * (moos_grid.h), NAV_LAT/NAV_LONG degrees, NAV_DEPTH metres positive down, NAV_HEADING degrees
 * clockwise from true north in [0, 360), NAV_YAW radians counter-clockwise from north
 * (= -heading, wrapped to [-pi, pi)), NAV_SPEED m/s over ground.
 */
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "moos_bridge/core/moos_grid.h"

namespace moos_bridge {
namespace core {

/// The vehicle's geodetic position and its horizontal uncertainty (from can_nav's fix).
struct NavFix {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double depth_m = 0.0;       ///< positive down
  double var_east_m2 = -1.0;  ///< ENU position covariance (m^2); < 0 unknown
  double var_north_m2 = -1.0;
  double cov_en_m2 = 0.0;
};

/// Heading and motion (from can_nav's odometry).
struct NavMotion {
  double heading_rad = 0.0;  ///< true heading, NED, clockwise from north (rad)
  double speed_mps = 0.0;    ///< horizontal speed over ground (m/s, >= 0)
};

/// Filter health for the status string (from can_nav's status).
struct FilterHealth {
  bool known = false;  ///< false until the first status arrives
  std::string estimator;
  bool initialized = false;
  bool diverged = false;
  uint32_t ranges_used = 0;
  uint32_t ranges_rejected = 0;
};

/// Quantities a MOOS variable can carry.
enum class NavField {
  kX,
  kY,
  kLat,
  kLong,
  kDepth,
  kHeading,
  kYaw,
  kSpeed,
  kStatus,  ///< string: 1-sigma position uncertainty and filter status
};

/// Parse "nav_x", "nav_y", "nav_lat", "nav_long", "nav_depth", "nav_heading", "nav_yaw",
/// "nav_speed", "nav_status"; empty when unknown.
std::optional<NavField> navFieldFromName(const std::string& name);
/// Whether the field is a fix quantity (else a motion one).
bool isFixField(NavField f);

/// One row of the table.
struct OutputRule {
  std::string var;  ///< MOOS variable name
  NavField field;
  double min_interval_s = 0.0;  ///< at most one posting per interval (s); 0 = every output
};

/// One MOOS posting to make.
struct Posting {
  std::string var;
  bool is_string = false;
  double value = 0.0;
  std::string text;
};

/// Per-key minimum interval, on whatever clock the caller uses.
class RateLimiter {
 public:
  /// True (and remembers @p now_s) when @p key may post now.
  bool allow(const std::string& key, double min_interval_s, double now_s);

 private:
  std::map<std::string, double> last_;
};

/// Heading to [0, 360) degrees clockwise from north.
double headingDeg(double heading_rad);
/// MOOS-IvP NAV_YAW: -heading (rad) wrapped to [-pi, pi).
double moosYaw(double heading_rad);
/**
 * @brief 1-sigma semi-major axis of the horizontal position uncertainty (m).
 * @return negative when the covariance is unknown or not a covariance
 */
double sigmaMajor(const NavFix& fix);
/// "sigma_major=1.23,sigma_east=...,sigma_north=...,estimator=can_dyn,initialized=true,..."
std::string statusString(const NavFix& fix, const FilterHealth& health);

/// Turns navigation outputs into postings, by the table.
class NavMapper {
 public:
  NavMapper(std::vector<OutputRule> rules, const MoosGrid& grid);
  /// Postings for one fix; non-finite values are skipped and counted (never posted).
  std::vector<Posting> fromFix(const NavFix& fix, const FilterHealth& health, double now_s);
  /// Postings for one motion sample.
  std::vector<Posting> fromMotion(const NavMotion& motion, double now_s);
  /// Values refused as non-finite or off-grid, by variable.
  const std::map<std::string, uint64_t>& refused() const { return refused_; }
  const std::vector<OutputRule>& rules() const { return rules_; }

 private:
  void add(const OutputRule& r, double v, double now_s, std::vector<Posting>* out);
  std::vector<OutputRule> rules_;
  MoosGrid grid_;
  RateLimiter limiter_;
  std::map<std::string, uint64_t> refused_;
};

}  // namespace core
}  // namespace moos_bridge
