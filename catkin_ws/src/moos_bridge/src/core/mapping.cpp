#include "moos_bridge/core/mapping.h"

#include <cmath>
#include <cstdio>

namespace moos_bridge {
namespace core {

std::optional<NavField> navFieldFromName(const std::string& name) {
  static const std::map<std::string, NavField> kNames = {
      {"nav_x", NavField::kX},          {"nav_y", NavField::kY},
      {"nav_lat", NavField::kLat},      {"nav_long", NavField::kLong},
      {"nav_depth", NavField::kDepth},  {"nav_heading", NavField::kHeading},
      {"nav_yaw", NavField::kYaw},      {"nav_speed", NavField::kSpeed},
      {"nav_status", NavField::kStatus}};
  const auto it = kNames.find(name);
  if (it == kNames.end()) return std::nullopt;
  return it->second;
}

bool isFixField(NavField f) {
  return f == NavField::kX || f == NavField::kY || f == NavField::kLat || f == NavField::kLong ||
         f == NavField::kDepth || f == NavField::kStatus;
}

bool RateLimiter::allow(const std::string& key, double min_interval_s, double now_s) {
  auto it = last_.find(key);
  // A clock that went backwards (restart, replay) must not silence a variable for ever.
  if (it != last_.end() && min_interval_s > 0.0 && now_s >= it->second &&
      now_s - it->second < min_interval_s) {
    return false;
  }
  last_[key] = now_s;
  return true;
}

double headingDeg(double heading_rad) {
  double d = std::fmod(heading_rad * 180.0 / M_PI, 360.0);
  if (d < 0.0) d += 360.0;
  if (d >= 360.0) d -= 360.0;  // -1e-17 rounds up to 360
  return d;
}

double moosYaw(double heading_rad) {
  double y = std::fmod(-heading_rad + M_PI, 2.0 * M_PI);
  if (y < 0.0) y += 2.0 * M_PI;
  y -= M_PI;
  return y >= M_PI ? y - 2.0 * M_PI : y;
}

double sigmaMajor(const NavFix& f) {
  if (!(f.var_east_m2 >= 0.0) || !(f.var_north_m2 >= 0.0) || !std::isfinite(f.cov_en_m2)) {
    return -1.0;
  }
  const double mean = 0.5 * (f.var_east_m2 + f.var_north_m2);
  const double half = 0.5 * (f.var_east_m2 - f.var_north_m2);
  const double lmax = mean + std::sqrt(half * half + f.cov_en_m2 * f.cov_en_m2);
  if (!std::isfinite(lmax) || lmax < 0.0) return -1.0;
  return std::sqrt(lmax);
}

std::string statusString(const NavFix& fix, const FilterHealth& h) {
  char buf[384];
  const double sm = sigmaMajor(fix);
  const bool cov = sm >= 0.0;
  std::snprintf(buf, sizeof buf,
                "sigma_major=%s,sigma_east=%s,sigma_north=%s,estimator=%s,initialized=%s,"
                "diverged=%s,ranges_used=%u,ranges_rejected=%u",
                cov ? std::to_string(sm).c_str() : "unknown",
                cov ? std::to_string(std::sqrt(fix.var_east_m2)).c_str() : "unknown",
                cov ? std::to_string(std::sqrt(fix.var_north_m2)).c_str() : "unknown",
                h.known ? h.estimator.c_str() : "unknown",
                h.known ? (h.initialized ? "true" : "false") : "unknown",
                h.known ? (h.diverged ? "true" : "false") : "unknown", h.ranges_used,
                h.ranges_rejected);
  return buf;
}

NavMapper::NavMapper(std::vector<OutputRule> rules, const MoosGrid& grid)
    : rules_(std::move(rules)), grid_(grid) {}

void NavMapper::add(const OutputRule& r, double v, double now_s, std::vector<Posting>* out) {
  if (!std::isfinite(v)) {
    ++refused_[r.var];
    return;
  }
  if (!limiter_.allow(r.var, r.min_interval_s, now_s)) return;
  Posting p;
  p.var = r.var;
  p.value = v;
  out->push_back(p);
}

std::vector<Posting> NavMapper::fromFix(const NavFix& fix, const FilterHealth& health,
                                        double now_s) {
  std::vector<Posting> out;
  double x = NAN, y = NAN;
  const bool on_grid = grid_.forward(fix.lat_deg, fix.lon_deg, &x, &y);
  for (const auto& r : rules_) {
    switch (r.field) {
      case NavField::kX:
        add(r, on_grid ? x : NAN, now_s, &out);
        break;
      case NavField::kY:
        add(r, on_grid ? y : NAN, now_s, &out);
        break;
      case NavField::kLat:
        add(r, on_grid ? fix.lat_deg : NAN, now_s, &out);
        break;
      case NavField::kLong:
        add(r, on_grid ? fix.lon_deg : NAN, now_s, &out);
        break;
      case NavField::kDepth:
        add(r, fix.depth_m, now_s, &out);
        break;
      case NavField::kStatus:
        if (limiter_.allow(r.var, r.min_interval_s, now_s)) {
          Posting p;
          p.var = r.var;
          p.is_string = true;
          p.text = statusString(fix, health);
          out.push_back(p);
        }
        break;
      default:
        break;
    }
  }
  return out;
}

std::vector<Posting> NavMapper::fromMotion(const NavMotion& m, double now_s) {
  std::vector<Posting> out;
  const bool hdg_ok = std::isfinite(m.heading_rad);
  for (const auto& r : rules_) {
    switch (r.field) {
      case NavField::kHeading:
        add(r, hdg_ok ? headingDeg(m.heading_rad) : NAN, now_s, &out);
        break;
      case NavField::kYaw:
        add(r, hdg_ok ? moosYaw(m.heading_rad) : NAN, now_s, &out);
        break;
      case NavField::kSpeed:
        add(r, m.speed_mps >= 0.0 ? m.speed_mps : NAN, now_s, &out);
        break;
      default:
        break;
    }
  }
  return out;
}

}  // namespace core
}  // namespace moos_bridge
