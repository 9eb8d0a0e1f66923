#include "marine_io/sound_speed.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <utility>

// Self-contained on purpose (no fields.h): the fuzz target is built from this file alone.

namespace marine_io {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::size_t kMaxFileBytes = std::size_t{64} << 20;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Strict decimal: strtod alone would take "nan", "inf", hex floats, leading spaces and a
// half-read "12abc"; a number that overflows or underflows (ERANGE) is refused as well.
bool parseNumber(const std::string& s, double* v) {
  if (s.empty() || s.size() > 64) return false;
  for (char ch : s) {
    if (!((ch >= '0' && ch <= '9') || ch == '.' || ch == '-' || ch == '+' || ch == 'e' ||
          ch == 'E')) {
      return false;
    }
  }
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(x)) return false;
  *v = x;
  return true;
}

std::string trimBlanks(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> splitTrimmed(const std::string& line) {
  std::vector<std::string> out;
  std::string::size_type start = 0;
  while (true) {
    const auto pos = line.find(',', start);
    out.push_back(trimBlanks(line.substr(start, pos == std::string::npos ? pos : pos - start)));
    if (pos == std::string::npos) return out;
    start = pos + 1;
  }
}

// A field quoted in a message: short, and only printable ASCII, whatever bytes came in.
std::string quoted(const std::string& s) {
  std::string q = "'";
  for (std::size_t i = 0; i < s.size() && i < 32; ++i) {
    const unsigned char ch = static_cast<unsigned char>(s[i]);
    q += (ch >= 0x20 && ch < 0x7f) ? static_cast<char>(ch) : '?';
  }
  if (s.size() > 32) q += "...";
  return q + "'";
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string lineTag(std::size_t line) {
  return "line " + std::to_string(line) + ": ";
}

bool inRange(double v, double lo, double hi) {
  return v >= lo && v <= hi;
}

// Travel time (s) across dz (m) where c goes linearly from ca to cb (m/s): the exact integral of
// dz / c, dz ln(cb/ca) / (cb - ca); log1p keeps it accurate when cb is close to ca.
double segmentTime(double dz, double ca, double cb) {
  const double dc = cb - ca;
  if (std::fabs(dc) <= 1e-12 * std::fabs(ca)) return dz / ca;
  return dz * std::log1p(dc / ca) / dc;
}

// c at z inside segment i (d[i] <= z <= d[i+1]).
double interpolate(const std::vector<double>& d, const std::vector<double>& c, std::size_t i,
                   double z) {
  return c[i] + (c[i + 1] - c[i]) * (z - d[i]) / (d[i + 1] - d[i]);
}

// Segment whose start is the last sample depth <= z (z inside the samples).
std::size_t segmentOf(const std::vector<double>& d, std::size_t n, double z) {
  const auto it = std::upper_bound(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(n), z);
  const std::size_t i = static_cast<std::size_t>(it - d.begin());
  return i == 0 ? 0 : std::min(i - 1, n - 2);
}

struct Columns {
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  std::size_t depth = kNone, speed = kNone, temperature = kNone, salinity = kNone;
  std::size_t count = 0;
};

bool parseHeader(const std::string& line, std::size_t line_no, Columns* cols, std::string* error) {
  const std::vector<std::string> names = splitTrimmed(line);
  cols->count = names.size();
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::size_t* slot = nullptr;
    if (names[i] == "depth_m") slot = &cols->depth;
    if (names[i] == "sound_speed_mps") slot = &cols->speed;
    if (names[i] == "temperature_c") slot = &cols->temperature;
    if (names[i] == "salinity_psu") slot = &cols->salinity;
    if (!slot) continue;  // other columns are the file's business
    if (*slot != Columns::kNone) {
      *error = lineTag(line_no) + "column " + names[i] + " appears twice in the header";
      return false;
    }
    *slot = i;
  }
  std::string missing;
  if (cols->depth == Columns::kNone) {
    missing = "depth_m";
  } else if (cols->speed == Columns::kNone) {
    if (cols->temperature == Columns::kNone && cols->salinity == Columns::kNone) {
      missing = "sound_speed_mps (or temperature_c and salinity_psu)";
    } else if (cols->temperature == Columns::kNone) {
      missing = "temperature_c";
    } else if (cols->salinity == Columns::kNone) {
      missing = "salinity_psu";
    }
  }
  if (!missing.empty()) {
    *error = lineTag(line_no) + "header " + quoted(line) + " lacks column " + missing;
    return false;
  }
  if (cols->speed != Columns::kNone) cols->temperature = cols->salinity = Columns::kNone;
  return true;
}

bool field(const std::vector<std::string>& f, std::size_t i, const char* name, double lo, double hi,
           const char* unit, std::size_t line_no, double* v, std::string* error) {
  if (!parseNumber(f[i], v)) {
    *error = lineTag(line_no) + "column " + name + ": " + quoted(f[i]) + " is not a number";
    return false;
  }
  if (!inRange(*v, lo, hi)) {
    *error = lineTag(line_no) + "column " + name + ": " + num(*v) + " outside [" + num(lo) + ", " +
             num(hi) + "] " + unit;
    return false;
  }
  return true;
}

}  // namespace

double soundSpeedMackenzie(double t_c, double s_psu, double depth_m) {
  const double t = t_c, s = s_psu, d = depth_m;
  return 1448.96 + 4.591 * t - 5.304e-2 * t * t + 2.374e-4 * t * t * t + 1.340 * (s - 35.0) +
         1.630e-2 * d + 1.675e-7 * d * d - 1.025e-2 * t * (s - 35.0) - 7.139e-13 * t * d * d * d;
}

double soundSpeedUnesco(double s_psu, double t68_c, double p_dbar) {
  const double s = s_psu, t = t68_c;
  const double p = p_dbar / 10.0;  // the fit is in bar
  const double sr = std::sqrt(std::fabs(s));
  const double d = 1.727e-3 - 7.9836e-6 * p;
  const double b1 = 7.3637e-5 + 1.7945e-7 * t;
  const double b0 = -1.922e-2 - 4.42e-5 * t;
  const double b = b0 + b1 * p;
  const double a3 = (-3.389e-13 * t + 6.649e-12) * t + 1.100e-10;
  const double a2 = ((7.988e-12 * t - 1.6002e-10) * t + 9.1041e-9) * t - 3.9064e-7;
  const double a1 =
      (((-2.0122e-10 * t + 1.0507e-8) * t - 6.4885e-8) * t - 1.2580e-5) * t + 9.4742e-5;
  const double a0 = (((-3.21e-8 * t + 2.006e-6) * t + 7.164e-5) * t - 1.262e-2) * t + 1.389;
  const double a = ((a3 * p + a2) * p + a1) * p + a0;
  const double c3 = (-2.3643e-12 * t + 3.8504e-10) * t - 9.7729e-9;
  const double c2 =
      (((1.0405e-12 * t - 2.5335e-10) * t + 2.5974e-8) * t - 1.7107e-6) * t + 3.1260e-5;
  const double c1 =
      (((-6.1185e-10 * t + 1.3621e-7) * t - 8.1788e-6) * t + 6.8982e-4) * t + 0.153563;
  const double c0 =
      ((((3.1464e-9 * t - 1.47800e-6) * t + 3.3420e-4) * t - 5.80852e-2) * t + 5.03711) * t +
      1402.388;
  const double c = ((c3 * p + c2) * p + c1) * p + c0;
  return c + (a + b * sr + d * s) * s;
}

double depthToPressureDbar(double depth_m, double lat_deg) {
  const double sl = std::sin(lat_deg * kPi / 180.0);
  const double c1 = (5.92 + 5.25 * sl * sl) * 1e-3;
  const double disc = (1.0 - c1) * (1.0 - c1) - 8.84e-6 * depth_m;
  return ((1.0 - c1) - std::sqrt(std::fmax(disc, 0.0))) / 4.42e-6;
}

double soundSpeedUnescoDepth(double t90_c, double s_psu, double depth_m, double lat_deg) {
  return soundSpeedUnesco(s_psu, 1.00024 * t90_c, depthToPressureDbar(depth_m, lat_deg));
}

bool makeSoundSpeedProfile(const std::vector<double>& depth_m, const std::vector<double>& c_mps,
                           SoundSpeedProfile* out, std::string* error) {
  if (depth_m.size() != c_mps.size()) {
    *error = std::to_string(depth_m.size()) + " depths but " + std::to_string(c_mps.size()) +
             " sound speeds";
    return false;
  }
  if (depth_m.empty()) {
    *error = "empty sound-speed profile";
    return false;
  }
  if (depth_m.size() > kMaxProfileSamples) {
    *error = "more than " + std::to_string(kMaxProfileSamples) + " samples";
    return false;
  }
  for (std::size_t i = 0; i < depth_m.size(); ++i) {
    const std::string tag = "sample " + std::to_string(i) + ": ";
    if (!inRange(depth_m[i], 0.0, kMaxProfileDepthM)) {  // false for NaN too
      *error = tag + "depth " + num(depth_m[i]) + " m outside [0, " + num(kMaxProfileDepthM) + "]";
      return false;
    }
    if (!inRange(c_mps[i], kMinSoundSpeedMps, kMaxSoundSpeedMps)) {
      *error = tag + "sound speed " + num(c_mps[i]) + " m/s outside [" + num(kMinSoundSpeedMps) +
               ", " + num(kMaxSoundSpeedMps) + "]";
      return false;
    }
    if (i > 0 && !(depth_m[i] > depth_m[i - 1])) {
      *error = tag + "depth " + num(depth_m[i]) + " m not greater than sample " +
               std::to_string(i - 1) + "'s " + num(depth_m[i - 1]) + " m";
      return false;
    }
  }
  out->depth_m = depth_m;
  out->sound_speed_mps = c_mps;
  out->source.clear();
  return true;
}

bool parseSoundSpeedProfile(const std::string& csv_text, double lat_deg, SoundSpeedProfile* out,
                            std::string* error) {
  if (!inRange(lat_deg, -90.0, 90.0)) {
    *error = "latitude " + num(lat_deg) + " deg outside [-90, 90]";
    return false;
  }
  Columns cols;
  std::size_t header_line = 0;  // 0: no header yet
  std::size_t prev_line = 0;
  std::vector<double> depth, speed;
  std::size_t line_no = 0;
  std::string::size_type pos = 0;
  while (pos < csv_text.size()) {
    ++line_no;
    auto eol = csv_text.find('\n', pos);
    if (eol == std::string::npos) eol = csv_text.size();
    std::string::size_type len = eol - pos;
    if (len > 0 && csv_text[pos + len - 1] == '\r') --len;  // CRLF
    if (line_no == 1 && csv_text.compare(0, 3, "\xEF\xBB\xBF") == 0 && len >= 3) {
      pos += 3;  // a UTF-8 byte-order mark, as spreadsheets write it
      len -= 3;
    }
    if (len > kMaxProfileLineLength) {
      *error =
          lineTag(line_no) + "longer than " + std::to_string(kMaxProfileLineLength) + " characters";
      return false;
    }
    const std::string line = trimBlanks(csv_text.substr(pos, len));
    pos = eol + 1;
    if (line.empty() || line[0] == '#') continue;

    if (header_line == 0) {
      if (!parseHeader(line, line_no, &cols, error)) return false;
      header_line = line_no;
      continue;
    }
    const std::vector<std::string> f = splitTrimmed(line);
    if (f.size() != cols.count) {
      *error = lineTag(line_no) + std::to_string(f.size()) + " fields, the header (line " +
               std::to_string(header_line) + ") has " + std::to_string(cols.count);
      return false;
    }
    if (depth.size() >= kMaxProfileSamples) {
      *error = lineTag(line_no) + "more than " + std::to_string(kMaxProfileSamples) + " rows";
      return false;
    }
    double z = 0.0, c = 0.0;
    if (!field(f, cols.depth, "depth_m", 0.0, kMaxProfileDepthM, "m", line_no, &z, error)) {
      return false;
    }
    if (!depth.empty() && !(z > depth.back())) {
      *error = lineTag(line_no) + "depth_m " + num(z) + " not greater than " + num(depth.back()) +
               " on line " + std::to_string(prev_line) + " (depths must increase)";
      return false;
    }
    if (cols.speed != Columns::kNone) {
      if (!field(f, cols.speed, "sound_speed_mps", kMinSoundSpeedMps, kMaxSoundSpeedMps, "m/s",
                 line_no, &c, error)) {
        return false;
      }
    } else {
      double t = 0.0, s = 0.0;
      if (!field(f, cols.temperature, "temperature_c", kMinProfileTemperatureC,
                 kMaxProfileTemperatureC, "degC", line_no, &t, error) ||
          !field(f, cols.salinity, "salinity_psu", 0.0, kMaxProfileSalinityPsu, "psu", line_no, &s,
                 error)) {
        return false;
      }
      c = soundSpeedUnescoDepth(t, s, z, lat_deg);
      // Cannot happen within the T, S and depth limits (UNESCO gives ~1390-1770 there); kept so
      // that a profile never holds a speed makeSoundSpeedProfile() would refuse.
      if (!inRange(c, kMinSoundSpeedMps, kMaxSoundSpeedMps)) {
        *error = lineTag(line_no) + "sound speed " + num(c) + " m/s from temperature_c and " +
                 "salinity_psu outside [" + num(kMinSoundSpeedMps) + ", " + num(kMaxSoundSpeedMps) +
                 "]";
        return false;
      }
    }
    depth.push_back(z);
    speed.push_back(c);
    prev_line = line_no;
  }
  if (header_line == 0) {
    *error = "no header line (depth_m,sound_speed_mps or depth_m,temperature_c,salinity_psu)";
    return false;
  }
  if (depth.empty()) {
    *error = lineTag(header_line) + "header but no data rows";
    return false;
  }
  out->depth_m = std::move(depth);
  out->sound_speed_mps = std::move(speed);
  out->source.clear();
  return true;
}

bool loadSoundSpeedProfile(const std::string& path, double lat_deg, SoundSpeedProfile* out,
                           std::string* error) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) {
    *error = path + ": cannot open: " + std::strerror(errno);
    return false;
  }
  std::string text;
  char buf[65536];
  bool too_big = false;
  std::size_t got = 0;
  while ((got = std::fread(buf, 1, sizeof buf, f)) > 0) {
    if (text.size() + got > kMaxFileBytes) {
      too_big = true;  // e.g. a device node: never read without end
      break;
    }
    text.append(buf, got);
  }
  const bool read_error = std::ferror(f) != 0;
  std::fclose(f);
  if (read_error || too_big) {
    *error = path + (too_big ? ": larger than 64 MiB" : ": read error (a directory?)");
    return false;
  }
  SoundSpeedProfile p;
  std::string why;
  if (!parseSoundSpeedProfile(text, lat_deg, &p, &why)) {
    *error = path + ": " + why;
    return false;
  }
  p.source = path;
  *out = std::move(p);
  return true;
}

double soundSpeedAt(const SoundSpeedProfile& p, double depth_m) {
  const auto& d = p.depth_m;
  const auto& c = p.sound_speed_mps;
  const std::size_t n = std::min(d.size(), c.size());
  if (n == 0 || !std::isfinite(depth_m)) return kNaN;
  if (depth_m <= d[0]) return c[0];
  if (depth_m >= d[n - 1]) return c[n - 1];
  return interpolate(d, c, segmentOf(d, n, depth_m), depth_m);
}

double harmonicMeanSoundSpeed(const SoundSpeedProfile& p, double z1_m, double z2_m) {
  const auto& d = p.depth_m;
  const auto& c = p.sound_speed_mps;
  const std::size_t n = std::min(d.size(), c.size());
  if (n == 0 || !std::isfinite(z1_m) || !std::isfinite(z2_m)) return kNaN;
  const double a = std::min(z1_m, z2_m);
  const double b = std::max(z1_m, z2_m);
  const double span = b - a;
  if (span <= 1e-6) return soundSpeedAt(p, z1_m);
  if (!std::isfinite(span)) return kNaN;  // depths a double's range apart

  // travel_s: integral of dz / c over [a, b] (s). c_lo/c_hi: the speeds met on the way, so
  // that rounding cannot carry the mean outside them.
  double travel_s = 0.0;
  double c_lo = std::numeric_limits<double>::infinity();
  double c_hi = -c_lo;
  const auto meet = [&](double v) {
    c_lo = std::min(c_lo, v);
    c_hi = std::max(c_hi, v);
  };
  if (a < d[0]) {  // above the first sample: its speed
    travel_s += (std::min(b, d[0]) - a) / c[0];
    meet(c[0]);
  }
  if (b > d[n - 1]) {  // below the last sample: its speed
    travel_s += (b - std::max(a, d[n - 1])) / c[n - 1];
    meet(c[n - 1]);
  }
  if (n >= 2 && a < d[n - 1] && b > d[0]) {
    for (std::size_t i = a <= d[0] ? 0 : segmentOf(d, n, a); i + 1 < n && d[i] < b; ++i) {
      const double lo = std::max(a, d[i]);
      const double hi = std::min(b, d[i + 1]);
      if (!(hi > lo)) continue;
      const double ca = interpolate(d, c, i, lo);
      const double cb = interpolate(d, c, i, hi);
      meet(ca);
      meet(cb);
      travel_s += segmentTime(hi - lo, ca, cb);
    }
  }
  return std::min(std::max(span / travel_s, c_lo), c_hi);
}

}  // namespace marine_io
