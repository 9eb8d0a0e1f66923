#include "can_tools/dataset.h"

#include <sys/stat.h>
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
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

// A column read in the file's unit, converted and renamed for the unit it then holds.
struct Conversion {
  const char* file_name;
  const char* loaded_name;
  double factor;
};

void convert(Table* t, const Conversion& c) {
  auto it = std::find(t->columns.begin(), t->columns.end(), c.file_name);
  if (it == t->columns.end()) return;
  for (double& v : t->data[it - t->columns.begin()]) v *= c.factor;
  *it = c.loaded_name;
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

std::from_chars_result parseNumber(const char* first, const char* last, double* value) {
  // Powers of ten that doubles hold exactly.
  static constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                      1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                      1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  constexpr uint64_t kExact = uint64_t(1) << 53;  // integers below this are exact doubles
  const char* p = first;
  const bool negative = p < last && *p == '-';
  if (negative) ++p;
  uint64_t mantissa = 0;
  int digits = 0, after_point = 0;
  const char* digits_start = p;
  for (; p < last && *p >= '0' && *p <= '9'; ++p, ++digits)
    if (digits < 19) mantissa = mantissa * 10 + static_cast<uint64_t>(*p - '0');
  const bool integer_digits = p > digits_start;
  bool fraction_digits = false;
  if (p < last && *p == '.') {
    const char* f = ++p;
    for (; p < last && *p >= '0' && *p <= '9'; ++p, ++digits, ++after_point)
      if (digits < 19) mantissa = mantissa * 10 + static_cast<uint64_t>(*p - '0');
    fraction_digits = p > f;
  }
  // Anything else (an exponent, inf, nan, too many digits, no digits) is from_chars's.
  const bool plain = (integer_digits || fraction_digits) && digits <= 19 && mantissa < kExact &&
                     after_point <= 22 && !(p < last && (*p == 'e' || *p == 'E'));
  if (!plain) return std::from_chars(first, last, *value);
  // Both operands exact, so the quotient is the correctly rounded value of the decimal: the one
  // from_chars returns.
  double v = static_cast<double>(mantissa);
  if (after_point > 0) v /= kPow10[after_point];
  *value = negative ? -v : v;
  return {p, std::errc()};
}

namespace {

// Why one data line is not a row of numbers; kNone when it is.
enum class RowFault { kNone, kNotANumber, kNotFinite, kWrongFields };

// Parses one data line into out[0..n) (n = the header's columns). On a fault, *why says which
// column and what, in the words of the old strict reader where it had them.
RowFault parseRow(const std::string& line, const std::vector<std::string>& columns, double* out,
                  std::string* why) {
  const size_t n = columns.size();
  size_t fields = 1;
  for (char ch : line) fields += (ch == ',');
  if (fields != n) {
    *why = "expected " + std::to_string(n) + " columns, found " + std::to_string(fields);
    return RowFault::kWrongFields;
  }
  const char* p = line.c_str();
  for (size_t c = 0; c < n; ++c) {
    const char* field_end = std::strchr(p, ',');
    if (!field_end) field_end = p + std::strlen(p);
    // from_chars, not strtod: the same correctly rounded value, without the locale lookups that
    // made strtod the largest cost of reading a dive. It takes no leading blank or '+'.
    const char* start = p;
    while (start < field_end && std::isspace(static_cast<unsigned char>(*start))) ++start;
    if (start < field_end && *start == '+') ++start;
    double v = 0.0;
    const std::from_chars_result parsed = parseNumber(start, field_end, &v);
    const char* end = p;
    if (parsed.ec == std::errc()) {
      end = parsed.ptr;
    } else if (parsed.ec == std::errc::result_out_of_range) {
      end = parsed.ptr;
      v = std::strtod(start, nullptr);  // what it overflows to (inf) or underflows to (0)
    }
    const char* rest = end;
    while (rest < field_end && std::isspace(static_cast<unsigned char>(*rest))) ++rest;
    if (end == p || end > field_end || rest != field_end) {
      *why = "column '" + columns[c] + "' is not a number ('" + std::string(p, field_end) + "')";
      return RowFault::kNotANumber;
    }
    if (!std::isfinite(v)) {
      *why =
          "column '" + columns[c] + "' is not a finite number (" + std::string(p, field_end) + ")";
      return RowFault::kNotFinite;
    }
    out[c] = v;
    p = *field_end ? field_end + 1 : field_end;
  }
  return RowFault::kNone;
}

// For each row, the length of the longest run of rows from it on (in file order) whose times
// increase (or do not decrease when allow_equal), O(n log n).
std::vector<size_t> increasingRunLengths(const std::vector<double>& t, bool allow_equal) {
  std::vector<size_t> len(t.size());
  // best[k]: the latest start time of a run of k + 1 rows in the suffix seen so far; it
  // decreases with k.
  std::vector<double> best;
  for (size_t i = t.size(); i-- > 0;) {
    const double ti = t[i];
    const size_t k =
        std::partition_point(best.begin(), best.end(),
                             [&](double b) { return allow_equal ? b >= ti : b > ti; }) -
        best.begin();
    len[i] = k + 1;
    if (k == best.size())
      best.push_back(ti);
    else
      best[k] = std::max(best[k], ti);
  }
  return len;
}

std::string timeString(double t) {
  return std::to_string(t);
}

}  // namespace

std::string SkippedRows::describe() const {
  std::ostringstream s;
  s << path << ": skipped " << skipped << " of " << rows << " rows (";
  const char* sep = "";
  auto part = [&](size_t count, const char* what) {
    if (count == 0) return;
    s << sep << count << ' ' << what;
    sep = ", ";
  };
  part(not_a_number, "not a number");
  part(not_finite, "not finite");
  part(wrong_fields, "wrong number of columns");
  part(time_order, "time out of order");
  s << "); first at line " << first_line << ": " << first_why;
  return s.str();
}

bool readCsv(const std::string& path, const std::vector<std::string>& required, Table* table,
             std::string* error, bool allow_equal_time) {
  ReadOptions strict;
  strict.strict = true;
  return readCsv(path, required, strict, table, nullptr, error, allow_equal_time);
}

bool readCsv(const std::string& path, const std::vector<std::string>& required,
             const ReadOptions& opt, Table* table, SkippedRows* skipped, std::string* error,
             bool allow_equal_time) {
  std::ifstream in(path);
  if (!in) {
    *error = path + ": cannot open";
    return false;
  }
  Table t;
  t.path = path;
  std::string line;
  if (!std::getline(in, line) || line.empty() || line == "\r") {
    *error = path + ": empty file (no header)";
    return false;
  }
  t.columns = splitHeader(line);
  // Some loggers end every line with a comma: then so does the header, and a row's one trailing
  // empty field is no field.
  std::string header_end = line;
  while (!header_end.empty() && std::isspace(static_cast<unsigned char>(header_end.back())))
    header_end.pop_back();
  const bool trailing_comma = !header_end.empty() && header_end.back() == ',';
  for (const auto& r : required) {
    if (std::find(t.columns.begin(), t.columns.end(), r) == t.columns.end()) {
      *error = path + ": missing column '" + r + "'";
      return false;
    }
  }
  const size_t n_cols = t.columns.size();
  const size_t time_col =
      required.empty()
          ? 0
          : std::find(t.columns.begin(), t.columns.end(), required[0]) - t.columns.begin();
  auto at = [&](size_t line_no) { return path + ":" + std::to_string(line_no) + ": "; };

  // Every row that parses, in file order, with its line number; the corrupt ones counted.
  SkippedRows report;
  report.path = path;
  std::vector<double> values;  // row-major, n_cols per row
  std::vector<size_t> lines;
  std::vector<double> times;
  std::vector<double> row(n_cols);
  // A skipped row: the first one (lowest line) is the one the report names.
  std::vector<std::pair<size_t, std::string>> bad;
  size_t line_no = 1;
  std::string why;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (trailing_comma) {
      while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back())))
        line.pop_back();
      if (!line.empty() && line.back() == ',') line.pop_back();
    }
    ++report.rows;
    const RowFault fault = parseRow(line, t.columns, row.data(), &why);
    if (fault == RowFault::kNone && opt.strict && !times.empty()) {
      const double prev = times.back(), now = row[time_col];
      if (allow_equal_time ? now < prev : now <= prev) {
        *error = at(line_no) + "time is not increasing (" + timeString(prev) + " then " +
                 timeString(now) + ")";
        return false;
      }
    }
    if (fault != RowFault::kNone) {
      if (opt.strict) {
        *error = at(line_no) + why;
        return false;
      }
      if (fault == RowFault::kNotANumber) ++report.not_a_number;
      if (fault == RowFault::kNotFinite) ++report.not_finite;
      if (fault == RowFault::kWrongFields) ++report.wrong_fields;
      if (bad.empty()) bad.emplace_back(line_no, why);
      ++report.skipped;
      continue;
    }
    values.insert(values.end(), row.begin(), row.end());
    lines.push_back(line_no);
    times.push_back(row[time_col]);
  }
  if (report.rows == 0) {
    *error = path + ": no data rows";
    return false;
  }

  // Time order: keep the longest increasing run of rows, the earliest of equally long ones.
  std::vector<char> keep(times.size(), 1);
  if (!opt.strict && !times.empty()) {
    const std::vector<size_t> len = increasingRunLengths(times, allow_equal_time);
    size_t need = *std::max_element(len.begin(), len.end());
    bool have_prev = false;
    double prev = 0.0;
    for (size_t i = 0; i < times.size(); ++i) {
      const bool after = !have_prev || (allow_equal_time ? times[i] >= prev : times[i] > prev);
      keep[i] = need > 0 && len[i] == need && after;
      if (keep[i]) {
        prev = times[i];
        have_prev = true;
        --need;
      }
    }
    // Why each dropped row went: behind the last row kept before it, or ahead of the next.
    // Only the first such row is named (the report names the first corrupt row of all).
    size_t last_kept = times.size();  // none yet
    bool named = false;
    for (size_t i = 0; i < times.size(); ++i) {
      if (keep[i]) {
        last_kept = i;
        continue;
      }
      ++report.time_order;
      ++report.skipped;
      if (named) continue;
      named = true;
      std::string w;
      const bool behind =
          last_kept < times.size() &&
          (allow_equal_time ? times[i] < times[last_kept] : times[i] <= times[last_kept]);
      if (behind && times[i] == times[last_kept]) {
        w = "duplicate time " + timeString(times[i]) + " (as line " +
            std::to_string(lines[last_kept]) + ")";
      } else if (behind) {
        w = "time goes backwards (" + timeString(times[last_kept]) + " at line " +
            std::to_string(lines[last_kept]) + ", then " + timeString(times[i]) + ")";
      } else {
        size_t next = i + 1;
        while (next < times.size() && !keep[next]) ++next;
        w = "time " + timeString(times[i]) + " is ahead of the rows after it";
        if (next < times.size())
          w += " (" + timeString(times[next]) + " at line " + std::to_string(lines[next]) + ")";
      }
      bad.emplace_back(lines[i], w);
    }
  }
  if (!bad.empty()) {
    const auto first = std::min_element(
        bad.begin(), bad.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    report.first_line = first->first;
    report.first_why = first->second;
  }
  const size_t kept = report.rows - report.skipped;
  if (kept == 0) {
    *error = path + ": no valid data rows (all " + std::to_string(report.rows) +
             " corrupt; first at line " + std::to_string(report.first_line) + ": " +
             report.first_why + ")";
    return false;
  }
  if (static_cast<double>(report.skipped) >
      opt.max_corrupt_fraction * static_cast<double>(report.rows)) {
    std::ostringstream s;
    s << path << ": unusable: " << report.skipped << " of " << report.rows
      << " rows corrupt (more than " << 100.0 * opt.max_corrupt_fraction << " %); first at line "
      << report.first_line << ": " << report.first_why;
    *error = s.str();
    return false;
  }
  t.data.assign(n_cols, {});
  for (auto& c : t.data) c.reserve(kept);
  for (size_t i = 0; i < times.size(); ++i) {
    if (!keep[i]) continue;
    for (size_t c = 0; c < n_cols; ++c) t.data[c].push_back(values[i * n_cols + c]);
  }
  *table = std::move(t);
  if (skipped) *skipped = std::move(report);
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
  // A NaN here would reach every range and position of the run.
  bool finite = std::isfinite(out.origin_lat_deg) && std::isfinite(out.origin_lon_deg) &&
                std::isfinite(out.ship_transducer_depth_m) && std::isfinite(out.start_utc) &&
                std::isfinite(out.duration_s) && std::isfinite(out.cycle_s) &&
                std::isfinite(out.prop_rpm) && std::isfinite(out.prop_diameter_m);
  for (double s : out.can_slots_s) finite = finite && std::isfinite(s);
  if (!finite) {
    *error = meta_path + ": a value is not a finite number";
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
  ReadOptions strict;
  strict.strict = true;
  return readDive(dir, with_dvl, strict, dive, nullptr, error);
}

bool readDive(const std::string& dir, bool with_dvl, const ReadOptions& opt, Dive* dive,
              std::vector<SkippedRows>* skipped, std::string* error) {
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
  std::vector<SkippedRows> skips;
  for (const auto& s : specs) {
    SkippedRows sk;
    if (!readCsv(dir + "/" + s.file, s.cols, opt, s.table, &sk, error, s.allow_equal)) return false;
    if (sk.skipped > 0) skips.push_back(std::move(sk));
  }
  for (const Conversion& c : {Conversion{"fin_top_deg", "fin_top_rad", kDeg},
                              Conversion{"fin_bottom_deg", "fin_bottom_rad", kDeg},
                              Conversion{"fin_port_deg", "fin_port_rad", kDeg},
                              Conversion{"fin_stbd_deg", "fin_stbd_rad", kDeg},
                              Conversion{"prop_rpm", "prop_rad_s", kRpmToRadS}})
    convert(&d.actuators, c);
  for (const Conversion& c :
       {Conversion{"heading_deg", "heading_rad", kDeg}, Conversion{"pitch_deg", "pitch_rad", kDeg},
        Conversion{"roll_deg", "roll_rad", kDeg}})
    convert(&d.ahrs, c);
  // A profile that cannot be read is not a reason to refuse the dive: its ranges still have
  // meta.json's speed, and the filter a prior wide enough for it.
  const std::string profile = dir + "/sound_speed_profile.csv";
  if (fileExists(profile) &&
      !marine_io::loadSoundSpeedProfile(profile, d.meta.origin_lat_deg, &d.sound_speed_profile,
                                        &d.sound_speed_profile_error)) {
    d.sound_speed_profile = marine_io::SoundSpeedProfile();
  }
  *dive = std::move(d);
  if (skipped) *skipped = std::move(skips);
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
