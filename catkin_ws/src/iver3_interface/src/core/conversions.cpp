#include "iver3_interface/core/conversions.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace iver3_interface {

Quaternion attitudeNedFrdToEnuFlu(double roll, double pitch, double yaw) {
  // R_enu_flu = A * R_ned_frd * B, with A = NED->ENU axis swap and B = FLU->FRD axis flip.
  // Done with matrices rather than an Euler shortcut so the test can check the shortcut.
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  const double r[3][3] = {{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr},
                          {sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr},
                          {-sp, cp * sr, cp * cr}};
  const double a[3][3] = {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}};
  const double b[3] = {1, -1, -1};  // diagonal
  double m[3][3];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double s = 0;
      for (int k = 0; k < 3; ++k) s += a[i][k] * r[k][j];
      m[i][j] = s * b[j];
    }
  }
  Quaternion q;
  const double tr = m[0][0] + m[1][1] + m[2][2];
  if (tr > 0) {
    const double s = std::sqrt(tr + 1.0) * 2.0;
    q.w = 0.25 * s;
    q.x = (m[2][1] - m[1][2]) / s;
    q.y = (m[0][2] - m[2][0]) / s;
    q.z = (m[1][0] - m[0][1]) / s;
  } else if (m[0][0] > m[1][1] && m[0][0] > m[2][2]) {
    const double s = std::sqrt(1.0 + m[0][0] - m[1][1] - m[2][2]) * 2.0;
    q.w = (m[2][1] - m[1][2]) / s;
    q.x = 0.25 * s;
    q.y = (m[0][1] + m[1][0]) / s;
    q.z = (m[0][2] + m[2][0]) / s;
  } else if (m[1][1] > m[2][2]) {
    const double s = std::sqrt(1.0 + m[1][1] - m[0][0] - m[2][2]) * 2.0;
    q.w = (m[0][2] - m[2][0]) / s;
    q.x = (m[0][1] + m[1][0]) / s;
    q.y = 0.25 * s;
    q.z = (m[1][2] + m[2][1]) / s;
  } else {
    const double s = std::sqrt(1.0 + m[2][2] - m[0][0] - m[1][1]) * 2.0;
    q.w = (m[1][0] - m[0][1]) / s;
    q.x = (m[0][2] + m[2][0]) / s;
    q.y = (m[1][2] + m[2][1]) / s;
    q.z = 0.25 * s;
  }
  // A canonical sign (w >= 0) keeps published quaternions comparable across samples.
  if (q.w < 0) {
    q.w = -q.w;
    q.x = -q.x;
    q.y = -q.y;
    q.z = -q.z;
  }
  return q;
}

std::array<double, 3> frdToFlu(const std::array<double, 3>& v) {
  return {v[0], -v[1], -v[2]};
}
std::array<double, 3> nedToEnu(const std::array<double, 3>& v) {
  return {v[1], v[0], -v[2]};
}
std::array<double, 3> enuToNed(const std::array<double, 3>& v) {
  return {v[1], v[0], -v[2]};
}

namespace {
bool validate(const Calibration& c, std::string* error) {
  for (std::size_t i = 0; i < c.fins.size(); ++i) {
    const auto& f = c.fins[i];
    if (!(f.gain_rad_per_count > 0) || !std::isfinite(f.gain_rad_per_count)) {
      *error = "fin " + std::to_string(i) + ": gain must be > 0";
      return false;
    }
    if (f.sign != 1.0 && f.sign != -1.0) {
      *error = "fin " + std::to_string(i) + ": sign must be +1 or -1";
      return false;
    }
    if (!(f.zero_counts >= 0 && f.zero_counts <= 255)) {
      *error = "fin " + std::to_string(i) + ": zero must be in 0..255";
      return false;
    }
  }
  if (c.motor_counts_rpm.size() < 2) {
    *error = "motor table needs at least two points";
    return false;
  }
  for (std::size_t i = 0; i < c.motor_counts_rpm.size(); ++i) {
    const auto& p = c.motor_counts_rpm[i];
    if (!std::isfinite(p.first) || !std::isfinite(p.second) || p.first < 0 || p.first > 255) {
      *error = "motor table: counts must be in 0..255 and values finite";
      return false;
    }
    if (i > 0 && (p.first <= c.motor_counts_rpm[i - 1].first ||
                  p.second < c.motor_counts_rpm[i - 1].second)) {
      *error = "motor table: counts must increase and rpm must not decrease";
      return false;
    }
  }
  if (!(c.max_fin_rad > 0) || !std::isfinite(c.max_fin_rad)) {
    *error = "max_fin_deg must be > 0";
    return false;
  }
  return true;
}
}  // namespace

bool parseCalibrationYaml(const std::string& text, Calibration* out, std::string* error) {
  static const char* kFinKeys[4] = {"top", "bottom", "port", "starboard"};
  Calibration c;
  try {
    const YAML::Node root = YAML::Load(text);
    const YAML::Node fins = root["fins"];
    if (!fins || !fins.IsMap()) {
      *error = "missing map 'fins'";
      return false;
    }
    for (int i = 0; i < 4; ++i) {
      const YAML::Node f = fins[kFinKeys[i]];
      if (!f) {
        *error = std::string("missing fins/") + kFinKeys[i];
        return false;
      }
      if (!f["zero_counts"] || !f["gain_deg_per_count"] || !f["sign"]) {
        *error =
            std::string("fins/") + kFinKeys[i] + " needs zero_counts, gain_deg_per_count, sign";
        return false;
      }
      c.fins[i].zero_counts = f["zero_counts"].as<double>();
      c.fins[i].gain_rad_per_count = f["gain_deg_per_count"].as<double>() * kDegToRad;
      c.fins[i].sign = f["sign"].as<double>();
    }
    if (root["max_fin_deg"]) c.max_fin_rad = root["max_fin_deg"].as<double>() * kDegToRad;
    const YAML::Node motor = root["motor_counts_rpm"];
    if (!motor || !motor.IsSequence()) {
      *error = "missing list 'motor_counts_rpm'";
      return false;
    }
    c.motor_counts_rpm.clear();
    for (const auto& p : motor) {
      if (!p.IsSequence() || p.size() != 2) {
        *error = "motor_counts_rpm entries must be [counts, rpm]";
        return false;
      }
      c.motor_counts_rpm.emplace_back(p[0].as<double>(), p[1].as<double>());
    }
  } catch (const std::exception& e) {
    *error = std::string("yaml: ") + e.what();
    return false;
  }
  if (!validate(c, error)) return false;
  *out = c;
  return true;
}

bool loadCalibrationFile(const std::string& path, Calibration* out, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = "cannot open " + path;
    return false;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return parseCalibrationYaml(ss.str(), out, error);
}

double finCountsToRad(const Calibration& cal, int i, uint8_t counts) {
  const auto& f = cal.fins[i];
  return f.sign * f.gain_rad_per_count * (static_cast<double>(counts) - f.zero_counts);
}

uint8_t finRadToCounts(const Calibration& cal, int i, double angle_rad, bool* saturated) {
  const auto& f = cal.fins[i];
  bool sat = false;
  double c = std::isfinite(angle_rad) ? f.zero_counts + angle_rad / (f.sign * f.gain_rad_per_count)
                                      : f.zero_counts;
  c = std::round(c);
  if (c < 0) {
    c = 0;
    sat = true;
  } else if (c > 255) {
    c = 255;
    sat = true;
  }
  if (saturated) *saturated = sat;
  return static_cast<uint8_t>(c);
}

double motorCountsToRadPerSec(const Calibration& cal, uint8_t counts) {
  const auto& t = cal.motor_counts_rpm;
  const double x = counts;
  if (x <= t.front().first) return t.front().second * kRpmToRadPerSec;
  if (x >= t.back().first) return t.back().second * kRpmToRadPerSec;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (x <= t[i].first) {
      const double a = (x - t[i - 1].first) / (t[i].first - t[i - 1].first);
      return (t[i - 1].second + a * (t[i].second - t[i - 1].second)) * kRpmToRadPerSec;
    }
  }
  return t.back().second * kRpmToRadPerSec;
}

uint8_t motorRadPerSecToCounts(const Calibration& cal, double prop_rad_s, bool* saturated) {
  const auto& t = cal.motor_counts_rpm;
  bool sat = false;
  double counts;
  const double rpm = std::isfinite(prop_rad_s) ? prop_rad_s / kRpmToRadPerSec : 0.0;
  if (rpm < t.front().second) {
    counts = t.front().first;
    sat = true;
  } else if (rpm > t.back().second) {
    counts = t.back().first;
    sat = true;
  } else {
    // First point at or above the request; a flat run of equal values (a dead band) maps to
    // its middle so that "stop" lands on neutral rather than on the edge of the band.
    std::size_t lo = 0;
    while (lo < t.size() && t[lo].second < rpm) ++lo;
    if (t[lo].second == rpm) {
      std::size_t hi = lo;
      while (hi + 1 < t.size() && t[hi + 1].second == rpm) ++hi;
      counts = 0.5 * (t[lo].first + t[hi].first);
    } else {
      const double a = (rpm - t[lo - 1].second) / (t[lo].second - t[lo - 1].second);
      counts = t[lo - 1].first + a * (t[lo].first - t[lo - 1].first);
    }
  }
  if (saturated) *saturated = sat;
  return static_cast<uint8_t>(std::clamp(std::round(counts), 0.0, 255.0));
}

}  // namespace iver3_interface
