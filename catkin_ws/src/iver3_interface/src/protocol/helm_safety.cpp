#include "iver3_interface/protocol/helm_safety.h"

#include <cmath>

namespace iver3_interface {
namespace protocol {

namespace {
HelmDecision refuse(const std::string& why) {
  return HelmDecision{false, why};
}
}  // namespace

std::optional<std::string> navProblem(const NavSnapshot& nav, const HelmLimits& l, double now) {
  if (!nav.stamp_s) return std::string("no_nav");
  if (!std::isfinite(*nav.stamp_s) || now - *nav.stamp_s > l.nav_timeout_s) {
    return std::string("nav_stale");
  }
  return std::nullopt;
}

HelmDecision checkHelmRequest(const HelmRequest& r, const NavSnapshot& nav, const HelmLimits& l,
                              double now) {
  const bool direct = r.kind == HelmRequest::Kind::kFinsProp;
  bool finite = std::isfinite(r.stamp_s);
  if (direct) {
    for (double f : r.fins_rad) finite = finite && std::isfinite(f);
    finite = finite && std::isfinite(r.prop_rad_s);
  } else {
    finite = finite && std::isfinite(r.heading_rad) && std::isfinite(r.depth_m) &&
             std::isfinite(r.speed_mps) && std::isfinite(r.max_pitch_rad);
  }
  if (!finite) return refuse("nan");
  if (now - r.stamp_s > l.command_timeout_s) return refuse("stale_command");
  if (r.stamp_s - now > l.max_future_s) return refuse("future_command");
  if (l.require_nav) {
    if (auto p = navProblem(nav, l, now)) return refuse(*p);
  }
  // Seabed clearance is judged on the freshest depth + altitude; without an altimeter reading
  // only the absolute depth bound protects the vehicle.
  const bool alt_known = nav.altitude_m && std::isfinite(*nav.altitude_m) && *nav.altitude_m > 0;
  if (direct) {
    for (double f : r.fins_rad) {
      if (std::fabs(f) > l.max_fin_rad) return refuse("fin_limit");
    }
    if (std::fabs(r.prop_rad_s) > l.max_prop_rad_s) return refuse("prop_limit");
    // Positive elevator pitches the nose down (FORMAT.md): only refuse diving commands.
    const double elevator = 0.5 * (r.fins_rad[2] + r.fins_rad[3]);
    const bool diving = elevator > 0 && r.prop_rad_s > 0;
    if (diving && nav.depth_m >= l.max_depth_m) return refuse("max_depth");
    if (diving && alt_known && *nav.altitude_m < l.min_altitude_m)
      return refuse("seabed_clearance");
    return HelmDecision{true, "ok"};
  }
  if (r.depth_m < l.min_depth_m) return refuse("depth_above_min");
  if (r.depth_m > l.max_depth_m) return refuse("depth_below_max");
  if (r.max_pitch_rad < 0 || r.max_pitch_rad > l.max_pitch_rad) return refuse("pitch_limit");
  if (r.speed_mps < l.min_speed_mps || r.speed_mps > l.max_speed_mps) return refuse("speed_limit");
  if (alt_known) {
    const double seabed_m = nav.depth_m + *nav.altitude_m;
    // Climbing away from the bottom is always allowed; holding or descending is not.
    if (r.depth_m > seabed_m - l.min_altitude_m && !(r.depth_m < nav.depth_m)) {
      return refuse("seabed_clearance");
    }
  }
  return HelmDecision{true, "ok"};
}

}  // namespace protocol
}  // namespace iver3_interface
