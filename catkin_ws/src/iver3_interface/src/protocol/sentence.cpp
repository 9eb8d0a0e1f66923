#include "iver3_interface/protocol/sentence.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace iver3_interface {
namespace protocol {

uint8_t checksum(const std::string& body) {
  uint8_t cs = 0;
  for (char c : body) cs ^= static_cast<uint8_t>(c);
  return cs;
}

std::string frame(const std::string& body) {
  char tail[8];
  std::snprintf(tail, sizeof(tail), "*%02X\r\n", checksum(body));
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
  }
  return "unknown";
}

namespace {
int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}
}  // namespace

std::string trim(const std::string& s) {
  const char* ws = " \t\r\n";
  const auto b = s.find_first_not_of(ws);
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(ws);
  return s.substr(b, e - b + 1);
}

Unframed unframe(const std::string& line, bool require_checksum) {
  Unframed u;
  const std::string s = trim(line);
  if (s.empty()) {
    u.error = FrameError::kEmpty;
    return u;
  }
  if (s.size() > kMaxLineLength) {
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

std::vector<std::string> splitFields(const std::string& body, char sep) {
  std::vector<std::string> out;
  std::string::size_type start = 0;
  while (true) {
    const auto pos = body.find(sep, start);
    if (pos == std::string::npos) {
      out.push_back(body.substr(start));
      break;
    }
    out.push_back(body.substr(start, pos - start));
    start = pos + 1;
  }
  return out;
}

std::optional<double> parseDouble(const std::string& s) {
  if (s.empty() || s.size() > 64) return std::nullopt;
  // strtod accepts "nan", "inf" and hex floats; the UVC sends none of these, so reject them.
  for (char c : s) {
    if (!((c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E')) {
      return std::nullopt;
    }
  }
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<long> parseInt(const std::string& s) {
  if (s.empty() || s.size() > 20) return std::nullopt;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (!((c >= '0' && c <= '9') || (i == 0 && (c == '-' || c == '+')))) return std::nullopt;
  }
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (end != s.c_str() + s.size() || errno == ERANGE) return std::nullopt;
  return v;
}

std::string splitTimestamped(const std::string& line, std::optional<double>* stamp_sec) {
  stamp_sec->reset();
  const std::string s = trim(line);
  const auto sp = s.find_first_of(" \t");
  if (sp == std::string::npos || s.empty() || s[0] == '$') return s;
  auto t = parseDouble(s.substr(0, sp));
  if (!t) return s;
  *stamp_sec = *t;
  return trim(s.substr(sp + 1));
}

void LineFramer::push(const char* data, std::size_t n, std::vector<std::string>* out) {
  for (std::size_t i = 0; i < n; ++i) {
    const char c = data[i];
    if (c == '$') {
      if (in_line_ && !buf_.empty() && !overflow_) ++restarted_lines_;
      buf_.assign(1, c);
      in_line_ = true;
      overflow_ = false;
      continue;
    }
    if (!in_line_) {
      if (c != '\r' && c != '\n') ++garbage_bytes_;
      continue;
    }
    if (c == '\r' || c == '\n') {
      if (overflow_) {
        ++overflow_lines_;
      } else {
        out->push_back(buf_);
      }
      buf_.clear();
      in_line_ = false;
      overflow_ = false;
      continue;
    }
    if (overflow_) continue;
    if (buf_.size() >= kMaxLineLength) {
      overflow_ = true;
      buf_.clear();
      continue;
    }
    buf_.push_back(c);
  }
}

}  // namespace protocol
}  // namespace iver3_interface
