#include "micromodem_driver/protocol/decode.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "micromodem_driver/protocol/can_packet.h"
#include "micromodem_driver/protocol/time_util.h"

namespace micromodem_driver {
namespace protocol {

namespace {

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      o.push_back('\\');
      o.push_back(c);
    } else if (u < 0x20 || u > 0x7e) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\u%04x", u);
      o += buf;
    } else {
      o.push_back(c);
    }
  }
  return o;
}

// Builds one flat JSON object; keys are emitted in insertion order.
class JsonObject {
 public:
  JsonObject& raw(const std::string& k, const std::string& v) {
    body_ += (body_.empty() ? "" : ",");
    body_ += "\"" + k + "\":" + v;
    return *this;
  }
  JsonObject& i(const std::string& k, long v) { return raw(k, std::to_string(v)); }
  JsonObject& b(const std::string& k, bool v) { return raw(k, v ? "true" : "false"); }
  JsonObject& s(const std::string& k, const std::string& v) {
    return raw(k, "\"" + escape(v) + "\"");
  }
  JsonObject& d(const std::string& k, double v, int decimals = -1) {
    if (!std::isfinite(v)) return raw(k, "null");
    char buf[64];
    if (decimals < 0) {
      std::snprintf(buf, sizeof(buf), "%.10g", v);
    } else {
      std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
    }
    return raw(k, buf);
  }
  JsonObject& t(const std::string& k, double epoch) { return d(k, epoch, 6); }
  // A time of day: resolved to an epoch when the date is known.
  JsonObject& tod(const std::string& k, double sod, double ref) {
    if (ref >= 0.0) return t(k, resolveTimeOfDay(sod, ref));
    t(k, sod);
    return b(k + "_date_unknown", true);
  }
  JsonObject& merge(const JsonObject& o) {
    if (!o.body_.empty()) body_ += (body_.empty() ? "" : ",") + o.body_;
    return *this;
  }
  std::string str() const { return "{" + body_ + "}"; }

 private:
  std::string body_;
};

std::string strList(const std::vector<std::string>& v) {
  std::string o = "[";
  for (std::size_t k = 0; k < v.size(); ++k) o += (k ? ",\"" : "\"") + escape(v[k]) + "\"";
  return o + "]";
}

// Decoded CAN packet, when the frame is one; lets decode_log post-process ship broadcasts.
void addCan(JsonObject* j, const std::vector<uint8_t>& data) {
  CanPacket p;
  if (data.size() != kCanPacketSize || decodeCanPacket(data, &p) != CanError::kNone) return;
  JsonObject c;
  c.i("version", p.version)
      .i("src", p.src)
      .i("seq", p.seq)
      .t("tol", p.tolSec())
      .d("lat", p.latDeg(), 7)
      .d("lon", p.lonDeg(), 7)
      .d("depth", p.depthM(), 3)
      .i("flags", p.flags)
      .i("clock_mode", p.clock_mode);
  j->raw("can", c.str());
}

struct JsonVisitor {
  double ref;
  JsonObject operator()(const Cfg& c) const {
    JsonObject j;
    return j.s("key", c.key).s("value", c.value);
  }
  JsonObject operator()(const Cfq& c) const {
    JsonObject j;
    return j.s("key", c.key);
  }
  JsonObject operator()(const Clk& c) const {
    JsonObject j;
    return j.t("time", c.time);
  }
  JsonObject operator()(const Tms& c) const {
    JsonObject j;
    return j.t("time", c.time).i("mode", c.mode);
  }
  JsonObject operator()(const TmsReply& c) const {
    JsonObject j;
    j.i("timed_out", c.timed_out);
    return c.has_time ? j.t("time", c.time) : j.raw("time", "null");
  }
  JsonObject operator()(const Tmq& c) const {
    JsonObject j;
    return j.i("arg", c.arg);
  }
  JsonObject operator()(const TmqReply& c) const {
    JsonObject j;
    return j.t("time", c.time).s("clksrc", c.clock_source).s("pps_source", c.pps_source);
  }
  JsonObject operator()(const Cyc& c) const {
    JsonObject j;
    return j.i("cmd", c.cmd)
        .i("src", c.src)
        .i("dest", c.dest)
        .i("rate_num", c.rate_num)
        .b("ack", c.ack != 0)
        .i("num_frames", c.num_frames);
  }
  JsonObject operator()(const Drq& c) const {
    JsonObject j;
    return j.tod("time", c.time_sod, ref)
        .i("src", c.src)
        .i("dest", c.dest)
        .b("ack", c.ack != 0)
        .i("num_bytes", c.num_bytes)
        .i("frame_num", c.frame_num);
  }
  JsonObject operator()(const Txd& c) const {
    JsonObject j;
    j.i("src", c.src).i("dest", c.dest).b("ack", c.ack != 0).s("data", toHex(c.data));
    addCan(&j, c.data);
    return j;
  }
  JsonObject operator()(const Rxd& c) const {
    JsonObject j;
    j.i("src", c.src)
        .i("dest", c.dest)
        .b("ack", c.ack != 0)
        .i("frame_num", c.frame_num)
        .s("data", toHex(c.data));
    addCan(&j, c.data);
    return j;
  }
  JsonObject operator()(const Ack& c) const {
    JsonObject j;
    j.i("src", c.src).i("dest", c.dest).i("frame_num", c.frame_num);
    return c.ack >= 0 ? j.b("ack", c.ack != 0) : j.raw("ack", "null");
  }
  JsonObject operator()(const Msg& c) const {
    JsonObject j;
    return j.s("msg_type", c.msg_type).s("number", c.number);
  }
  JsonObject operator()(const Err& c) const {
    JsonObject j;
    if (c.has_time) j.tod("time", c.time_sod, ref);
    return j.s("module", c.module).s("err_num", c.err_num).s("message", c.message);
  }
  JsonObject operator()(const Rev& c) const {
    JsonObject j;
    if (c.has_time) j.tod("time", c.time_sod, ref);
    return j.s("ident", c.ident).s("version", c.version);
  }
  JsonObject operator()(const Cst& c) const {
    JsonObject j;
    // "version" mirrors pyacomms' version_number for readers who expect the shorter name.
    j.i("version_number", c.version_number).i("version", c.version_number).i("mode", c.mode);
    if (c.toa_has_date) {
      j.t("toa", c.toa);
    } else {
      j.tod("toa", c.toa, ref);
    }
    j.i("toa_mode", c.toa_mode);
    if (c.mode == 2) return j.b("packet_timeout", true);
    j.i("mfd_peak", c.mfd_peak)
        .i("mfd_pow", c.mfd_pow)
        .i("mfd_ratio", c.mfd_ratio)
        .i("mfd_spl", c.mfd_spl)
        .i("agn", c.agn)
        .i("shift_ain", c.shift_ain)
        .i("shift_ainp", c.shift_ainp)
        .i("shift_mfd", c.shift_mfd)
        .i("shift_p2b", c.shift_p2b)
        .i("rate_num", c.rate_num)
        .i("src", c.src)
        .i("dest", c.dest)
        .i("psk_error", c.psk_error)
        .i("packet_type", c.packet_type)
        .i("num_frames", c.num_frames)
        .i("bad_frames_num", c.bad_frames_num)
        .i("snr_rss", c.snr_rss)
        .d("snr_in", c.snr_in)
        .d("snr_out", c.snr_out)
        .d("snr_sym", c.snr_sym)
        .d("mse", c.mse)
        .i("dqf", c.dqf);
    if (c.dop_valid) {
      j.d("dop", c.dop);
    } else {
      j.raw("dop", "null");
    }
    return j.i("noise", c.noise)
        .i("carrier", c.carrier)
        .i("bandwidth", c.bandwidth)
        .i("sequence_number", c.sequence_number)
        .i("data_rate", c.data_rate)
        .i("num_data_frames", c.num_data_frames)
        .i("num_bad_data_frames", c.num_bad_data_frames);
  }
  JsonObject operator()(const Xst& c) const {
    JsonObject j;
    j.i("version_number", c.version_number)
        .i("version", c.version_number)
        .t("time", c.time)
        .i("toa_mode", c.toa_mode)
        .i("mode", c.mode)
        .i("probe_length", c.probe_length)
        .i("bandwidth", c.bandwidth)
        .i("carrier", c.carrier)
        .i("rate_num", c.rate_num)
        .i("src", c.src)
        .i("dest", c.dest)
        .b("ack", c.ack != 0)
        .i("num_frames_expected", c.num_frames_expected)
        .i("num_frames_sent", c.num_frames_sent)
        .i("packet_type", c.packet_type)
        .i("nbytes", c.nbytes);
    return c.actual_carrier >= 0 ? j.i("actual_carrier", c.actual_carrier)
                                 : j.raw("actual_carrier", "null");
  }
  JsonObject operator()(const Toa& c) const {
    JsonObject j;
    return j.tod("toa", c.toa_sod, ref).i("toa_mode", c.toa_mode);
  }
  JsonObject operator()(const Dop& c) const {
    JsonObject j;
    return j.d("dop", c.dop).raw("extra", strList(c.extra));
  }
  JsonObject operator()(const Mpc& c) const {
    JsonObject j;
    return j.i("src", c.src).i("dest", c.dest);
  }
  JsonObject operator()(const Mpr& c) const {
    JsonObject j;
    return j.i("src", c.src).i("dest", c.dest).d("owtt", c.owtt, 6);
  }
  JsonObject operator()(const Pdt& c) const {
    JsonObject j;
    return j.i("group", c.group)
        .i("channel", c.channel)
        .i("sf", c.sf)
        .i("sto", c.sto)
        .i("timeout_ms", c.timeout_ms)
        .i("af", c.enable[0])
        .i("bf", c.enable[1])
        .i("cf", c.enable[2])
        .i("df", c.enable[3]);
  }
  JsonObject operator()(const Tta& c) const {
    std::string tt = "[";
    for (int k = 0; k < 4; ++k) {
      char buf[32];
      std::snprintf(buf, sizeof(buf), "%.6f", c.travel_time[k]);
      tt += (k ? "," : "") + (c.valid[k] ? std::string(buf) : std::string("null"));
    }
    JsonObject j;
    return j.raw("travel_times", tt + "]").tod("time_of_ping", c.time_sod, ref);
  }
  JsonObject operator()(const Unknown& c) const {
    JsonObject j;
    return j.b("passthrough", true).raw("fields", strList(c.sentence.fields));
  }
};

}  // namespace

std::string sentenceToJson(const Sentence& s, double ref_sec) {
  return std::visit(JsonVisitor{ref_sec}, s).str();
}

std::string decodeLineToJson(const std::string& in, const DecodeOptions& opt) {
  std::string line = in;
  while (!line.empty() && (line.back() == '\r' || line.back() == '\n')) line.pop_back();
  double ref = opt.default_date_sec;
  JsonObject j;
  bool has_log_time = false;
  double log_time = 0.0;
  std::size_t b = 0;
  while (b < line.size() && line[b] == ' ') ++b;
  if (b < line.size() && std::isdigit(static_cast<unsigned char>(line[b]))) {
    const std::size_t sp = line.find(' ', b);
    const std::string ts = line.substr(b, sp == std::string::npos ? std::string::npos : sp - b);
    char* end = nullptr;
    const double v = std::strtod(ts.c_str(), &end);
    if (end == ts.c_str() || *end != '\0' || !std::isfinite(v) || v < 0.0 || v > 7.3e9 ||
        sp == std::string::npos) {
      JsonObject e;
      return e.b("ok", false).s("error", "bad timestamp prefix").str();
    }
    has_log_time = true;
    log_time = v;
    ref = v;
    line = line.substr(sp + 1);
  }
  Sentence s;
  std::string err;
  if (line.size() > opt.max_line_length) {
    JsonObject e;
    e.b("ok", false);
    if (has_log_time) e.t("log_time", log_time);
    return e.s("error", "line too long").str();
  }
  if (!parseLine(line, &s, &err, opt.require_checksum)) {
    JsonObject e;
    e.b("ok", false);
    if (has_log_time) e.t("log_time", log_time);
    return e.s("error", err).str();
  }
  j.b("ok", true).s("sentence", sentenceId(s));
  if (has_log_time) j.t("log_time", log_time);
  j.merge(std::visit(JsonVisitor{ref}, s));
  return j.str();
}

}  // namespace protocol
}  // namespace micromodem_driver
