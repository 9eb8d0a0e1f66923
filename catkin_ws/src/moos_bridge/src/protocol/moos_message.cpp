#include "moos_bridge/protocol/moos_message.h"

#include <cstring>

namespace moos_bridge {
namespace protocol {
namespace {

constexpr std::size_t kPacketHeaderBytes = 4 + 4 + 1;
// length, id, type, data type, five empty strings, three doubles.
constexpr std::size_t kMinMessageBytes = 4 + 4 + 1 + 1 + 5 * 4 + 3 * 8;

// The wire is little-endian whatever the host is; build it byte by byte.
void putU32(uint32_t v, std::vector<uint8_t>* out) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<uint8_t>(v >> (8 * i)));
}
void putI32(int32_t v, std::vector<uint8_t>* out) {
  putU32(static_cast<uint32_t>(v), out);
}
void putF64(double d, std::vector<uint8_t>* out) {
  uint64_t v;
  std::memcpy(&v, &d, sizeof v);
  for (int i = 0; i < 8; ++i) out->push_back(static_cast<uint8_t>(v >> (8 * i)));
}
void putStr(const std::string& s, std::vector<uint8_t>* out) {
  putI32(static_cast<int32_t>(s.size()), out);
  out->insert(out->end(), s.begin(), s.end());
}

uint32_t getU32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 |
         static_cast<uint32_t>(p[2]) << 16 | static_cast<uint32_t>(p[3]) << 24;
}
int32_t getI32(const uint8_t* p) {
  return static_cast<int32_t>(getU32(p));
}
double getF64(const uint8_t* p) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  double d;
  std::memcpy(&d, &v, sizeof d);
  return d;
}

// Bounds-checked reader over one message's bytes.
class Reader {
 public:
  Reader(const uint8_t* p, std::size_t n, std::size_t max_str) : p_(p), n_(n), max_str_(max_str) {}
  bool i32(int32_t* v) {
    if (n_ - pos_ < 4) return false;
    *v = getI32(p_ + pos_);
    pos_ += 4;
    return true;
  }
  bool ch(char* c) {
    if (n_ - pos_ < 1) return false;
    *c = static_cast<char>(p_[pos_++]);
    return true;
  }
  bool f64(double* d) {
    if (n_ - pos_ < 8) return false;
    *d = getF64(p_ + pos_);
    pos_ += 8;
    return true;
  }
  // false: out of bounds; *too_long: a well-framed string above the limit.
  bool str(std::string* s, bool* too_long) {
    int32_t len;
    if (!i32(&len) || len < 0) return false;
    const std::size_t ulen = static_cast<std::size_t>(len);
    if (ulen > n_ - pos_) return false;
    if (ulen > max_str_) {
      *too_long = true;
      return false;
    }
    s->assign(reinterpret_cast<const char*>(p_ + pos_), ulen);
    pos_ += ulen;
    return true;
  }

 private:
  const uint8_t* p_;
  std::size_t n_;
  std::size_t pos_ = 0;
  std::size_t max_str_;
};

}  // namespace

namespace {
MoosMessage make(char type, char data_type, const std::string& key, double time_s) {
  MoosMessage m;
  m.type = type;
  m.data_type = data_type;
  m.key = key;
  m.time_s = time_s;
  return m;
}
}  // namespace

MoosMessage makeNotify(const std::string& key, double value, double time_s) {
  MoosMessage m = make(kNotify, kDouble, key, time_s);
  m.value = value;
  return m;
}

MoosMessage makeNotify(const std::string& key, const std::string& text, double time_s) {
  MoosMessage m = make(kNotify, kString, key, time_s);
  m.text = text;
  return m;
}

MoosMessage makeRegister(const std::string& key, double interval_s, double time_s) {
  MoosMessage m = make(kRegister, kDouble, key, time_s);
  m.value = interval_s;
  return m;
}

MoosMessage makeUnregister(const std::string& key, double time_s) {
  MoosMessage m = make(kUnregister, kDouble, key, time_s);
  m.value = 0.0;
  return m;
}

std::size_t encodedSize(const MoosMessage& m) {
  return kMinMessageBytes + m.source.size() + m.source_aux.size() + m.community.size() +
         m.key.size() + m.text.size();
}

void encodeMessage(const MoosMessage& m, std::vector<uint8_t>* out) {
  putI32(static_cast<int32_t>(encodedSize(m)), out);
  putI32(m.id, out);
  out->push_back(static_cast<uint8_t>(m.type));
  out->push_back(static_cast<uint8_t>(m.data_type));
  putStr(m.source, out);
  putStr(m.source_aux, out);
  putStr(m.community, out);
  putStr(m.key, out);
  putF64(m.time_s, out);
  putF64(m.value, out);
  putF64(m.value2, out);
  putStr(m.text, out);
}

std::vector<uint8_t> encodePacket(const std::vector<MoosMessage>& msgs) {
  std::size_t total = kPacketHeaderBytes;
  for (const auto& m : msgs) total += encodedSize(m);
  std::vector<uint8_t> out;
  out.reserve(total);
  putI32(static_cast<int32_t>(total), &out);
  putI32(static_cast<int32_t>(msgs.size()), &out);
  out.push_back(0);  // not compressed
  for (const auto& m : msgs) encodeMessage(m, &out);
  return out;
}

const char* decodeStatusName(DecodeStatus s) {
  switch (s) {
    case DecodeStatus::kOk:
      return "ok";
    case DecodeStatus::kShortHeader:
      return "short_header";
    case DecodeStatus::kLengthMismatch:
      return "length_mismatch";
    case DecodeStatus::kTooLarge:
      return "too_large";
    case DecodeStatus::kCompressed:
      return "compressed";
    case DecodeStatus::kBadCount:
      return "bad_count";
    case DecodeStatus::kBadMessage:
      return "bad_message";
    case DecodeStatus::kStringTooLong:
      return "string_too_long";
    case DecodeStatus::kTrailingBytes:
      return "trailing_bytes";
  }
  return "unknown";
}

DecodeStatus decodePacket(const uint8_t* data, std::size_t len, const DecodeLimits& limits,
                          std::vector<MoosMessage>* out) {
  if (len < kPacketHeaderBytes) return DecodeStatus::kShortHeader;
  if (len > limits.max_packet_bytes) return DecodeStatus::kTooLarge;
  const int32_t total = getI32(data);
  if (total < 0 || static_cast<std::size_t>(total) != len) return DecodeStatus::kLengthMismatch;
  const int32_t count = getI32(data + 4);
  if (data[8] != 0) return DecodeStatus::kCompressed;
  std::size_t pos = kPacketHeaderBytes;
  if (count < 0 || static_cast<std::size_t>(count) > (len - pos) / kMinMessageBytes) {
    return DecodeStatus::kBadCount;
  }
  for (int32_t i = 0; i < count; ++i) {
    if (len - pos < 4) return DecodeStatus::kBadMessage;
    const int32_t mlen = getI32(data + pos);
    if (mlen < static_cast<int32_t>(kMinMessageBytes) ||
        static_cast<std::size_t>(mlen) > len - pos) {
      return DecodeStatus::kBadMessage;
    }
    Reader r(data + pos + 4, static_cast<std::size_t>(mlen) - 4, limits.max_string_bytes);
    MoosMessage m;
    bool too_long = false;
    const bool ok = r.i32(&m.id) && r.ch(&m.type) && r.ch(&m.data_type) &&
                    r.str(&m.source, &too_long) && r.str(&m.source_aux, &too_long) &&
                    r.str(&m.community, &too_long) && r.str(&m.key, &too_long) &&
                    r.f64(&m.time_s) && r.f64(&m.value) && r.f64(&m.value2) &&
                    r.str(&m.text, &too_long);
    if (!ok) return too_long ? DecodeStatus::kStringTooLong : DecodeStatus::kBadMessage;
    out->push_back(std::move(m));
    // The DB advances by the announced length, so do the same.
    pos += static_cast<std::size_t>(mlen);
  }
  return pos == len ? DecodeStatus::kOk : DecodeStatus::kTrailingBytes;
}

void PacketFramer::feed(const uint8_t* data, std::size_t len) {
  buf_.insert(buf_.end(), data, data + len);
}

bool PacketFramer::next(std::vector<uint8_t>* packet, DecodeStatus* status) {
  *status = DecodeStatus::kOk;
  if (buf_.size() < 4) return false;
  const int32_t total = getI32(buf_.data());
  if (total < static_cast<int32_t>(kPacketHeaderBytes)) {
    *status = DecodeStatus::kShortHeader;
    return false;
  }
  if (static_cast<std::size_t>(total) > limits_.max_packet_bytes) {
    *status = DecodeStatus::kTooLarge;
    return false;
  }
  if (buf_.size() < static_cast<std::size_t>(total)) return false;
  packet->assign(buf_.begin(), buf_.begin() + total);
  buf_.erase(buf_.begin(), buf_.begin() + total);
  return true;
}

}  // namespace protocol
}  // namespace moos_bridge
