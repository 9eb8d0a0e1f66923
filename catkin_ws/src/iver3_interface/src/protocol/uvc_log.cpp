#include "iver3_interface/protocol/uvc_log.h"

#include <algorithm>
#include <cmath>

#include "iver3_interface/protocol/messages.h"
#include "marine_io/civil_time.h"
#include "marine_io/fields.h"

namespace iver3_interface {
namespace protocol {

namespace {
using marine_io::parseDouble;
using marine_io::parseInt;
using marine_io::splitFields;
using marine_io::trim;

bool getLine(std::istream& in, std::string* line) {
  if (!std::getline(in, *line)) return false;
  if (!line->empty() && line->back() == '\r') line->pop_back();
  return true;
}
}  // namespace

bool UvcLogReader::readHeader(std::istream& in) {
  std::string line;
  while (getLine(in, &line)) {
    if (trim(line).empty()) continue;
    const auto names = splitFields(line, ';');
    columns_.clear();
    for (std::size_t i = 0; i < names.size(); ++i) {
      const std::string n = trim(names[i]);
      // UVC 3.x repeats some names (Roll Angle, Pitch Angle): the first one is the sensor.
      if (!n.empty() && columns_.find(n) == columns_.end()) columns_[n] = static_cast<int>(i);
    }
    if (columns_.size() < 2) {
      error_ = "header has fewer than two named columns";
      return false;
    }
    return true;
  }
  error_ = "empty file";
  return false;
}

int UvcLogReader::column(const std::string& name) const {
  auto it = columns_.find(name);
  return it == columns_.end() ? -1 : it->second;
}

const std::string* UvcLogReader::cell(const std::string& name) const {
  const int c = column(name);
  if (c < 0 || static_cast<std::size_t>(c) >= cells_.size()) return nullptr;
  return &cells_[c];
}

std::optional<double> UvcLogReader::num(const std::string& name) const {
  const std::string* s = cell(name);
  if (!s) return std::nullopt;
  return parseDouble(trim(*s));
}

std::optional<double> UvcLogReader::parseDateTime(const std::string& date_in,
                                                  const std::string& time_in) {
  const std::string date = trim(date_in);
  std::string time = trim(time_in);
  const auto d = splitFields(date, '/');
  if (d.size() != 3) return std::nullopt;
  auto mo = parseInt(d[0]);
  auto dd = parseInt(d[1]);
  auto yy = parseInt(d[2]);
  if (!mo || !dd || !yy || *mo < 1 || *mo > 12 || *dd < 1 || *dd > 31) return std::nullopt;
  long year = *yy;
  if (d[2].size() <= 2) year += 2000;
  if (year < 1970 || year > 2200) return std::nullopt;
  int pm = -1;  // -1: 24-hour clock
  if (time.size() > 2) {
    const std::string suf = time.substr(time.size() - 2);
    if (suf == "AM" || suf == "am" || suf == "PM" || suf == "pm") {
      pm = (suf[0] == 'P' || suf[0] == 'p') ? 1 : 0;
      time = trim(time.substr(0, time.size() - 2));
    }
  }
  const auto t = splitFields(time, ':');
  if (t.size() != 3) return std::nullopt;
  auto hh = parseInt(t[0]);
  auto mm = parseInt(t[1]);
  auto ss = parseDouble(t[2]);
  if (!hh || !mm || !ss || *hh < 0 || *hh > 23 || *mm < 0 || *mm > 59 || *ss < 0 || *ss >= 61) {
    return std::nullopt;
  }
  long h = *hh;
  if (pm >= 0) {
    if (h < 1 || h > 12) return std::nullopt;
    h = (h % 12) + (pm ? 12 : 0);
  }
  return static_cast<double>(
             marine_io::daysFromCivil(year, static_cast<int>(*mo), static_cast<int>(*dd))) *
             86400.0 +
         static_cast<double>(h * 3600 + *mm * 60) + *ss;
}

bool UvcLogReader::next(std::istream& in, UvcLogSample* out) {
  std::string line;
  while (getLine(in, &line)) {
    if (trim(line).empty()) continue;
    cells_ = splitFields(line, ';');
    // Some UVC versions end every row with ';': allow one trailing empty cell either way.
    std::size_t n = cells_.size();
    if (n == columns_.size() + 1 && trim(cells_.back()).empty()) --n;
    int max_col = -1;
    for (const auto& c : columns_) max_col = std::max(max_col, c.second);
    if (n < static_cast<std::size_t>(max_col + 1)) {
      ++bad_rows_;
      continue;
    }
    UvcLogSample s;
    const std::string* date = cell("Date");
    const std::string* time = cell("Time");
    if (date && time) {
      auto t = parseDateTime(*date, *time);
      if (t) s.stamp_s = *t + opts_.utc_offset_s;
    }
    s.lat_deg = num("Latitude");
    s.lon_deg = num("Longitude");
    if (s.lat_deg && std::fabs(*s.lat_deg) > 90.0) s.lat_deg.reset();
    if (s.lon_deg && std::fabs(*s.lon_deg) > 180.0) s.lon_deg.reset();
    if (auto h = num("C True Heading")) s.heading_rad = *h * kDegToRad;
    if (auto p = num("Pitch Angle")) s.pitch_rad = *p * kDegToRad;
    if (auto r = num("Roll Angle")) s.roll_rad = *r * kDegToRad;
    // The header states metres from UVC 4.7 on; older logs without "(m)" are in feet.
    if (auto d = num("DFS Depth (m)")) {
      s.depth_m = *d;
    } else if (auto f = num("DFS Depth")) {
      s.depth_m = *f * kFootToM;
    }
    if (auto a = num("DTB Height (m)")) {
      s.altitude_m = *a;
    } else if (auto f = num("DTB Height")) {
      s.altitude_m = *f * kFootToM;
    }
    if (auto v = num("Vehicle Speed (kn)")) {
      s.speed_mps = *v * kKnotToMps;
    } else if (auto v2 = num("DR Speed")) {
      s.speed_mps = *v2 * kKnotToMps;
    }
    s.fin_pitch_r = num("Fin Pitch R") ? num("Fin Pitch R") : num("Pitch R");
    s.fin_pitch_l = num("Fin Pitch L") ? num("Fin Pitch L") : num("Pitch L");
    s.fin_yaw_t = num("Fin Yaw T") ? num("Fin Yaw T") : num("Yaw T");
    s.fin_yaw_b = num("Fin Yaw B");
    s.motor_cmd = num("Motor Speed CMD") ? num("Motor Speed CMD") : num("Speed CMD");
    if (const std::string* v = cell("Vehicle State")) {
      s.vehicle_state = trim(*v);
    } else if (const std::string* v2 = cell("State")) {
      s.vehicle_state = trim(*v2);
    }
    if (const std::string* e = cell("Error State")) s.error_state = trim(*e);
    *out = s;
    return true;
  }
  return false;
}

}  // namespace protocol
}  // namespace iver3_interface
