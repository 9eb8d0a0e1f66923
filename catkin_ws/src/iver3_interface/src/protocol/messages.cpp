#include "iver3_interface/protocol/messages.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <utility>

#include "marine_io/civil_time.h"
#include "marine_io/fields.h"
#include "marine_io/nmea.h"

namespace iver3_interface {
namespace protocol {

const char* sentenceTypeName(SentenceType t) {
  switch (t) {
    case SentenceType::kOsi:
      return "OSI";
    case SentenceType::kCompass:
      return "C";
    case SentenceType::kAck:
      return "ACK";
    case SentenceType::kOpi:
      return "OPI";
    case SentenceType::kGprmc:
      return "GPRMC";
    case SentenceType::kOsd:
      return "OSD";
    case SentenceType::kOms:
      return "OMS";
    case SentenceType::kOmp:
      return "OMP";
    case SentenceType::kOjw:
      return "OJW";
    case SentenceType::kOmw:
      return "OMW";
    case SentenceType::kOmstart:
      return "OMSTART";
    case SentenceType::kOmstop:
      return "OMSTOP";
    case SentenceType::kOpos:
      return "OPOS";
    case SentenceType::kUnknown:
      break;
  }
  return "UNKNOWN";
}

namespace {

using marine_io::parseDouble;
using marine_io::parseInt;

// Every serializer returns "$...*hh" without a line end: the link that writes it (marine_io's
// LineLink, the simulator's pty) adds the CR LF the UVC expects, once.
using marine_io::frame;

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof(b), f, v);
  return b;
}

std::string optFmt(const char* f, const std::optional<double>& v) {
  return v ? fmt(f, *v) : std::string();
}

ParseResult fail(SentenceType t, const std::string& why) {
  ParseResult r;  // ok is false
  r.type = t;
  r.error = why;
  return r;
}

ParseResult parsed(SentenceType t, SentenceData data) {
  ParseResult r;
  r.ok = true;
  r.type = t;
  r.data = std::move(data);
  return r;
}

bool parseHexBytes(const std::string& s, uint8_t* out, std::size_t n) {
  std::vector<uint8_t> b;
  if (s.size() != 2 * n || !marine_io::fromHex(s, &b)) return false;
  std::copy(b.begin(), b.end(), out);
  return true;
}

std::string hexBytes(const uint8_t* b, std::size_t n) {
  return marine_io::toHex(b, n);
}

// Parses an optional numeric field: empty is "absent", garbage is an error.
bool optNumber(const std::string& s, std::optional<double>* out) {
  if (s.empty()) {
    out->reset();
    return true;
  }
  auto v = parseDouble(s);
  if (!v) return false;
  *out = v;
  return true;
}

double wrapDeg360(double deg) {
  double d = std::fmod(deg, 360.0);
  if (d < 0) d += 360.0;
  return d;
}

// Clock-wise angle from north in degrees, rounded to tenths and wrapped to [0, 360): rounding
// 359.96 would otherwise print 360.0, which the UVC may refuse as out of range.
std::string headingTenths(double heading_rad) {
  double d = std::round(wrapDeg360(heading_rad * kRadToDeg) * 10.0) / 10.0;
  if (d >= 360.0) d -= 360.0;
  return fmt("%.1f", d);
}

ParseResult parseOsi(const std::vector<std::string>& f, const ProtocolOptions& o) {
  const SentenceType t = SentenceType::kOsi;
  if (f.size() < 16) return fail(t, "osi_too_few_fields");
  Osi m;
  uint8_t b[5];
  if (!parseHexBytes(f[1], b, 5)) return fail(t, "osi_actuators");
  for (int i = 0; i < 4; ++i) m.fins_raw[i] = b[i];
  m.motor_raw = b[4];
  m.mode = f[2];
  if (m.mode.empty()) return fail(t, "osi_mode");
  if (!f[3].empty()) {
    auto wp = parseInt(f[3]);
    if (!wp || *wp < 0 || *wp > 100000) return fail(t, "osi_next_wp");
    m.next_wp = static_cast<int>(*wp);
  }
  auto lat = parseDouble(f[4]);
  auto lon = parseDouble(f[5]);
  if (!lat || std::fabs(*lat) > 90.0) return fail(t, "osi_lat");
  if (!lon || std::fabs(*lon) > 180.0) return fail(t, "osi_lon");
  m.lat_deg = *lat;
  m.lon_deg = *lon;
  auto spd = parseDouble(f[6]);
  if (!spd) return fail(t, "osi_speed");
  m.speed_mps = *spd * kKnotToMps;
  if (!optNumber(f[7], &m.dist_to_wp_m)) return fail(t, "osi_dist_to_wp");
  m.error = f[8];
  std::optional<double> alt;
  if (!optNumber(f[9], &alt)) return fail(t, "osi_altitude");
  if (alt) m.altitude_m = *alt * o.osi_altitude_unit_m;
  if (!f[10].empty()) {
    // One prefix character of unknown meaning precedes the seconds (PeRL skips it).
    const std::string& p = f[10];
    std::optional<double> v = parseDouble(p);
    if (!v && p.size() > 1) v = parseDouble(p.substr(1));
    if (!v) return fail(t, "osi_park_time");
    m.park_time_s = v;
  }
  std::optional<double> magdec;
  if (!optNumber(f[11], &magdec)) return fail(t, "osi_magdec");
  if (magdec) m.magdec_rad = *magdec * kDegToRad;
  m.mission = f[12];
  if (!optNumber(f[13], &m.mission_time)) return fail(t, "osi_mission_time");
  auto hdg = parseDouble(f[14]);
  if (!hdg || std::fabs(*hdg) > 720.0) return fail(t, "osi_heading");
  m.heading_rad = wrapDeg360(*hdg) * kDegToRad;
  auto dep = parseDouble(f[15]);
  if (!dep) return fail(t, "osi_depth");
  m.depth_m = *dep * o.osi_depth_unit_m;
  if (o.remote_helm_version >= 5) {
    if (f.size() > 16) {
      if (!optNumber(f[16], &m.battery_pct)) return fail(t, "osi_battery");
    }
    if (f.size() > 17 && !f[17].empty()) m.srp_active = f[17];
  } else {
    if (f.size() > 16 && !f[16].empty()) m.srp_active = f[16];
  }
  return parsed(t, m);
}

ParseResult parseCompass(const std::string& body, const ProtocolOptions& o) {
  const SentenceType t = SentenceType::kCompass;
  // Letter-keyed numbers: C<h>P<p>R<r>T<t>D<d>, optionally followed by OS5000 extras (M, Mx..).
  std::vector<std::pair<std::string, std::string>> items;
  std::size_t i = 0;
  while (i < body.size()) {
    std::string key;
    while (i < body.size() && std::isalpha(static_cast<unsigned char>(body[i]))) key += body[i++];
    std::string num;
    while (i < body.size() && !std::isalpha(static_cast<unsigned char>(body[i]))) {
      num += body[i++];
    }
    if (key.empty() || num.empty()) return fail(t, "compass_syntax");
    items.emplace_back(key, num);
  }
  static const char* kOrder[] = {"C", "P", "R", "T", "D"};
  double v[5] = {0, 0, 0, 0, 0};
  bool have[5] = {false, false, false, false, false};
  for (std::size_t k = 0; k < items.size(); ++k) {
    auto val = parseDouble(items[k].second);
    if (!val) return fail(t, "compass_number");
    if (k < 5) {
      if (items[k].first != kOrder[k]) return fail(t, "compass_order");
      v[k] = *val;
      have[k] = true;
    }
  }
  if (!have[0] || !have[1] || !have[2]) return fail(t, "compass_too_few_fields");
  if (std::fabs(v[0]) > 720.0 || std::fabs(v[1]) > 180.0 || std::fabs(v[2]) > 180.0) {
    return fail(t, "compass_range");
  }
  Compass m;
  m.heading_rad = wrapDeg360(v[0]) * kDegToRad;
  m.pitch_rad = v[1] * kDegToRad;
  m.roll_rad = v[2] * kDegToRad;
  if (have[3]) m.temp_c = v[3];
  if (have[4]) m.depth_m = v[4] * o.compass_depth_unit_m;
  return parsed(t, m);
}

ParseResult parseAck(const std::vector<std::string>& f) {
  const SentenceType t = SentenceType::kAck;
  if (f.size() < 4) return fail(t, "ack_too_few_fields");
  auto ty = parseInt(f[1]);
  auto st = parseInt(f[2]);
  auto er = parseInt(f[3]);
  if (!ty || *ty < 0 || *ty > 255) return fail(t, "ack_msg_type");
  if (!st || (*st != 0 && *st != 1)) return fail(t, "ack_status");
  if (!er || *er < 0 || *er > 255) return fail(t, "ack_err_num");
  Ack m;
  m.msg_type = static_cast<int>(*ty);
  m.status = static_cast<int>(*st);
  m.err_num = static_cast<int>(*er);
  m.extra.assign(f.begin() + 4, f.end());
  return parsed(t, m);
}

ParseResult parseOpi(const std::vector<std::string>& f) {
  const SentenceType t = SentenceType::kOpi;
  if (f.size() < 9) return fail(t, "opi_too_few_fields");
  double v[6];
  for (int i = 0; i < 6; ++i) {
    auto x = parseDouble(f[i + 1]);
    if (!x) return fail(t, "opi_field_" + std::to_string(i + 1));
    v[i] = *x;
  }
  if (f[7].size() != 1 || (f[7][0] != 'C' && f[7][0] != 'D' && f[7][0] != 'F')) {
    return fail(t, "opi_state");
  }
  auto leak = parseInt(f[8]);
  if (!leak || (*leak != 0 && *leak != 1)) return fail(t, "opi_leak");
  Opi m;
  m.battery_pct = v[0];
  m.capacity_wh = v[1];
  m.power_w = v[2];
  m.voltage_v = v[3];
  m.current_a = v[4];
  m.time_s = v[5] * 60.0;
  m.state = f[7][0];
  m.leak = static_cast<int>(*leak);
  return parsed(t, m);
}

// ddmm.mmmm (or dddmm.mmmm) plus hemisphere -> signed degrees.
bool nmeaAngle(const std::string& v, const std::string& hemi, double max_deg, double* out) {
  auto x = parseDouble(v);
  if (!x || *x < 0) return false;
  const double deg = std::floor(*x / 100.0);
  const double min = *x - deg * 100.0;
  if (min >= 60.0) return false;
  double d = deg + min / 60.0;
  if (d > max_deg) return false;
  if (hemi == "S" || hemi == "W") {
    d = -d;
  } else if (hemi != "N" && hemi != "E") {
    return false;
  }
  *out = d;
  return true;
}

ParseResult parseGprmc(const std::vector<std::string>& f) {
  const SentenceType t = SentenceType::kGprmc;
  // goby needs >= 12 fields (identifier + 11); NMEA 2.3 adds a mode field.
  if (f.size() < 12) return fail(t, "gprmc_too_few_fields");
  Gprmc m;
  if (f[2] == "A") {
    m.valid = true;
  } else if (f[2] != "V") {
    return fail(t, "gprmc_status");
  }
  if (!f[1].empty() && !f[9].empty()) {
    auto hms = parseDouble(f[1]);
    auto dmy = parseInt(f[9]);
    // Range-check before any integer conversion: a long digit run must not overflow an int.
    if (!hms || !dmy || f[9].size() != 6 || *hms < 0 || *hms >= 240000.0) {
      return fail(t, "gprmc_time");
    }
    const int hh = static_cast<int>(*hms / 10000.0);
    const int mm = static_cast<int>(std::fmod(*hms, 10000.0) / 100.0);
    const double ss = std::fmod(*hms, 100.0);
    const int day = static_cast<int>(*dmy / 10000);
    const int mon = static_cast<int>((*dmy / 100) % 100);
    const int yy = static_cast<int>(*dmy % 100);
    if (hh > 23 || mm > 59 || ss >= 61.0 || day < 1 || day > 31 || mon < 1 || mon > 12) {
      return fail(t, "gprmc_time");
    }
    // Two-digit year: RMC has no century; 80-99 -> 19xx keeps old logs sane.
    const int year = yy >= 80 ? 1900 + yy : 2000 + yy;
    m.utc_s = static_cast<double>(marine_io::daysFromCivil(year, mon, day)) * 86400.0 +
              hh * 3600.0 + mm * 60.0 + ss;
  }
  if (!f[3].empty() || !f[5].empty()) {
    double lat, lon;
    if (!nmeaAngle(f[3], f[4], 90.0, &lat)) return fail(t, "gprmc_lat");
    if (!nmeaAngle(f[5], f[6], 180.0, &lon)) return fail(t, "gprmc_lon");
    m.lat_deg = lat;
    m.lon_deg = lon;
  }
  std::optional<double> sog, trk, var;
  if (!optNumber(f[7], &sog)) return fail(t, "gprmc_speed");
  if (!optNumber(f[8], &trk)) return fail(t, "gprmc_track");
  if (!optNumber(f[10], &var)) return fail(t, "gprmc_magvar");
  if (sog) m.speed_mps = *sog * kKnotToMps;
  if (trk) m.track_rad = wrapDeg360(*trk) * kDegToRad;
  if (var) m.magvar_rad = (f[11] == "W" ? -*var : *var) * kDegToRad;
  if (!m.valid) {
    m.lat_deg.reset();
    m.lon_deg.reset();
  }
  return parsed(t, m);
}

ParseResult parseOsd(const std::vector<std::string>& f) {
  OsdRequest m{false, false, false, false, false, false};
  for (std::size_t i = 1; i < f.size(); ++i) {
    const std::string& s = f[i];
    if (s.empty()) continue;
    if (s == "G") {
      m.gps = true;
    } else if (s == "C") {
      m.compass = true;
    } else if (s == "S") {
      m.state = true;
    } else if (s == "P") {
      m.power = true;
    } else if (s == "Y") {
      m.ysi = true;
    } else if (s == "D") {
      m.dvl = true;
    } else {
      return fail(SentenceType::kOsd, "osd_item");
    }
  }
  return parsed(SentenceType::kOsd, m);
}

ParseResult parseOms(const std::vector<std::string>& f, const ProtocolOptions& o) {
  const SentenceType t = SentenceType::kOms;
  if (f.size() < 6) return fail(t, "oms_too_few_fields");
  auto h = parseDouble(f[1]);
  auto d = parseDouble(f[2]);
  auto p = parseDouble(f[3]);
  auto s = parseDouble(f[4]);
  auto to = parseInt(f[5]);
  if (!h || *h < 0 || *h >= 360.0) return fail(t, "oms_heading");
  if (!d) return fail(t, "oms_depth");
  if (!p || *p < 0 || *p > 90.0) return fail(t, "oms_pitch");
  if (!s || *s < 0) return fail(t, "oms_speed");
  if (!to || *to < 0 || *to > 120) return fail(t, "oms_timeout");
  OmsCommand m;
  m.heading_rad = *h * kDegToRad;
  m.depth_m = *d * o.omsDepthUnitM();
  m.max_pitch_rad = *p * kDegToRad;
  m.speed_mps = *s * kKnotToMps;
  m.timeout_s = static_cast<int>(*to);
  return parsed(t, m);
}

ParseResult parseOmp(const std::vector<std::string>& f) {
  const SentenceType t = SentenceType::kOmp;
  if (f.size() < 4) return fail(t, "omp_too_few_fields");
  uint8_t b[5];
  if (!parseHexBytes(f[1], b, 5)) return fail(t, "omp_actuators");
  auto to = parseInt(f[3]);
  if (!to || *to < 0 || *to > 120) return fail(t, "omp_timeout");
  OmpCommand m;
  for (int i = 0; i < 4; ++i) m.fins_raw[i] = b[i];
  m.motor_raw = b[4];
  m.field2 = f[2];
  m.timeout_s = static_cast<int>(*to);
  return parsed(t, m);
}

ParseResult parseOjw(const std::vector<std::string>& f) {
  const SentenceType t = SentenceType::kOjw;
  if (f.size() < 2) return fail(t, "ojw_too_few_fields");
  auto w = parseInt(f[1]);
  if (!w || *w < 0 || *w > 999) return fail(t, "ojw_waypoint");
  return parsed(t, OjwCommand{static_cast<int>(*w)});
}

ParseResult parseOmw(const std::vector<std::string>& f, const ProtocolOptions& o) {
  const SentenceType t = SentenceType::kOmw;
  OmwCommand m;
  if (f.size() == 2 && f[1] == "STOP") {
    m.stop = true;
    return parsed(t, m);
  }
  std::size_t k = 1;
  if (f.size() > 1 && f[1] == "CLEAR") {
    m.clear = true;
    k = 2;
  }
  if (f.size() < k + 8) return fail(t, "omw_too_few_fields");
  auto lat = parseDouble(f[k]);
  auto lon = parseDouble(f[k + 1]);
  auto d1 = parseDouble(f[k + 2]);
  std::optional<double> d2;
  auto ang = parseDouble(f[k + 4]);
  auto spd = parseDouble(f[k + 5]);
  std::optional<double> park;
  if (!lat || std::fabs(*lat) > 90.0) return fail(t, "omw_lat");
  if (!lon || std::fabs(*lon) > 180.0) return fail(t, "omw_lon");
  if (!d1) return fail(t, "omw_depth1");
  if (!optNumber(f[k + 3], &d2)) return fail(t, "omw_depth2");
  if (!ang || *ang < 0 || *ang > 90.0) return fail(t, "omw_pitch");
  if (!spd || *spd < 0) return fail(t, "omw_speed");
  if (!optNumber(f[k + 6], &park)) return fail(t, "omw_park");
  m.lat_deg = *lat;
  m.lon_deg = *lon;
  m.depth1_m = *d1 * o.omwDepthUnitM();
  if (d2) m.depth2_m = *d2 * o.omwDepthUnitM();
  m.max_pitch_rad = *ang * kDegToRad;
  m.speed_mps = *spd * kKnotToMps;
  m.park_time_s = park ? *park : 0.0;
  m.sensors = f[k + 7];
  return parsed(t, m);
}

ParseResult parseOmstart(const std::vector<std::string>& f) {
  const SentenceType t = SentenceType::kOmstart;
  if (f.size() < 6) return fail(t, "omstart_too_few_fields");
  long v[4];
  for (int i = 0; i < 4; ++i) {
    auto x = parseInt(f[i + 1]);
    if (!x || *x < 0 || *x > 1) return fail(t, "omstart_flag_" + std::to_string(i + 1));
    v[i] = *x;
  }
  OmstartCommand m;
  m.ignore_gps = v[0] != 0;
  m.ignore_sounder = v[1] != 0;
  m.ignore_pressure_cal = v[2] != 0;
  m.mission_type = static_cast<int>(v[3]);
  m.mission_name = f[5];
  if (f.size() > 6) m.srp_name = f[6];
  return parsed(t, m);
}

ParseResult parseOmstop(const std::vector<std::string>& f) {
  const SentenceType t = SentenceType::kOmstop;
  OmstopCommand m;
  if (f.size() > 1 && !f[1].empty()) {
    auto x = parseInt(f[1]);
    if (!x) return fail(t, "omstop_flag");
    m.flag = static_cast<int>(*x);
  }
  return parsed(t, m);
}

ParseResult parseOpos(const std::vector<std::string>& f) {
  const SentenceType t = SentenceType::kOpos;
  if (f.size() < 4) return fail(t, "opos_too_few_fields");
  auto lat = parseDouble(f[1]);
  auto lon = parseDouble(f[2]);
  auto spd = parseDouble(f[3]);
  if (!lat || std::fabs(*lat) > 90.0) return fail(t, "opos_lat");
  if (!lon || std::fabs(*lon) > 180.0) return fail(t, "opos_lon");
  if (!spd || *spd < 0) return fail(t, "opos_speed");
  OposCommand m;
  m.lat_deg = *lat;
  m.lon_deg = *lon;
  m.speed_mps = *spd * kKnotToMps;
  if (f.size() > 4 && !optNumber(f[4], &m.conductivity)) return fail(t, "opos_conductivity");
  if (f.size() > 5 && !optNumber(f[5], &m.temperature_c)) return fail(t, "opos_temperature");
  return parsed(t, m);
}

}  // namespace

ParseResult parseBody(const std::string& body, const ProtocolOptions& o) {
  if (body.empty()) return fail(SentenceType::kUnknown, "empty");
  // The compass relay has no commas: 'C' directly followed by a number.
  if (body[0] == 'C' && body.size() > 1 && body.find(',') == std::string::npos &&
      (std::isdigit(static_cast<unsigned char>(body[1])) || body[1] == '-' || body[1] == '+' ||
       body[1] == '.')) {
    return parseCompass(body, o);
  }
  const auto f = marine_io::splitFields(body);
  const std::string& id = f[0];
  if (id == "OSI") return parseOsi(f, o);
  if (id == "ACK") return parseAck(f);
  if (id == "OPI") return parseOpi(f);
  if (id == "GPRMC") return parseGprmc(f);
  if (id == "OSD") return parseOsd(f);
  if (id == "OMS") return parseOms(f, o);
  if (id == "OMP") return parseOmp(f);
  if (id == "OJW") return parseOjw(f);
  if (id == "OMW") return parseOmw(f, o);
  if (id == "OMSTART") return parseOmstart(f);
  if (id == "OMSTOP") return parseOmstop(f);
  if (id == "OPOS") return parseOpos(f);
  return fail(SentenceType::kUnknown, "unknown_sentence");
}

ParseResult parseLine(const std::string& line, const ProtocolOptions& o) {
  const marine_io::Unframed u = marine_io::unframe(line, o.require_checksum);
  if (u.error != marine_io::FrameError::kOk) {
    return fail(SentenceType::kUnknown, marine_io::frameErrorName(u.error));
  }
  ParseResult r = parseBody(u.body, o);
  r.had_checksum = u.had_checksum;
  return r;
}

// ---------------------------------------------------------------------------------------------
// Serializers

std::string serialize(const Osi& m, const ProtocolOptions& o) {
  uint8_t b[5] = {m.fins_raw[0], m.fins_raw[1], m.fins_raw[2], m.fins_raw[3], m.motor_raw};
  std::string s = "OSI," + hexBytes(b, 5) + "," + m.mode + "," + std::to_string(m.next_wp) + ",";
  s += fmt("%.6f", m.lat_deg) + "," + fmt("%.6f", m.lon_deg) + ",";
  s += fmt("%.2f", m.speed_mps / kKnotToMps) + "," + optFmt("%.1f", m.dist_to_wp_m) + ",";
  s += m.error + ",";
  s += (m.altitude_m ? fmt("%.1f", *m.altitude_m / o.osi_altitude_unit_m) : std::string()) + ",";
  s += (m.park_time_s ? "P" + fmt("%.0f", *m.park_time_s) : std::string()) + ",";
  s += (m.magdec_rad ? fmt("%.1f", *m.magdec_rad * kRadToDeg) : std::string()) + ",";
  s += m.mission + "," + optFmt("%.0f", m.mission_time) + ",";
  s += fmt("%.1f", wrapDeg360(m.heading_rad * kRadToDeg)) + ",";
  s += fmt("%.2f", m.depth_m / o.osi_depth_unit_m);
  if (o.remote_helm_version >= 5) {
    s += "," + optFmt("%.0f", m.battery_pct) + "," + m.srp_active.value_or("0");
  } else {
    s += "," + m.srp_active.value_or("0");
  }
  return frame(s);
}

std::string serialize(const Compass& m, const ProtocolOptions& o) {
  std::string s = "C" + fmt("%.1f", wrapDeg360(m.heading_rad * kRadToDeg));
  s += "P" + fmt("%.2f", m.pitch_rad * kRadToDeg) + "R" + fmt("%.2f", m.roll_rad * kRadToDeg);
  if (m.temp_c) s += "T" + fmt("%.1f", *m.temp_c);
  if (m.depth_m) s += "D" + fmt("%.2f", *m.depth_m / o.compass_depth_unit_m);
  return frame(s);
}

std::string serialize(const Ack& m, const ProtocolOptions&) {
  std::string s = "ACK," + std::to_string(m.msg_type) + "," + std::to_string(m.status) + "," +
                  std::to_string(m.err_num);
  for (const auto& e : m.extra) s += "," + e;
  return frame(s);
}

std::string serialize(const Opi& m, const ProtocolOptions&) {
  std::string s = "OPI," + fmt("%.1f", m.battery_pct) + "," + fmt("%.1f", m.capacity_wh) + "," +
                  fmt("%.1f", m.power_w) + "," + fmt("%.2f", m.voltage_v) + "," +
                  fmt("%.2f", m.current_a) + "," + fmt("%.0f", m.time_s / 60.0) + "," +
                  std::string(1, m.state) + "," + std::to_string(m.leak);
  return frame(s);
}

namespace {
std::string nmeaLatLon(double deg, bool is_lat) {
  const double a = std::fabs(deg);
  double d = std::floor(a);
  double min = (a - d) * 60.0;
  if (std::round(min * 10000.0) >= 600000.0) {  // 59.99999 rounds to 60.0000
    d += 1.0;
    min = 0.0;
  }
  char b[32];
  if (is_lat) {
    std::snprintf(b, sizeof(b), "%02d%07.4f,%c", static_cast<int>(d), min, deg < 0 ? 'S' : 'N');
  } else {
    std::snprintf(b, sizeof(b), "%03d%07.4f,%c", static_cast<int>(d), min, deg < 0 ? 'W' : 'E');
  }
  return b;
}
}  // namespace

std::string serialize(const Gprmc& m, const ProtocolOptions&) {
  std::string tm = ",", date;
  if (m.utc_s) {
    const double t = *m.utc_s;
    const long days = static_cast<long>(std::floor(t / 86400.0));
    const double sod = t - static_cast<double>(days) * 86400.0;
    // civil_from_days (Howard Hinnant's algorithm, public domain description).
    long z = days + 719468;
    const long era = (z >= 0 ? z : z - 146096) / 146097;
    const long doe = z - era * 146097;
    const long yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
    long y = yoe + era * 400;
    const long doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    const long mp = (5 * doy + 2) / 153;
    const long d = doy - (153 * mp + 2) / 5 + 1;
    const long mo = mp < 10 ? mp + 3 : mp - 9;
    if (mo <= 2) ++y;
    char b[64];
    const int hh = static_cast<int>(sod / 3600.0);
    const int mm = static_cast<int>((sod - hh * 3600.0) / 60.0);
    const double ss = sod - hh * 3600.0 - mm * 60.0;
    std::snprintf(b, sizeof(b), "%02d%02d%05.2f,", hh, mm, ss);
    tm = b;
    std::snprintf(b, sizeof(b), "%02d%02d%02d", static_cast<int>(d), static_cast<int>(mo),
                  static_cast<int>(y % 100));
    date = b;
  }
  std::string s = "GPRMC," + tm + (m.valid ? "A," : "V,");
  if (m.lat_deg && m.lon_deg) {
    s += nmeaLatLon(*m.lat_deg, true) + "," + nmeaLatLon(*m.lon_deg, false) + ",";
  } else {
    s += ",,,,";
  }
  s += (m.speed_mps ? fmt("%.1f", *m.speed_mps / kKnotToMps) : std::string()) + ",";
  s += (m.track_rad ? fmt("%.1f", wrapDeg360(*m.track_rad * kRadToDeg)) : std::string()) + ",";
  s += date + ",";
  if (m.magvar_rad) {
    s += fmt("%.1f", std::fabs(*m.magvar_rad * kRadToDeg)) + (*m.magvar_rad < 0 ? ",W" : ",E");
  } else {
    s += ",";
  }
  return frame(s);
}

std::string serialize(const OsdRequest& m, const ProtocolOptions&) {
  // Eight slots as goby sends them; slots 7-8 (CTD, INS) stay empty because their letters are
  // unknown.
  std::string s = "OSD,";
  s += std::string(m.gps ? "G" : "") + "," + (m.compass ? "C" : "") + "," + (m.state ? "S" : "") +
       "," + (m.power ? "P" : "") + "," + (m.ysi ? "Y" : "") + "," + (m.dvl ? "D" : "") + ",,";
  return frame(s);
}

std::string serialize(const OmsCommand& m, const ProtocolOptions& o) {
  std::string s = "OMS," + headingTenths(m.heading_rad) + "," +
                  fmt("%.1f", m.depth_m / o.omsDepthUnitM()) + "," +
                  fmt("%.1f", m.max_pitch_rad * kRadToDeg) + "," +
                  fmt("%.1f", m.speed_mps / kKnotToMps) + "," + std::to_string(m.timeout_s);
  return frame(s);
}

std::string serialize(const OmpCommand& m, const ProtocolOptions&) {
  uint8_t b[5] = {m.fins_raw[0], m.fins_raw[1], m.fins_raw[2], m.fins_raw[3], m.motor_raw};
  return frame("OMP," + hexBytes(b, 5) + "," + m.field2 + "," + std::to_string(m.timeout_s));
}

std::string serialize(const OjwCommand& m, const ProtocolOptions&) {
  return frame("OJW," + std::to_string(m.waypoint));
}

std::string serialize(const OmwCommand& m, const ProtocolOptions& o) {
  if (m.stop) return frame("OMW,STOP");
  const double u = o.omwDepthUnitM();
  std::string s = std::string("OMW,") + (m.clear ? "CLEAR," : "");
  s += fmt("%.6f", m.lat_deg) + "," + fmt("%.6f", m.lon_deg) + "," + fmt("%.1f", m.depth1_m / u) +
       "," + (m.depth2_m ? fmt("%.1f", *m.depth2_m / u) : std::string()) + "," +
       fmt("%.1f", m.max_pitch_rad * kRadToDeg) + "," + fmt("%.1f", m.speed_mps / kKnotToMps) +
       "," + fmt("%.0f", m.park_time_s) + "," + m.sensors;
  return frame(s);
}

std::string serialize(const OmstartCommand& m, const ProtocolOptions&) {
  std::string s = "OMSTART," + std::to_string(m.ignore_gps ? 1 : 0) + "," +
                  std::to_string(m.ignore_sounder ? 1 : 0) + "," +
                  std::to_string(m.ignore_pressure_cal ? 1 : 0) + "," +
                  std::to_string(m.mission_type) + "," + m.mission_name + "," + m.srp_name;
  return frame(s);
}

std::string serialize(const OmstopCommand& m, const ProtocolOptions&) {
  return frame("OMSTOP," + std::to_string(m.flag));
}

std::string serialize(const OposCommand& m, const ProtocolOptions&) {
  std::string s = "OPOS," + fmt("%.6f", m.lat_deg) + "," + fmt("%.6f", m.lon_deg) + "," +
                  fmt("%.1f", m.speed_mps / kKnotToMps) + "," + optFmt("%.3f", m.conductivity) +
                  "," + optFmt("%.2f", m.temperature_c);
  return frame(s);
}

int ackTypeOf(SentenceType t) {
  switch (t) {
    case SentenceType::kOmstop:
      return 1;
    case SentenceType::kOmstart:
      return 3;
    case SentenceType::kOpos:
      return 6;
    case SentenceType::kOjw:
      return 7;
    case SentenceType::kOsd:
      return 8;
    case SentenceType::kOms:
      return 9;
    case SentenceType::kOmp:
      return 10;
    case SentenceType::kOmw:
      return 16;
    default:
      return 0;
  }
}

const char* ackTypeName(int t) {
  static const char* kNames[] = {"unknown", "OMSTOP", "OMLOAD", "OMSTART", "OLOGD",
                                 "OLOGL",   "OPOS",   "OJW",    "OSD",     "OMS",
                                 "OMP",     "OPK",    "ORWSET", "SRP",     "sensor malfunction",
                                 "ODVL",    "OMW",    "OFILE"};
  if (t < 1 || t > 17) return "unknown";
  return kNames[t];
}

const char* ackErrorName(int e) {
  switch (e) {
    case 0:
      return "no error";
    case 1:
      return "OMSTART: file not found";
    case 2:
      return "OMSTART: directory not found";
    case 3:
      return "OMSTART: error loading mission";
    case 13:
      return "mandatory COM config (UVC)";
    case 14:
      return "compass data too old";
    case 15:
      return "GPS data too old";
    case 16:
      return "sounder data too old";
    case 17:
      return "error starting mission";
    case 18:
      return "OPOS: bad values";
    case 19:
      return "OJW: bad values";
    case 20:
      return "OMS: bad values";
    case 21:
      return "OMP: bad values";
    case 22:
      return "OPK: bad values";
    case 23:
      return "ORWSET: bad values";
    case 24:
      return "OLOGL: bad values";
    case 25:
      return "OLOGD: bad values";
    case 26:
      return "safety rule engaged, command not processed";
    case 27:
      return "OSD: bad values";
    case 28:
      return "OMSTOP: bad values";
    case 29:
      return "OMLOAD: bad values";
    case 30:
      return "OMSTART: bad values";
    case 31:
      return "OMSTART: SRP file missing/bad";
    case 32:
      return "pressure sensor malfunction";
    case 33:
      return "camera malfunction";
    case 34:
      return "compass parameter incorrect";
    case 35:
      return "ODVL: bad values";
    case 36:
      return "OMW: bad values";
    case 39:
      return "OPK: not enough power";
    case 40:
      return "OPK: distance > 10 mi";
    case 41:
      return "OFILE: bad values";
    case 42:
      return "OFILE: no files in group";
    case 43:
      return "sonar control cannot talk to sonar";
    case 44:
      return "safety tow-float COM config";
    case 45:
      return "Iver2 must be running";
    default:
      break;
  }
  if (e >= 4 && e <= 12) return "sonar/video control COM or INI configuration";
  if (e == 37 || e == 38) return "DeltaT COM config";
  if (e >= 46 && e <= 50) return "multibeam control config/communication";
  if (e >= 51 && e <= 53) return "wrong side-scan/multibeam/camera type";
  return "unknown error";
}

const char* safetyErrorName(const std::string& c) {
  static const std::pair<const char*, const char*> kCodes[] = {
      {"N", "no error"},
      {"Sop", "over pitch"},
      {"Stl", "exceeded time limit"},
      {"Sle", "leak"},
      {"Sfp", "no forward progress"},
      {"Sed", "exceeded max depth"},
      {"Sup", "no upward progress"},
      {"Srp", "safety return path engaged"},
      {"Snd", "depth from surface has not changed"},
      {"Snc", "compass stopped"},
      {"Spw", "below minimum required power"},
      {"Sti", "stop and transmit Iridium"},
      {"E", "battery below 10 %"},
      {"Stf", "safety tow-float engaged"},
  };
  for (const auto& k : kCodes) {
    if (c == k.first) return k.second;
  }
  return "unknown";
}

}  // namespace protocol
}  // namespace iver3_interface
