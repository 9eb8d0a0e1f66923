#include "can_sim/core/ship_track.h"

#include <algorithm>
#include <cmath>

namespace can_sim {
namespace ship {

bool ShipTrack::validate(const ShipTrackParams& p, std::string* error) {
  if (!std::isfinite(p.origin_lat_deg) || std::abs(p.origin_lat_deg) >= 90.0 ||
      !std::isfinite(p.origin_lon_deg) || std::abs(p.origin_lon_deg) > 180.0) {
    *error = "origin latitude must be in (-90, 90) deg and longitude in [-180, 180] deg";
    return false;
  }
  if (p.waypoints_ne.size() < 2) {
    *error = "a ship track needs at least two waypoints";
    return false;
  }
  double len = 0.0;
  for (size_t i = 0; i < p.waypoints_ne.size(); ++i) {
    const auto& w = p.waypoints_ne[i];
    if (!std::isfinite(w.first) || !std::isfinite(w.second)) {
      *error = "waypoint " + std::to_string(i) + " is not finite";
      return false;
    }
    if (i > 0) {
      len += std::hypot(w.first - p.waypoints_ne[i - 1].first,
                        w.second - p.waypoints_ne[i - 1].second);
    }
  }
  if (!(len > 0.0)) {
    *error = "the waypoints are all at one place";
    return false;
  }
  if (!std::isfinite(p.speed_mps) || !(p.speed_mps > 0.0)) {
    *error = "speed must be > 0 m/s";
    return false;
  }
  if (!std::isfinite(p.transducer_depth_m) || p.transducer_depth_m < 0.0) {
    *error = "transducer depth must be >= 0 m";
    return false;
  }
  return true;
}

ShipTrack::ShipTrack(const ShipTrackParams& p)
    : p_(p), points_(p.waypoints_ne), frame_(p.origin_lat_deg, p.origin_lon_deg) {
  if (p_.loop) points_.push_back(points_.front());
  cumulative_.push_back(0.0);
  for (size_t i = 1; i < points_.size(); ++i) {
    cumulative_.push_back(cumulative_.back() +
                          std::hypot(points_[i].first - points_[i - 1].first,
                                     points_[i].second - points_[i - 1].second));
  }
}

ShipSample ShipTrack::at(double elapsed_s) const {
  ShipSample s;
  double d = std::max(0.0, elapsed_s) * p_.speed_mps;
  const double total = length();
  bool moving = true;
  if (p_.loop) {
    d = std::fmod(d, total);
  } else if (d >= total) {
    d = total;
    moving = false;
  }
  // The leg holding distance d; zero-length legs (repeated waypoints) are skipped over.
  size_t i = std::upper_bound(cumulative_.begin(), cumulative_.end(), d) - cumulative_.begin();
  i = std::min(std::max<size_t>(i, 1), points_.size() - 1);
  while (i > 1 && cumulative_[i] - cumulative_[i - 1] <= 0.0) --i;
  const double leg = cumulative_[i] - cumulative_[i - 1];
  const auto& a = points_[i - 1];
  const auto& b = points_[i];
  const double f = leg > 0.0 ? std::min(1.0, (d - cumulative_[i - 1]) / leg) : 1.0;
  s.north_m = a.first + f * (b.first - a.first);
  s.east_m = a.second + f * (b.second - a.second);
  if (moving && leg > 0.0) {
    s.vel_north_mps = p_.speed_mps * (b.first - a.first) / leg;
    s.vel_east_mps = p_.speed_mps * (b.second - a.second) / leg;
  }
  double depth;
  frame_.toGeodetic(Eigen::Vector3d(s.north_m, s.east_m, 0.0), &s.lat_deg, &s.lon_deg, &depth);
  return s;
}

ShipSample NoisyGps::measure(const ShipSample& truth, const can_nav::core::LocalFrame& frame) {
  ShipSample m = truth;
  m.north_m += sigma_m_ * normal_(gen_);
  m.east_m += sigma_m_ * normal_(gen_);
  double depth;
  frame.toGeodetic(Eigen::Vector3d(m.north_m, m.east_m, 0.0), &m.lat_deg, &m.lon_deg, &depth);
  return m;
}

}  // namespace ship
}  // namespace can_sim
