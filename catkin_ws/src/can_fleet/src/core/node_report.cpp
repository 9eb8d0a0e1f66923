#include "can_fleet/core/node_report.h"

#include <GeographicLib/LocalCartesian.hpp>

#include <cctype>
#include <cmath>
#include <cstdio>

namespace can_fleet {
namespace core {
namespace {

bool textOk(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s) {
    if (c == ',' || c == '=' || std::isspace(static_cast<unsigned char>(c))) return false;
  }
  return true;
}

// Fixed notation only: isNumber refuses an exponent.
void number(std::string* out, const char* key, double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), ",%s=%.*f", key, decimals, v);
  *out += buf;
}

}  // namespace

bool formatNodeReport(const NodeReport& r, std::string* out, std::string* error) {
  for (const auto* t : {&r.name, &r.type, &r.mode}) {
    if (!textOk(*t)) {
      *error =
          "NAME, TYPE and MODE must be non-empty, without ',', '=' or blanks (got '" + *t + "')";
      return false;
    }
  }
  for (double v :
       {r.x_m, r.y_m, r.speed_mps, r.heading_deg, r.depth_m, r.lat_deg, r.lon_deg, r.time_s}) {
    if (!std::isfinite(v)) {
      *error = "a number of " + r.name + "'s report is not finite";
      return false;
    }
  }
  std::string s = "NAME=" + r.name;
  number(&s, "X", r.x_m, 2);
  number(&s, "Y", r.y_m, 2);
  number(&s, "SPD", r.speed_mps, 2);
  number(&s, "HDG", r.heading_deg, 2);
  number(&s, "DEP", r.depth_m, 2);
  number(&s, "LAT", r.lat_deg, 8);
  number(&s, "LON", r.lon_deg, 8);
  s += ",TYPE=" + r.type + ",MODE=" + r.mode;
  number(&s, "TIME", r.time_s, 3);
  *out = s;
  return true;
}

std::string nodeReportMode(const StatusReport& r) {
  if (r.backseat_commanding) return "BACKSEAT";
  std::string m = helmModeName(r.helm);
  for (char& c : m) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return m;
}

MapOrigin::MapOrigin(double lat_deg, double lon_deg) {
  valid_ = std::isfinite(lat_deg) && std::isfinite(lon_deg) && std::abs(lat_deg) < 90.0 &&
           std::abs(lon_deg) <= 180.0;
  if (valid_) lc_.reset(new GeographicLib::LocalCartesian(lat_deg, lon_deg, 0.0));
}

MapOrigin::~MapOrigin() = default;
MapOrigin::MapOrigin(MapOrigin&&) noexcept = default;
MapOrigin& MapOrigin::operator=(MapOrigin&&) noexcept = default;

bool MapOrigin::toGeodetic(double east_m, double north_m, double depth_m, double* lat_deg,
                           double* lon_deg) const {
  if (!valid_ || !std::isfinite(east_m) || !std::isfinite(north_m) || !std::isfinite(depth_m)) {
    return false;
  }
  double h = 0.0;
  lc_->Reverse(east_m, north_m, -depth_m, *lat_deg, *lon_deg, h);
  return true;
}

}  // namespace core
}  // namespace can_fleet
