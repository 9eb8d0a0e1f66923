#include "marine_io/log_line.h"

#include <cstdio>

#include "marine_io/fields.h"

namespace marine_io {

LogLine parseLogLine(const std::string& line) {
  LogLine l;
  const std::string s = trim(line);
  if (s.empty()) return l;
  if (s[0] == '#') {
    l.kind = LogLine::Kind::kComment;
    l.text = s;
    return l;
  }
  if (s[0] < '0' || s[0] > '9') {
    l.kind = LogLine::Kind::kSentence;
    l.text = s;
    return l;
  }
  // A leading digit can only be a stamp: no sentence of either device starts with one.
  l.kind = LogLine::Kind::kBadStamp;
  l.text = s;
  const auto sp = s.find_first_of(" \t");
  if (sp == std::string::npos) return l;
  const auto t = parseDouble(s.substr(0, sp));
  const std::string rest = trim(s.substr(sp + 1));
  if (!t || *t < 0.0 || *t > kMaxStampSec || rest.empty()) return l;
  l.kind = LogLine::Kind::kSentence;
  l.stamp_s = *t;
  l.text = rest;
  return l;
}

std::string formatLogLine(double stamp_s, const std::string& sentence) {
  char ts[40];
  std::snprintf(ts, sizeof(ts), "%.6f ", stamp_s);
  return ts + sentence;
}

}  // namespace marine_io
