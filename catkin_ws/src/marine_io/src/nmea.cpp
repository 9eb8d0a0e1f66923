#include "marine_io/nmea.h"

#include <cstdio>

#include "marine_io/fields.h"

namespace marine_io {

uint8_t checksum(const std::string& body) {
  uint8_t cs = 0;
  for (char c : body) cs ^= static_cast<uint8_t>(c);
  return cs;
}

std::string frame(const std::string& body) {
  char tail[4];
  std::snprintf(tail, sizeof(tail), "*%02X", checksum(body));
  return "$" + body + tail;
}

const char* frameErrorName(FrameError e) {
  switch (e) {
    case FrameError::kOk:
      return "ok";
    case FrameError::kEmpty:
      return "empty";
    case FrameError::kNoDollar:
      return "no_dollar";
    case FrameError::kTooLong:
      return "too_long";
    case FrameError::kBadChecksumField:
      return "bad_checksum_field";
    case FrameError::kChecksumMismatch:
      return "checksum_mismatch";
    case FrameError::kMissingChecksum:
      return "missing_checksum";
    case FrameError::kBadCharacter:
      return "bad_character";
    case FrameError::kBadIdentifier:
      return "bad_identifier";
  }
  return "unknown";
}

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

Unframed unframe(const std::string& line, bool require_checksum, std::size_t max_line_length) {
  Unframed u;
  const std::string s = trim(line);
  if (s.empty()) {
    u.error = FrameError::kEmpty;
    return u;
  }
  if (s.size() > max_line_length) {
    u.error = FrameError::kTooLong;
    return u;
  }
  if (s[0] != '$') {
    u.error = FrameError::kNoDollar;
    return u;
  }
  const auto star = s.find('*');
  std::string body = s.substr(1, star == std::string::npos ? std::string::npos : star - 1);
  for (char c : body) {
    const auto uc = static_cast<unsigned char>(c);
    if (uc < 0x20 || uc > 0x7E || c == '$') {
      u.error = FrameError::kBadCharacter;
      return u;
    }
  }
  if (star == std::string::npos) {
    if (require_checksum) {
      u.error = FrameError::kMissingChecksum;
      return u;
    }
    u.body = std::move(body);
    return u;
  }
  // Exactly two digits: neither device sends the 8-digit CRC-32 form on its host port.
  if (s.size() != star + 3) {
    u.error = FrameError::kBadChecksumField;
    return u;
  }
  const int hi = hexValue(s[star + 1]);
  const int lo = hexValue(s[star + 2]);
  if (hi < 0 || lo < 0) {
    u.error = FrameError::kBadChecksumField;
    return u;
  }
  if (static_cast<uint8_t>(hi * 16 + lo) != checksum(body)) {
    u.error = FrameError::kChecksumMismatch;
    return u;
  }
  u.had_checksum = true;
  u.body = std::move(body);
  return u;
}

std::string toHex(const uint8_t* data, std::size_t n) {
  static const char kDigits[] = "0123456789ABCDEF";
  std::string out;
  out.reserve(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    out.push_back(kDigits[data[i] >> 4]);
    out.push_back(kDigits[data[i] & 0x0f]);
  }
  return out;
}

std::string toHex(const std::vector<uint8_t>& data) {
  return toHex(data.data(), data.size());
}

bool fromHex(const std::string& hex, std::vector<uint8_t>* out) {
  if (hex.size() % 2 != 0) return false;
  out->clear();
  out->reserve(hex.size() / 2);
  for (std::size_t i = 0; i < hex.size(); i += 2) {
    const int hi = hexValue(hex[i]);
    const int lo = hexValue(hex[i + 1]);
    if (hi < 0 || lo < 0) return false;
    out->push_back(static_cast<uint8_t>(hi * 16 + lo));
  }
  return true;
}

}  // namespace marine_io
