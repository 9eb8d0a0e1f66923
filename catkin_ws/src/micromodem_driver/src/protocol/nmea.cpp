#include "micromodem_driver/protocol/nmea.h"

#include <cctype>
#include <cstdio>

namespace micromodem_driver {
namespace protocol {

const char* frameErrorName(FrameError e) {
  switch (e) {
    case FrameError::kNone:
      return "ok";
    case FrameError::kEmpty:
      return "empty line";
    case FrameError::kNoStart:
      return "no leading $";
    case FrameError::kBadChecksum:
      return "bad checksum";
    case FrameError::kNoChecksum:
      return "missing checksum";
    case FrameError::kMalformed:
      return "malformed sentence";
    case FrameError::kOversize:
      return "line too long";
    case FrameError::kBinaryGarbage:
      return "binary garbage";
  }
  return "unknown";
}

uint8_t nmeaChecksum(const std::string& body) {
  uint8_t cs = 0;
  for (char c : body) cs ^= static_cast<uint8_t>(c);
  return cs;
}

namespace {

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

std::string trim(const std::string& s) {
  std::size_t b = 0;
  std::size_t e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

}  // namespace

FrameError parseNmea(const std::string& raw, NmeaSentence* out, bool require_checksum) {
  const std::string line = trim(raw);
  if (line.empty()) return FrameError::kEmpty;
  for (char c : line) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u < 0x20 || u > 0x7e) return FrameError::kBinaryGarbage;
  }
  if (line[0] != '$') return FrameError::kNoStart;
  std::string body;
  const std::size_t star = line.find('*');
  bool had_cs = false;
  if (star != std::string::npos) {
    // Exactly two hex digits: the modem never sends the 8-digit CRC-32 form on the host port.
    if (line.size() != star + 3) return FrameError::kMalformed;
    const int hi = hexValue(line[star + 1]);
    const int lo = hexValue(line[star + 2]);
    if (hi < 0 || lo < 0) return FrameError::kMalformed;
    body = line.substr(1, star - 1);
    if (nmeaChecksum(body) != static_cast<uint8_t>(hi * 16 + lo)) return FrameError::kBadChecksum;
    had_cs = true;
  } else {
    if (require_checksum) return FrameError::kNoChecksum;
    body = line.substr(1);
  }
  if (body.find('$') != std::string::npos) return FrameError::kMalformed;
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = body.find(',', start);
    if (comma == std::string::npos) {
      parts.push_back(body.substr(start));
      break;
    }
    parts.push_back(body.substr(start, comma - start));
    start = comma + 1;
  }
  const std::string& ident = parts[0];
  // Identifiers are talker (2) + type (>= 3); WHOI uses only upper-case letters.
  if (ident.size() < 5 || ident.size() > 8) return FrameError::kMalformed;
  for (char c : ident) {
    if (!std::isupper(static_cast<unsigned char>(c))) return FrameError::kMalformed;
  }
  out->talker = ident.substr(0, 2);
  out->type = ident.substr(2);
  out->fields.assign(parts.begin() + 1, parts.end());
  out->had_checksum = had_cs;
  return FrameError::kNone;
}

std::string buildNmea(const std::string& id, const std::vector<std::string>& fields) {
  std::string body = id;
  for (const auto& f : fields) {
    body += ',';
    body += f;
  }
  char cs[4];
  std::snprintf(cs, sizeof(cs), "%02X", nmeaChecksum(body));
  return "$" + body + "*" + cs;
}

void LineFramer::feed(const char* data, std::size_t n, std::vector<std::string>* lines) {
  stats_.bytes += n;
  for (std::size_t i = 0; i < n; ++i) {
    const char c = data[i];
    if (c == '\r' || c == '\n') {
      finishLine(lines);
      continue;
    }
    if (c == '$' && !buf_.empty()) {
      // A new sentence started before the old one ended: the old one is a fragment.
      ++stats_.partial;
      buf_.clear();
      overflow_ = false;
      garbage_ = false;
    }
    const unsigned char u = static_cast<unsigned char>(c);
    if (u < 0x20 || u > 0x7e) garbage_ = true;
    if (overflow_) continue;
    if (buf_.size() >= max_len_) {
      overflow_ = true;
      buf_.clear();
      continue;
    }
    buf_.push_back(c);
  }
}

void LineFramer::finishLine(std::vector<std::string>* lines) {
  if (overflow_) {
    ++stats_.oversize;
  } else if (garbage_) {
    ++stats_.binary_garbage;
  } else if (!buf_.empty()) {
    ++stats_.lines;
    lines->push_back(buf_);
  }
  buf_.clear();
  overflow_ = false;
  garbage_ = false;
}

void LineFramer::reset() {
  buf_.clear();
  overflow_ = false;
  garbage_ = false;
}

}  // namespace protocol
}  // namespace micromodem_driver
