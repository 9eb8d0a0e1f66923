#include "can_tools/dataset.h"

#include <sys/stat.h>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace can_tools {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kRpmToRadS = 2.0 * 3.14159265358979323846 / 60.0;

std::vector<std::string> splitHeader(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string item;
  while (std::getline(ss, item, ',')) {
    item.erase(std::remove_if(item.begin(), item.end(), ::isspace), item.end());
    out.push_back(item);
  }
  return out;
}

void scale(Table* t, const std::string& col, double k) {
  auto it = std::find(t->columns.begin(), t->columns.end(), col);
  if (it == t->columns.end()) return;
  for (double& v : t->data[it - t->columns.begin()]) v *= k;
}

}  // namespace

const std::vector<double>& Table::col(const std::string& name) const {
  auto it = std::find(columns.begin(), columns.end(), name);
  if (it == columns.end()) throw std::out_of_range(path + ": no column " + name);
  return data[it - columns.begin()];
}

bool makeDirs(const std::string& path) {
  std::string cur;
  for (size_t i = 0; i <= path.size(); ++i) {
    if ((i == path.size() || path[i] == '/') && !cur.empty()) ::mkdir(cur.c_str(), 0755);
    if (i < path.size()) cur += path[i];
  }
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

size_t holdIndex(const std::vector<double>& times, double t) {
  auto it = std::upper_bound(times.begin(), times.end(), t);
  return it == times.begin() ? 0 : static_cast<size_t>(it - times.begin()) - 1;
}

bool fileExists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

bool readCsv(const std::string& path, const std::vector<std::string>& required, Table* table,
             std::string* error, bool allow_equal_time) {
  std::ifstream in(path);
  if (!in) {
    *error = path + ": cannot open";
    return false;
  }
  Table t;
  t.path = path;
  std::string line;
  if (!std::getline(in, line) || line.empty()) {
    *error = path + ": empty file (no header)";
    return false;
  }
  t.columns = splitHeader(line);
  for (const auto& r : required) {
    if (std::find(t.columns.begin(), t.columns.end(), r) == t.columns.end()) {
      *error = path + ": missing column '" + r + "'";
      return false;
    }
  }
  t.data.assign(t.columns.size(), {});
  size_t line_no = 1;
  const size_t time_col =
      required.empty()
          ? 0
          : std::find(t.columns.begin(), t.columns.end(), required[0]) - t.columns.begin();
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    const char* p = line.c_str();
    for (size_t c = 0; c < t.columns.size(); ++c) {
      char* end = nullptr;
      const double v = std::strtod(p, &end);
      if (end == p || !std::isfinite(v)) {
        *error = path + ":" + std::to_string(line_no) + ": column '" + t.columns[c] +
                 "' is not a finite number";
        return false;
      }
      t.data[c].push_back(v);
      p = end;
      if (c + 1 < t.columns.size()) {
        if (*p != ',') {
          *error = path + ":" + std::to_string(line_no) + ": expected " +
                   std::to_string(t.columns.size()) + " columns";
          return false;
        }
        ++p;
      }
    }
    const auto& tc = t.data[time_col];
    const size_t n = tc.size();
    if (n >= 2 && (allow_equal_time ? tc[n - 1] < tc[n - 2] : tc[n - 1] <= tc[n - 2])) {
      *error = path + ":" + std::to_string(line_no) + ": time is not increasing (" +
               std::to_string(tc[n - 2]) + " then " + std::to_string(tc[n - 1]) + ")";
      return false;
    }
  }
  if (t.rows() == 0) {
    *error = path + ": no data rows";
    return false;
  }
  *table = std::move(t);
  return true;
}

bool readDiveMeta(const std::string& dir, DiveMeta* meta, std::string* error) {
  DiveMeta out;
  const std::string meta_path = dir + "/meta.json";
  if (!fileExists(meta_path)) {
    *error = meta_path + ": missing (is " + dir + " a dive folder?)";
    return false;
  }
  try {
    const YAML::Node m = YAML::LoadFile(meta_path);
    out.name = m["name"] ? m["name"].as<std::string>() : dir;
    if (!m["origin"] || !m["origin"]["lat_deg"] || !m["origin"]["lon_deg"]) {
      *error = meta_path + ": needs origin.lat_deg and origin.lon_deg";
      return false;
    }
    out.origin_lat_deg = m["origin"]["lat_deg"].as<double>();
    out.origin_lon_deg = m["origin"]["lon_deg"].as<double>();
    if (!m["sound_speed_mps"]) {
      *error = meta_path + ": needs sound_speed_mps";
      return false;
    }
    out.sound_speed_mps = m["sound_speed_mps"].as<double>();
    if (m["ship_transducer_depth_m"])
      out.ship_transducer_depth_m = m["ship_transducer_depth_m"].as<double>();
    if (m["start_utc_epoch_s"]) out.start_utc = m["start_utc_epoch_s"].as<double>();
    if (m["duration_s"]) out.duration_s = m["duration_s"].as<double>();
    if (m["tdma"]) {
      if (m["tdma"]["cycle_s"]) out.cycle_s = m["tdma"]["cycle_s"].as<double>();
      if (m["tdma"]["ship_to_auv_can_slots_s"])
        out.can_slots_s = m["tdma"]["ship_to_auv_can_slots_s"].as<std::vector<double>>();
    }
    if (m["mission"] && m["mission"]["prop_rpm"])
      out.prop_rpm = m["mission"]["prop_rpm"].as<double>();
    if (m["vehicle"] && m["vehicle"]["prop_diameter_m"])
      out.prop_diameter_m = m["vehicle"]["prop_diameter_m"].as<double>();
  } catch (const YAML::Exception& e) {
    *error = meta_path + ": " + e.what();
    return false;
  }
  if (!(out.sound_speed_mps > 1000.0 && out.sound_speed_mps < 2000.0)) {
    *error = meta_path + ": sound_speed_mps out of range";
    return false;
  }
  *meta = out;
  return true;
}

bool readDive(const std::string& dir, bool with_dvl, Dive* dive, std::string* error) {
  Dive d;
  d.dir = dir;
  if (!readDiveMeta(dir, &d.meta, error)) return false;
  struct Spec {
    const char* file;
    Table* table;
    std::vector<std::string> cols;
    bool allow_equal;
  };
  std::vector<Spec> specs = {
      {"vehicle_actuators.csv",
       &d.actuators,
       {"t", "fin_top_deg", "fin_bottom_deg", "fin_port_deg", "fin_stbd_deg", "prop_rpm"},
       false},
      {"vehicle_ahrs.csv", &d.ahrs, {"t", "heading_deg", "pitch_deg", "roll_deg"}, false},
      {"vehicle_depth.csv", &d.depth, {"t", "depth_m"}, false},
      {"vehicle_gps.csv", &d.vehicle_gps, {"t", "lat_deg", "lon_deg"}, false},
      {"ship_gps.csv", &d.ship_gps, {"t", "lat_deg", "lon_deg"}, false},
      {"owtt.csv",
       &d.owtt,
       {"toa", "tol", "src", "dest", "travel_time_s", "ship_lat_deg", "ship_lon_deg",
        "ship_depth_m", "range_rate_mps"},
       true},
  };
  if (with_dvl) {
    specs.push_back({"vehicle_dvl.csv", &d.dvl, {"t", "u_mps", "v_mps", "w_mps"}, false});
  }
  for (const auto& s : specs) {
    if (!readCsv(dir + "/" + s.file, s.cols, s.table, error, s.allow_equal)) return false;
  }
  scale(&d.actuators, "fin_top_deg", kDeg);
  scale(&d.actuators, "fin_bottom_deg", kDeg);
  scale(&d.actuators, "fin_port_deg", kDeg);
  scale(&d.actuators, "fin_stbd_deg", kDeg);
  scale(&d.actuators, "prop_rpm", kRpmToRadS);
  scale(&d.ahrs, "heading_deg", kDeg);
  scale(&d.ahrs, "pitch_deg", kDeg);
  scale(&d.ahrs, "roll_deg", kDeg);
  *dive = std::move(d);
  return true;
}

bool readTruth(const std::string& dir, Table* truth, std::string* error) {
  return readCsv(dir + "/truth.csv",
                 {"t", "lat_deg", "lon_deg", "depth_m", "north_m", "east_m", "yaw_deg", "u_mps",
                  "v_mps", "w_mps", "current_n_mps", "current_e_mps"},
                 truth, error);
}

bool interpolate(const Table& table, const std::string& y, double t, double* value) {
  const auto& ts = table.data[0];
  if (ts.empty() || t < ts.front() || t > ts.back()) return false;
  const auto& ys = table.col(y);
  auto it = std::lower_bound(ts.begin(), ts.end(), t);
  size_t i = it - ts.begin();
  if (i == 0) {
    *value = ys[0];
    return true;
  }
  const double t0 = ts[i - 1], t1 = ts[i];
  const double a = (t1 > t0) ? (t - t0) / (t1 - t0) : 0.0;
  *value = ys[i - 1] + a * (ys[i] - ys[i - 1]);
  return true;
}

}  // namespace can_tools
