#include "micromodem_driver/protocol/decode.h"

#include <cstdio>

#include "marine_io/json_writer.h"
#include "marine_io/log_line.h"
#include "micromodem_driver/protocol/can_packet.h"
#include "micromodem_driver/protocol/time_util.h"

namespace micromodem_driver {
namespace protocol {

namespace {

using marine_io::JsonObject;

// A time of day: resolved to an epoch when the date is known (ref >= 0). Times are epoch
// seconds with microseconds, as pyacomms prints them.
JsonObject& tod(JsonObject& j, const std::string& k, double sod, double ref) {
  if (ref >= 0.0) return j.addFixed(k, resolveTimeOfDay(sod, ref), 6);
  j.addFixed(k, sod, 6);
  return j.add(k + "_date_unknown", true);
}

std::string strList(const std::vector<std::string>& v) {
  std::string o = "[";
  for (std::size_t k = 0; k < v.size(); ++k) o += (k ? "," : "") + JsonObject::quote(v[k]);
  return o + "]";
}

// Decoded CAN packet, when the frame is one; lets decode_log post-process ship broadcasts.
void addCan(JsonObject* j, const std::vector<uint8_t>& data) {
  CanPacket p;
  if (data.size() != kCanPacketSize || decodeCanPacket(data, &p) != CanError::kNone) return;
  JsonObject c;
  c.add("version", p.version)
      .add("src", p.src)
      .add("seq", p.seq)
      .addFixed("tol", p.tolSec(), 6)
      .addFixed("lat", p.latDeg(), 7)
      .addFixed("lon", p.lonDeg(), 7)
      .addFixed("depth", p.depthM(), 3)
      .add("flags", p.flags)
      .add("clock_mode", p.clock_mode);
  j->addRaw("can", c.str());
}

struct JsonVisitor {
  double ref;
  JsonObject operator()(const Cfg& c) const {
    JsonObject j;
    return j.add("key", c.key).add("value", c.value);
  }
  JsonObject operator()(const Cfq& c) const {
    JsonObject j;
    return j.add("key", c.key);
  }
  JsonObject operator()(const Clk& c) const {
    JsonObject j;
    return j.addFixed("time", c.time, 6);
  }
  JsonObject operator()(const Tms& c) const {
    JsonObject j;
    return j.addFixed("time", c.time, 6).add("mode", c.mode);
  }
  JsonObject operator()(const TmsReply& c) const {
    JsonObject j;
    j.add("timed_out", c.timed_out);
    return c.has_time ? j.addFixed("time", c.time, 6) : j.addRaw("time", "null");
  }
  JsonObject operator()(const Tmq& c) const {
    JsonObject j;
    return j.add("arg", c.arg);
  }
  JsonObject operator()(const TmqReply& c) const {
    JsonObject j;
    return j.addFixed("time", c.time, 6)
        .add("clksrc", c.clock_source)
        .add("pps_source", c.pps_source);
  }
  JsonObject operator()(const Cyc& c) const {
    JsonObject j;
    return j.add("cmd", c.cmd)
        .add("src", c.src)
        .add("dest", c.dest)
        .add("rate_num", c.rate_num)
        .add("ack", c.ack != 0)
        .add("num_frames", c.num_frames);
  }
  JsonObject operator()(const Drq& c) const {
    JsonObject j;
    return tod(j, "time", c.time_sod, ref)
        .add("src", c.src)
        .add("dest", c.dest)
        .add("ack", c.ack != 0)
        .add("num_bytes", c.num_bytes)
        .add("frame_num", c.frame_num);
  }
  JsonObject operator()(const Txd& c) const {
    JsonObject j;
    j.add("src", c.src).add("dest", c.dest).add("ack", c.ack != 0).add("data", toHex(c.data));
    addCan(&j, c.data);
    return j;
  }
  JsonObject operator()(const Rxd& c) const {
    JsonObject j;
    j.add("src", c.src)
        .add("dest", c.dest)
        .add("ack", c.ack != 0)
        .add("frame_num", c.frame_num)
        .add("data", toHex(c.data));
    addCan(&j, c.data);
    return j;
  }
  JsonObject operator()(const Ack& c) const {
    JsonObject j;
    j.add("src", c.src).add("dest", c.dest).add("frame_num", c.frame_num);
    return c.ack >= 0 ? j.add("ack", c.ack != 0) : j.addRaw("ack", "null");
  }
  JsonObject operator()(const Msg& c) const {
    JsonObject j;
    return j.add("msg_type", c.msg_type).add("number", c.number);
  }
  JsonObject operator()(const Err& c) const {
    JsonObject j;
    if (c.has_time) tod(j, "time", c.time_sod, ref);
    return j.add("module", c.module).add("err_num", c.err_num).add("message", c.message);
  }
  JsonObject operator()(const Rev& c) const {
    JsonObject j;
    if (c.has_time) tod(j, "time", c.time_sod, ref);
    return j.add("ident", c.ident).add("version", c.version);
  }
  JsonObject operator()(const Cst& c) const {
    JsonObject j;
    // "version" mirrors pyacomms' version_number for readers who expect the shorter name.
    j.add("version_number", c.version_number).add("version", c.version_number).add("mode", c.mode);
    if (c.toa_has_date) {
      j.addFixed("toa", c.toa, 6);
    } else {
      tod(j, "toa", c.toa, ref);
    }
    j.add("toa_mode", c.toa_mode);
    if (c.mode == 2) return j.add("packet_timeout", true);
    j.add("mfd_peak", c.mfd_peak)
        .add("mfd_pow", c.mfd_pow)
        .add("mfd_ratio", c.mfd_ratio)
        .add("mfd_spl", c.mfd_spl)
        .add("agn", c.agn)
        .add("shift_ain", c.shift_ain)
        .add("shift_ainp", c.shift_ainp)
        .add("shift_mfd", c.shift_mfd)
        .add("shift_p2b", c.shift_p2b)
        .add("rate_num", c.rate_num)
        .add("src", c.src)
        .add("dest", c.dest)
        .add("psk_error", c.psk_error)
        .add("packet_type", c.packet_type)
        .add("num_frames", c.num_frames)
        .add("bad_frames_num", c.bad_frames_num)
        .add("snr_rss", c.snr_rss)
        .add("snr_in", c.snr_in)
        .add("snr_out", c.snr_out)
        .add("snr_sym", c.snr_sym)
        .add("mse", c.mse)
        .add("dqf", c.dqf);
    if (c.dop_valid) {
      j.add("dop", c.dop);
    } else {
      j.addRaw("dop", "null");
    }
    return j.add("noise", c.noise)
        .add("carrier", c.carrier)
        .add("bandwidth", c.bandwidth)
        .add("sequence_number", c.sequence_number)
        .add("data_rate", c.data_rate)
        .add("num_data_frames", c.num_data_frames)
        .add("num_bad_data_frames", c.num_bad_data_frames);
  }
  JsonObject operator()(const Xst& c) const {
    JsonObject j;
    j.add("version_number", c.version_number)
        .add("version", c.version_number)
        .addFixed("time", c.time, 6)
        .add("toa_mode", c.toa_mode)
        .add("mode", c.mode)
        .add("probe_length", c.probe_length)
        .add("bandwidth", c.bandwidth)
        .add("carrier", c.carrier)
        .add("rate_num", c.rate_num)
        .add("src", c.src)
        .add("dest", c.dest)
        .add("ack", c.ack != 0)
        .add("num_frames_expected", c.num_frames_expected)
        .add("num_frames_sent", c.num_frames_sent)
        .add("packet_type", c.packet_type)
        .add("nbytes", c.nbytes);
    return c.actual_carrier >= 0 ? j.add("actual_carrier", c.actual_carrier)
                                 : j.addRaw("actual_carrier", "null");
  }
  JsonObject operator()(const Toa& c) const {
    JsonObject j;
    return tod(j, "toa", c.toa_sod, ref).add("toa_mode", c.toa_mode);
  }
  JsonObject operator()(const Dop& c) const {
    JsonObject j;
    return j.add("dop", c.dop).addRaw("extra", strList(c.extra));
  }
  JsonObject operator()(const Mpc& c) const {
    JsonObject j;
    return j.add("src", c.src).add("dest", c.dest);
  }
  JsonObject operator()(const Mpr& c) const {
    JsonObject j;
    return j.add("src", c.src).add("dest", c.dest).addFixed("owtt", c.owtt, 6);
  }
  JsonObject operator()(const Pdt& c) const {
    JsonObject j;
    return j.add("group", c.group)
        .add("channel", c.channel)
        .add("sf", c.sf)
        .add("sto", c.sto)
        .add("timeout_ms", c.timeout_ms)
        .add("af", c.enable[0])
        .add("bf", c.enable[1])
        .add("cf", c.enable[2])
        .add("df", c.enable[3]);
  }
  JsonObject operator()(const Tta& c) const {
    std::string tt = "[";
    for (int k = 0; k < 4; ++k) {
      char buf[32];
      std::snprintf(buf, sizeof(buf), "%.6f", c.travel_time[k]);
      tt += (k ? "," : "") + (c.valid[k] ? std::string(buf) : std::string("null"));
    }
    JsonObject j;
    return tod(j.addRaw("travel_times", tt + "]"), "time_of_ping", c.time_sod, ref);
  }
  JsonObject operator()(const Unknown& c) const {
    JsonObject j;
    return j.add("passthrough", true).addRaw("fields", strList(c.sentence.fields));
  }
};

}  // namespace

std::string sentenceToJson(const Sentence& s, double ref_s) {
  return std::visit(JsonVisitor{ref_s}, s).str();
}

std::string decodeLineToJson(const std::string& in, const DecodeOptions& opt) {
  const marine_io::LogLine l = marine_io::parseLogLine(in);
  JsonObject j;
  if (l.kind == marine_io::LogLine::Kind::kBadStamp) {
    return j.add("ok", false).add("error", "bad_timestamp").str();
  }
  const double ref = l.stamp_s ? *l.stamp_s : opt.default_date_s;
  auto fail = [&](const std::string& why) {
    j.add("ok", false);
    if (l.stamp_s) j.addFixed("log_time", *l.stamp_s, 6);
    return j.add("error", why).str();
  };
  if (l.kind == marine_io::LogLine::Kind::kComment) return fail("comment");
  if (l.kind == marine_io::LogLine::Kind::kBlank) {
    return fail(marine_io::frameErrorName(marine_io::FrameError::kEmpty));
  }
  if (l.text.size() > opt.max_line_length) {
    return fail(marine_io::frameErrorName(marine_io::FrameError::kTooLong));
  }
  Sentence s;
  std::string err, detail;
  if (!parseLine(l.text, &s, &err, opt.require_checksum, &detail)) {
    if (detail.empty() || detail == err) return fail(err);
    j.add("ok", false);
    if (l.stamp_s) j.addFixed("log_time", *l.stamp_s, 6);
    return j.add("error", err).add("detail", detail).str();
  }
  j.add("ok", true).add("sentence", sentenceId(s));
  if (l.stamp_s) j.addFixed("log_time", *l.stamp_s, 6);
  j.merge(std::visit(JsonVisitor{ref}, s));
  return j.str();
}

}  // namespace protocol
}  // namespace micromodem_driver
