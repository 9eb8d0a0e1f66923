/**
 * @file helm_safety.h
 * @brief Pure checks that stand between a backseat helm request and the UVC.
 *
 * A request is refused, never silently altered, when it is NaN, stale, out of the configured
 * bounds, or when it could drive the vehicle into the seabed. Every refusal carries a stable
 * reason string so that the glue can log and count it.
 */
#pragma once

#include <array>
#include <optional>
#include <string>

namespace iver3_interface {
namespace protocol {

/** Bounds and timing limits. Angles (rad), lengths (m), speeds (m/s), times (s). */
struct HelmLimits {
  double min_depth_m = 0.0;           ///< shallowest commanded depth (m, positive down)
  double max_depth_m = 50.0;          ///< deepest commanded depth (m)
  double min_altitude_m = 2.0;        ///< water to keep under the vehicle (m)
  double max_pitch_rad = 0.4363;      ///< largest max-pitch set-point (rad); 25 deg
  double default_pitch_rad = 0.2618;  ///< used when a request gives max_pitch 0 (rad); 15 deg
  double min_speed_mps = 0.0;         ///< (m/s)
  double max_speed_mps = 2.5;         ///< (m/s)
  double max_fin_rad = 0.2618;        ///< |fin| in direct mode (rad); 15 deg
  double max_prop_rad_s = 160.0;      ///< |propeller speed| in direct mode (rad/s)
  double command_timeout_s = 3.0;     ///< a request older than this is stale (s)
  double max_future_s = 0.5;          ///< a request stamped further ahead is refused (s)
  double nav_timeout_s = 2.0;         ///< navigation older than this is stale (s)
  bool require_nav = true;            ///< refuse (and stop sending) without fresh navigation
};

/** A backseat helm request. */
struct HelmRequest {
  enum class Kind { kHeadingDepthSpeed, kFinsProp };
  Kind kind = Kind::kHeadingDepthSpeed;
  double stamp_s = 0.0;        ///< time the request was made, UTC epoch (s)
  double heading_rad = 0.0;    ///< true heading, NED, clockwise from north (rad)
  double depth_m = 0.0;        ///< (m, positive down)
  double speed_mps = 0.0;      ///< (m/s)
  double max_pitch_rad = 0.0;  ///< (rad, >= 0); 0 = HelmLimits::default_pitch_rad
  /** top, bottom, port, starboard (rad); FORMAT.md signs: + rudder = starboard turn,
   * + elevator = nose down. */
  std::array<double, 4> fins_rad{{0, 0, 0, 0}};
  double prop_rad_s = 0.0;  ///< propeller speed (rad/s, positive ahead)
};

/** What the checker knows about the vehicle. */
struct NavSnapshot {
  std::optional<double> stamp_s;     ///< time of the last navigation update (s); none yet if empty
  double depth_m = 0.0;              ///< (m, positive down)
  std::optional<double> altitude_m;  ///< height above bottom (m); none when the altimeter is out
};

/** Verdict on a request. */
struct HelmDecision {
  bool accepted = false;
  std::string reason;  ///< "ok" or a stable refusal reason ("nan", "stale_command", ...)
};

/**
 * @brief Check a request against the limits.
 * @param req the request.
 * @param nav latest navigation.
 * @param now_s current time, same clock as the stamps (s).
 */
HelmDecision checkHelmRequest(const HelmRequest& req, const NavSnapshot& nav,
                              const HelmLimits& limits, double now_s);

/**
 * @brief Whether navigation is fresh enough to keep commanding.
 * @return empty when fine, else the reason ("no_nav", "nav_stale").
 */
std::optional<std::string> navProblem(const NavSnapshot& nav, const HelmLimits& limits,
                                      double now_s);

}  // namespace protocol
}  // namespace iver3_interface
