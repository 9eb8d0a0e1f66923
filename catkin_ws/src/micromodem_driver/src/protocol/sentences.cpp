#include "micromodem_driver/protocol/sentences.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "marine_io/fields.h"
#include "micromodem_driver/protocol/time_util.h"

namespace micromodem_driver {
namespace protocol {

int frameBytesForRate(int rate) {
  static const int kBytes[] = {32, 64, 64, 256, 256, 256, 32};
  return (rate >= 0 && rate <= 6) ? kBytes[rate] : 0;
}

namespace {

// Thrown inside this file only; parseSentence() turns it into a SentenceError and a detail.
struct ParseFailure : std::runtime_error {
  ParseFailure(SentenceError r, const std::string& m) : std::runtime_error(m), reason(r) {}
  SentenceError reason;
};

constexpr int kMaxId = 127;  // modem ids are 7-bit on the wire; goby uses 0-31

// Reads fields by 1-based NMEA position; any problem throws ParseFailure with the field named.
class FieldReader {
 public:
  explicit FieldReader(const NmeaSentence& s) : s_(s) {}

  std::size_t count() const { return s_.fields.size(); }

  void requireCount(std::size_t lo, std::size_t hi) const {
    if (count() < lo || count() > hi) {
      char buf[96];
      if (lo == hi) {
        std::snprintf(buf, sizeof(buf), "wrong field count: %zu, expected %zu", count(), lo);
      } else {
        std::snprintf(buf, sizeof(buf), "wrong field count: %zu, expected %zu-%zu", count(), lo,
                      hi);
      }
      throw ParseFailure(SentenceError::kFieldCount, buf);
    }
  }

  const std::string& str(std::size_t i) const {
    if (i < 1 || i > count())
      throw ParseFailure(SentenceError::kMissingField, "missing field " + std::to_string(i));
    return s_.fields[i - 1];
  }

  bool empty(std::size_t i) const { return i > count() || str(i).empty(); }

  long integer(std::size_t i, long lo, long hi, const char* name) const {
    return number(i, lo, hi, name, marine_io::parseInt, SentenceError::kBadInteger, "integer");
  }

  int id(std::size_t i, const char* name) const {
    return static_cast<int>(integer(i, 0, kMaxId, name));
  }

  /// integer() of a field that fits an int by its range.
  int small(std::size_t i, int lo, int hi, const char* name) const {
    return static_cast<int>(integer(i, lo, hi, name));
  }

  /// The src, dest pair that every addressed sentence carries at fields i, i + 1.
  template <typename T>
  void route(std::size_t i, T* t) const {
    t->src = id(i, "src");
    t->dest = id(i + 1, "dest");
  }

  /// An ISO 8601 time (the MM2 clock sentences), UTC epoch (s).
  double isoTime(std::size_t i) const {
    double t = 0.0;
    if (!parseIso8601(str(i), &t)) {
      throw ParseFailure(SentenceError::kBadTime, "bad ISO time: '" + str(i) + "'");
    }
    return t;
  }

  /// An hhmmss time of day that the modem may leave empty. @return whether it was given.
  bool optionalTimeOfDay(std::size_t i, double* sod) const {
    if (str(i).empty()) return false;
    *sod = hhmmss(i, "time");
    return true;
  }

  double real(std::size_t i, double lo, double hi, const char* name) const {
    return number(i, lo, hi, name, marine_io::parseDouble, SentenceError::kBadNumber, "number");
  }

  double hhmmss(std::size_t i, const char* name) const {
    double sod = 0.0;
    if (!parseHhmmss(str(i), &sod)) {
      throw ParseFailure(SentenceError::kBadTime,
                         std::string("bad time in ") + name + ": '" + str(i) + "'");
    }
    return sod;
  }

  std::vector<uint8_t> hex(std::size_t i, const char* name) const {
    std::vector<uint8_t> out;
    if (!fromHex(str(i), &out))
      throw ParseFailure(SentenceError::kBadHex, std::string("bad hex in ") + name);
    return out;
  }

 private:
  /// Field @p i parsed by @p parse, refused as empty, as @p bad ("bad <what> in <name>") or
  /// as out of [lo, hi].
  template <typename T, typename Parse>
  T number(std::size_t i, T lo, T hi, const char* name, Parse parse, SentenceError bad,
           const char* what) const {
    const std::string& f = str(i);
    if (f.empty()) {
      throw ParseFailure(SentenceError::kEmptyField, std::string("empty field ") + name);
    }
    const auto parsed = parse(f);
    if (!parsed) {
      throw ParseFailure(bad, std::string("bad ") + what + " in " + name + ": '" + f + "'");
    }
    const T v = *parsed;
    if (v < lo || v > hi) {
      throw ParseFailure(SentenceError::kOutOfRange,
                         std::string("out of range ") + name + ": " + f);
    }
    return v;
  }

  const NmeaSentence& s_;
};

constexpr long kBig = 1000000000L;

std::string i2s(long v) {
  return std::to_string(v);
}

std::string f2s(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

Cst parseCst(const FieldReader& r) {
  Cst c;
  if (r.count() < 1) throw ParseFailure(SentenceError::kFieldCount, "wrong field count: 0");
  const long first = r.integer(1, 0, 99, "version/mode");
  // v0/3/4 start with the receive mode (0-2); v6+ with the version (protocols.md B.4).
  const std::size_t o = first >= 6 ? 1 : 0;
  if (o == 1) {
    c.version_number = static_cast<int>(first);
    r.requireCount(c.version_number >= 8 ? 34 : 30, 64);
  } else {
    if (r.count() != 26 && r.count() != 27 && r.count() != 29) {
      throw ParseFailure(
          SentenceError::kFieldCount,
          "wrong field count: " + std::to_string(r.count()) + ", expected 26, 27 or 29 (v0/3/4)");
    }
    c.version_number = r.count() == 26 ? 0 : (r.count() == 27 ? 3 : 4);
  }
  c.mode = r.small(1 + o, 0, 2, "mode");
  if (o == 1) {
    if (!parseCompactDateTime(r.str(3), &c.toa)) {
      throw ParseFailure(SentenceError::kBadTime, "bad toa: '" + r.str(3) + "'");
    }
    c.toa_has_date = true;
  } else {
    c.toa = r.hhmmss(2, "toa");
    c.toa_has_date = false;
  }
  c.toa_mode = r.small(3 + o, 0, 31, "toa_mode");
  // A packet timeout carries no detection, so the remaining fields may legitimately be junk.
  if (c.mode == 2) return c;
  auto I = [&](std::size_t f, long lo, long hi, const char* n) {
    return r.small(f + o, lo, hi, n);
  };
  auto D = [&](std::size_t f, double lo, double hi, const char* n) {
    return r.real(f + o, lo, hi, n);
  };
  c.mfd_peak = I(4, -kBig, kBig, "mfd_peak");
  c.mfd_pow = I(5, -1000, 1000, "mfd_pow");
  c.mfd_ratio = I(6, -kBig, kBig, "mfd_ratio");
  c.mfd_spl = I(7, -1000, 1000, "mfd_spl");
  c.agn = I(8, 0, 100000, "agn");
  c.shift_ain = I(9, -kBig, kBig, "shift_ain");
  c.shift_ainp = I(10, -kBig, kBig, "shift_ainp");
  c.shift_mfd = I(11, -kBig, kBig, "shift_mfd");
  c.shift_p2b = I(12, -kBig, kBig, "shift_p2b");
  c.rate_num = I(13, -1, 15, "rate_num");
  c.src = r.small(14 + o, 0, kMaxId, "src");
  c.dest = r.small(15 + o, 0, kMaxId, "dest");
  c.psk_error = I(16, 0, 15, "psk_error");
  c.packet_type = I(17, -1, 15, "packet_type");
  c.num_frames = I(18, 0, 64, "num_frames");
  c.bad_frames_num = I(19, 0, 64, "bad_frames_num");
  c.snr_rss = I(20, -1000, 1000, "snr_rss");
  c.snr_in = D(21, -1000, 1000, "snr_in");
  c.snr_out = D(22, -1000, 1000, "snr_out");
  c.snr_sym = D(23, -1000, 1000, "snr_sym");
  c.mse = D(24, -1000, 1000, "mse");
  c.dqf = I(25, -kBig, kBig, "dqf");
  if (r.empty(26 + o)) {
    c.dop_valid = false;
  } else {
    // Physical relative speeds of these vehicles stay far below 50 m/s; beyond that it is junk.
    c.dop = D(26, -50.0, 50.0, "dop");
    c.dop_valid = true;
  }
  if (c.version_number >= 3) c.noise = I(27, -kBig, kBig, "noise");
  if (c.version_number >= 4) {
    c.carrier = I(28, 0, 10000000, "carrier");
    c.bandwidth = I(29, 0, 10000000, "bandwidth");
  }
  if (c.version_number >= 8) {
    c.sequence_number = r.small(31, -1, kBig, "sequence_number");
    c.data_rate = r.small(32, -1, 15, "data_rate");
    c.num_data_frames = r.small(33, -1, 64, "num_data_frames");
    c.num_bad_data_frames = r.small(34, -1, 64, "num_bad_data_frames");
  }
  return c;
}

std::string serializeCst(const Cst& c) {
  std::vector<std::string> f;
  const bool v6 = c.version_number >= 6;
  if (v6) f.push_back(i2s(c.version_number));
  f.push_back(i2s(c.mode));
  f.push_back(v6 ? formatCompactDateTime(c.toa) : formatHhmmss(c.toa, 4));
  f.push_back(i2s(c.toa_mode));
  for (int v : {c.mfd_peak, c.mfd_pow, c.mfd_ratio, c.mfd_spl, c.agn, c.shift_ain, c.shift_ainp,
                c.shift_mfd, c.shift_p2b, c.rate_num, c.src, c.dest, c.psk_error, c.packet_type,
                c.num_frames, c.bad_frames_num, c.snr_rss}) {
    f.push_back(i2s(v));
  }
  f.push_back(f2s(c.snr_in, 1));
  f.push_back(f2s(c.snr_out, 1));
  f.push_back(f2s(c.snr_sym, 1));
  f.push_back(f2s(c.mse, 1));
  f.push_back(i2s(c.dqf));
  f.push_back(c.dop_valid ? f2s(c.dop, 1) : "");
  if (c.version_number >= 3) f.push_back(i2s(c.noise));
  if (c.version_number >= 4) {
    f.push_back(i2s(c.carrier));
    f.push_back(i2s(c.bandwidth));
  }
  if (c.version_number >= 8) {
    for (int v : {c.sequence_number, c.data_rate, c.num_data_frames, c.num_bad_data_frames}) {
      f.push_back(i2s(v));
    }
  }
  return buildNmea("CACST", f);
}

Xst parseXst(const FieldReader& r) {
  Xst x;
  if (r.count() < 1) throw ParseFailure(SentenceError::kFieldCount, "wrong field count: 0");
  // v0 starts with the date (YYYYMMDD > 19700000); v6+ with a small version number.
  const long first = r.integer(1, 0, 99999999, "version/date");
  const std::size_t o = first > 19700000 ? 0 : 1;
  if (o == 1) {
    if (first < 6) {
      throw ParseFailure(SentenceError::kUnsupportedVersion,
                         "unsupported CAXST version " + std::to_string(first));
    }
    x.version_number = static_cast<int>(first);
    r.requireCount(x.version_number >= 7 ? 17 : 16, 64);
  } else {
    r.requireCount(15, 15);
    x.version_number = 0;
  }
  double midnight = 0.0;
  if (!parseYyyymmdd(r.str(1 + o), &midnight))
    throw ParseFailure(SentenceError::kBadTime, "bad date: '" + r.str(1 + o) + "'");
  x.time = midnight + r.hhmmss(2 + o, "time");
  auto I = [&](std::size_t f, long lo, long hi, const char* n) {
    return r.small(f + o, lo, hi, n);
  };
  x.toa_mode = I(3, 0, 31, "toa_mode");
  x.mode = I(4, 0, 15, "mode");
  x.probe_length = I(5, 0, 100000, "probe_length");
  x.bandwidth = I(6, 0, 10000000, "bandwidth");
  x.carrier = I(7, 0, 10000000, "carrier");
  x.rate_num = I(8, -1, 15, "rate_num");
  x.src = I(9, 0, kMaxId, "src");
  x.dest = I(10, 0, kMaxId, "dest");
  x.ack = I(11, 0, 1, "ack");
  x.num_frames_expected = I(12, 0, 64, "num_frames_expected");
  x.num_frames_sent = I(13, 0, 64, "num_frames_sent");
  x.packet_type = I(14, -1, 15, "packet_type");
  x.nbytes = I(15, 0, 100000, "nbytes");
  if (x.version_number >= 7) x.actual_carrier = I(16, 0, 10000000, "actual_carrier");
  return x;
}

std::string serializeXst(const Xst& x) {
  std::vector<std::string> f;
  if (x.version_number >= 6) f.push_back(i2s(x.version_number));
  f.push_back(formatYyyymmdd(x.time));
  f.push_back(formatHhmmss(x.time, 6));
  for (int v : {x.toa_mode, x.mode, x.probe_length, x.bandwidth, x.carrier, x.rate_num, x.src,
                x.dest, x.ack, x.num_frames_expected, x.num_frames_sent, x.packet_type, x.nbytes}) {
    f.push_back(i2s(v));
  }
  if (x.version_number >= 7) f.push_back(i2s(x.actual_carrier));
  return buildNmea("CAXST", f);
}

Sentence parseTyped(const NmeaSentence& s) {
  const FieldReader r(s);
  const std::string id = s.id();
  if (id == "CCCFG" || id == "CACFG") {
    r.requireCount(2, 2);
    if (r.str(1).empty()) throw ParseFailure(SentenceError::kEmptyField, "empty parameter name");
    return Cfg{id == "CACFG", r.str(1), r.str(2)};
  }
  if (id == "CCCFQ") {
    r.requireCount(1, 1);
    if (r.str(1).empty()) throw ParseFailure(SentenceError::kEmptyField, "empty parameter name");
    return Cfq{r.str(1)};
  }
  if (id == "CCCLK" || id == "CACLK") {
    r.requireCount(6, 6);
    CivilTime c;
    c.year = r.small(1, 1970, 2200, "year");
    c.month = r.small(2, 1, 12, "month");
    c.day = r.small(3, 1, 31, "day");
    c.hour = r.small(4, 0, 23, "hour");
    c.minute = r.small(5, 0, 59, "minute");
    c.second = static_cast<double>(r.integer(6, 0, 59, "second"));
    if (!isValidCivil(c)) throw ParseFailure(SentenceError::kBadTime, "invalid calendar date");
    return Clk{id == "CACLK", civilToEpoch(c)};
  }
  if (id == "CCTMS") {
    r.requireCount(2, 2);
    Tms t;
    t.time = r.isoTime(1);
    t.mode = r.small(2, 0, 9, "mode");
    return t;
  }
  if (id == "CATMS") {
    r.requireCount(2, 2);
    TmsReply t;
    t.timed_out = r.small(1, 0, 1, "timed_out");
    if (!r.str(2).empty()) {
      t.time = r.isoTime(2);
      t.has_time = true;
    }
    return t;
  }
  if (id == "CCTMQ") {
    r.requireCount(1, 1);
    return Tmq{r.small(1, 0, 9, "arg")};
  }
  if (id == "CATMQ" || id == "CATMG") {
    if (id == "CATMG") return Unknown{s};
    r.requireCount(3, 3);
    TmqReply t;
    t.time = r.isoTime(1);
    t.clock_source = r.str(2);
    t.pps_source = r.str(3);
    return t;
  }
  if (id == "CCCYC" || id == "CACYC") {
    r.requireCount(6, 6);
    Cyc c;
    c.from_modem = id == "CACYC";
    c.cmd = r.small(1, 0, 9, "cmd");
    r.route(2, &c);
    c.rate_num = r.small(4, 0, 6, "rate_num");
    c.ack = r.small(5, 0, 1, "ack");
    c.num_frames = r.small(6, 0, 8, "num_frames");
    return c;
  }
  if (id == "CADRQ") {
    r.requireCount(6, 6);
    Drq d;
    d.time_sod = r.hhmmss(1, "time");
    r.route(2, &d);
    d.ack = r.small(4, 0, 1, "ack");
    d.num_bytes = r.small(5, 0, 8192, "num_bytes");
    d.frame_num = r.small(6, 1, 8, "frame_num");
    return d;
  }
  if (id == "CCTXD" || id == "CATXD") {
    r.requireCount(4, 4);
    Txd t;
    t.from_modem = id == "CATXD";
    r.route(1, &t);
    t.ack = r.small(3, 0, 1, "ack");
    t.data = r.hex(4, "data");
    return t;
  }
  if (id == "CARXD") {
    r.requireCount(5, 5);
    Rxd x;
    r.route(1, &x);
    x.ack = r.small(3, 0, 1, "ack");
    x.frame_num = r.small(4, 1, 8, "frame_num");
    x.data = r.hex(5, "data");
    return x;
  }
  if (id == "CAACK") {
    r.requireCount(3, 4);
    Ack a;
    r.route(1, &a);
    a.frame_num = r.small(3, 0, 8, "frame_num");
    if (r.count() == 4) a.ack = r.small(4, 0, 1, "ack");
    return a;
  }
  if (id == "CAMSG") {
    r.requireCount(1, 2);
    if (r.str(1).empty()) throw ParseFailure(SentenceError::kEmptyField, "empty message type");
    return Msg{r.str(1), r.count() == 2 ? r.str(2) : ""};
  }
  if (id == "CAERR") {
    r.requireCount(3, 4);
    Err e;
    e.has_time = r.optionalTimeOfDay(1, &e.time_sod);
    e.module = r.str(2);
    e.err_num = r.str(3);
    if (r.count() == 4) e.message = r.str(4);
    if (e.module.empty()) throw ParseFailure(SentenceError::kEmptyField, "empty module");
    return e;
  }
  if (id == "CAREV") {
    r.requireCount(3, 3);
    Rev v;
    v.has_time = r.optionalTimeOfDay(1, &v.time_sod);
    v.ident = r.str(2);
    v.version = r.str(3);
    if (v.ident.empty()) throw ParseFailure(SentenceError::kEmptyField, "empty identifier");
    return v;
  }
  if (id == "CACST") return parseCst(r);
  if (id == "CAXST") return parseXst(r);
  if (id == "CATOA") {
    r.requireCount(2, 2);
    Toa t;
    t.toa_sod = r.hhmmss(1, "toa");
    t.toa_mode = r.small(2, 0, 31, "toa_mode");
    return t;
  }
  if (id == "CADOP") {
    r.requireCount(1, 32);
    Dop d;
    d.dop = r.real(1, -50.0, 50.0, "dop");
    d.extra.assign(s.fields.begin() + 1, s.fields.end());
    return d;
  }
  if (id == "CCMPC" || id == "CAMPC" || id == "CAMPA") {
    r.requireCount(2, 2);
    Mpc m;
    m.kind = id == "CCMPC" ? Mpc::Kind::kCommand
                           : (id == "CAMPC" ? Mpc::Kind::kEcho : Mpc::Kind::kHeard);
    r.route(1, &m);
    return m;
  }
  if (id == "CAMPR") {
    r.requireCount(3, 3);
    Mpr m;
    r.route(1, &m);
    // pyacomms takes the absolute value; negative values are seen on some firmware.
    m.owtt = std::fabs(r.real(3, -100.0, 100.0, "owtt"));
    return m;
  }
  if (id == "CCPDT") {
    r.requireCount(9, 9);
    Pdt p;
    p.group = r.small(1, 1, 9, "group");
    p.channel = r.small(2, 1, 4, "channel");
    p.sf = r.small(3, 0, 1, "sf");
    p.sto = r.small(4, 0, 1, "sto");
    p.timeout_ms = r.small(5, 0, 100000, "timeout_ms");
    for (int i = 0; i < 4; ++i) p.enable[i] = r.small(6 + i, 0, 1, "enable");
    return p;
  }
  if (id == "SNTTA") {
    r.requireCount(5, 5);
    Tta t;
    for (int i = 0; i < 4; ++i) {
      if (!r.empty(1 + i)) {
        t.travel_time[i] = r.real(1 + i, 0.0, 100.0, "travel_time");
        t.valid[i] = true;
      }
    }
    t.time_sod = r.hhmmss(5, "time");
    return t;
  }
  return Unknown{s};
}

}  // namespace

const char* sentenceErrorName(SentenceError e) {
  switch (e) {
    case SentenceError::kOk:
      return "ok";
    case SentenceError::kFieldCount:
      return "field_count";
    case SentenceError::kMissingField:
      return "missing_field";
    case SentenceError::kEmptyField:
      return "empty_field";
    case SentenceError::kBadInteger:
      return "bad_integer";
    case SentenceError::kBadNumber:
      return "bad_number";
    case SentenceError::kBadTime:
      return "bad_time";
    case SentenceError::kBadHex:
      return "bad_hex";
    case SentenceError::kOutOfRange:
      return "out_of_range";
    case SentenceError::kUnsupportedVersion:
      return "unsupported_version";
  }
  return "unknown";
}

SentenceError parseSentence(const NmeaSentence& s, Sentence* out, std::string* detail) {
  try {
    *out = parseTyped(s);
    return SentenceError::kOk;
  } catch (const ParseFailure& e) {
    if (detail) *detail = s.id() + ": " + e.what();
    return e.reason;
  }
}

bool parseLine(const std::string& line, Sentence* out, std::string* error, bool require_checksum,
               std::string* detail) {
  NmeaSentence s;
  const marine_io::FrameError fe = parseNmea(line, &s, require_checksum);
  if (fe != marine_io::FrameError::kOk) {
    if (error) *error = marine_io::frameErrorName(fe);
    if (detail) *detail = marine_io::frameErrorName(fe);
    return false;
  }
  const SentenceError pe = parseSentence(s, out, detail);
  if (pe == SentenceError::kOk) return true;
  if (error) *error = sentenceErrorName(pe);
  return false;
}

namespace {

struct IdVisitor {
  std::string operator()(const Cfg& c) const { return c.from_modem ? "CACFG" : "CCCFG"; }
  std::string operator()(const Cfq&) const { return "CCCFQ"; }
  std::string operator()(const Clk& c) const { return c.from_modem ? "CACLK" : "CCCLK"; }
  std::string operator()(const Tms&) const { return "CCTMS"; }
  std::string operator()(const TmsReply&) const { return "CATMS"; }
  std::string operator()(const Tmq&) const { return "CCTMQ"; }
  std::string operator()(const TmqReply&) const { return "CATMQ"; }
  std::string operator()(const Cyc& c) const { return c.from_modem ? "CACYC" : "CCCYC"; }
  std::string operator()(const Drq&) const { return "CADRQ"; }
  std::string operator()(const Txd& t) const { return t.from_modem ? "CATXD" : "CCTXD"; }
  std::string operator()(const Rxd&) const { return "CARXD"; }
  std::string operator()(const Ack&) const { return "CAACK"; }
  std::string operator()(const Msg&) const { return "CAMSG"; }
  std::string operator()(const Err&) const { return "CAERR"; }
  std::string operator()(const Rev&) const { return "CAREV"; }
  std::string operator()(const Cst&) const { return "CACST"; }
  std::string operator()(const Xst&) const { return "CAXST"; }
  std::string operator()(const Toa&) const { return "CATOA"; }
  std::string operator()(const Dop&) const { return "CADOP"; }
  std::string operator()(const Mpc& m) const {
    return m.kind == Mpc::Kind::kCommand ? "CCMPC"
                                         : (m.kind == Mpc::Kind::kEcho ? "CAMPC" : "CAMPA");
  }
  std::string operator()(const Mpr&) const { return "CAMPR"; }
  std::string operator()(const Pdt&) const { return "CCPDT"; }
  std::string operator()(const Tta&) const { return "SNTTA"; }
  std::string operator()(const Unknown& u) const { return u.sentence.id(); }
};

std::string sodToHhmmss(double sod, int decimals) {
  return formatHhmmss(sod, decimals);
}

struct SerializeVisitor {
  std::string id;
  std::string operator()(const Cfg& c) const { return buildNmea(id, {c.key, c.value}); }
  std::string operator()(const Cfq& c) const { return buildNmea(id, {c.key}); }
  std::string operator()(const Clk& c) const {
    const CivilTime t = epochToCivil(std::floor(c.time));
    return buildNmea(id, {i2s(t.year), i2s(t.month), i2s(t.day), i2s(t.hour), i2s(t.minute),
                          i2s(static_cast<int>(t.second))});
  }
  std::string operator()(const Tms& t) const {
    return buildNmea(id, {formatIso8601(t.time), i2s(t.mode)});
  }
  std::string operator()(const TmsReply& t) const {
    return buildNmea(id, {i2s(t.timed_out), t.has_time ? formatIso8601(t.time) : ""});
  }
  std::string operator()(const Tmq& t) const { return buildNmea(id, {i2s(t.arg)}); }
  std::string operator()(const TmqReply& t) const {
    return buildNmea(id, {formatIso8601(t.time), t.clock_source, t.pps_source});
  }
  std::string operator()(const Cyc& c) const {
    return buildNmea(
        id, {i2s(c.cmd), i2s(c.src), i2s(c.dest), i2s(c.rate_num), i2s(c.ack), i2s(c.num_frames)});
  }
  std::string operator()(const Drq& d) const {
    return buildNmea(id, {sodToHhmmss(d.time_sod, 0), i2s(d.src), i2s(d.dest), i2s(d.ack),
                          i2s(d.num_bytes), i2s(d.frame_num)});
  }
  std::string operator()(const Txd& t) const {
    return buildNmea(id, {i2s(t.src), i2s(t.dest), i2s(t.ack), toHex(t.data)});
  }
  std::string operator()(const Rxd& x) const {
    return buildNmea(id, {i2s(x.src), i2s(x.dest), i2s(x.ack), i2s(x.frame_num), toHex(x.data)});
  }
  std::string operator()(const Ack& a) const {
    std::vector<std::string> f{i2s(a.src), i2s(a.dest), i2s(a.frame_num)};
    if (a.ack >= 0) f.push_back(i2s(a.ack));
    return buildNmea(id, f);
  }
  std::string operator()(const Msg& m) const { return buildNmea(id, {m.msg_type, m.number}); }
  std::string operator()(const Err& e) const {
    return buildNmea(
        id, {e.has_time ? sodToHhmmss(e.time_sod, 0) : "", e.module, e.err_num, e.message});
  }
  std::string operator()(const Rev& v) const {
    return buildNmea(id, {v.has_time ? sodToHhmmss(v.time_sod, 0) : "", v.ident, v.version});
  }
  std::string operator()(const Cst& c) const { return serializeCst(c); }
  std::string operator()(const Xst& x) const { return serializeXst(x); }
  std::string operator()(const Toa& t) const {
    return buildNmea(id, {sodToHhmmss(t.toa_sod, 4), i2s(t.toa_mode)});
  }
  std::string operator()(const Dop& d) const {
    std::vector<std::string> f{f2s(d.dop, 1)};
    f.insert(f.end(), d.extra.begin(), d.extra.end());
    return buildNmea(id, f);
  }
  std::string operator()(const Mpc& m) const { return buildNmea(id, {i2s(m.src), i2s(m.dest)}); }
  std::string operator()(const Mpr& m) const {
    return buildNmea(id, {i2s(m.src), i2s(m.dest), f2s(m.owtt, 6)});
  }
  std::string operator()(const Pdt& p) const {
    return buildNmea(id, {i2s(p.group), i2s(p.channel), i2s(p.sf), i2s(p.sto), i2s(p.timeout_ms),
                          i2s(p.enable[0]), i2s(p.enable[1]), i2s(p.enable[2]), i2s(p.enable[3])});
  }
  std::string operator()(const Tta& t) const {
    std::vector<std::string> f;
    for (int i = 0; i < 4; ++i) f.push_back(t.valid[i] ? f2s(t.travel_time[i], 6) : "");
    f.push_back(sodToHhmmss(t.time_sod, 2));
    return buildNmea(id, f);
  }
  std::string operator()(const Unknown& u) const { return buildNmea(id, u.sentence.fields); }
};

}  // namespace

std::string sentenceId(const Sentence& s) {
  return std::visit(IdVisitor{}, s);
}

std::string serialize(const Sentence& s) {
  return std::visit(SerializeVisitor{sentenceId(s)}, s);
}

}  // namespace protocol
}  // namespace micromodem_driver
