#include "marine_io/json_writer.h"

#include <cmath>
#include <cstdio>

namespace marine_io {

std::string JsonObject::quote(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (u < 0x20 || u >= 0x7F) {
      // Escaping every non-ASCII byte keeps the output valid for input that is not UTF-8.
      char b[8];
      std::snprintf(b, sizeof(b), "\\u%04x", u);
      o += b;
    } else {
      o += c;
    }
  }
  return o + "\"";
}

void JsonObject::key(const std::string& k) {
  if (!body_.empty()) body_ += ",";
  body_ += quote(k) + ":";
}

JsonObject& JsonObject::add(const std::string& k, const std::string& v) {
  key(k);
  body_ += quote(v);
  return *this;
}

JsonObject& JsonObject::add(const std::string& k, const char* v) {
  return add(k, std::string(v));
}

JsonObject& JsonObject::add(const std::string& k, bool v) {
  key(k);
  body_ += v ? "true" : "false";
  return *this;
}

JsonObject& JsonObject::add(const std::string& k, int v) {
  return add(k, static_cast<long>(v));
}

JsonObject& JsonObject::add(const std::string& k, long v) {
  key(k);
  body_ += std::to_string(v);
  return *this;
}

JsonObject& JsonObject::add(const std::string& k, double v) {
  if (!std::isfinite(v)) return addNull(k);
  key(k);
  char b[40];
  std::snprintf(b, sizeof(b), "%.15g", v);
  body_ += b;
  return *this;
}

JsonObject& JsonObject::add(const std::string& k, const std::optional<double>& v) {
  return v ? add(k, *v) : addNull(k);
}

JsonObject& JsonObject::addFixed(const std::string& k, double v, int decimals) {
  if (!std::isfinite(v)) return addNull(k);
  key(k);
  char b[64];
  std::snprintf(b, sizeof(b), "%.*f", decimals, v);
  body_ += b;
  return *this;
}

JsonObject& JsonObject::addNull(const std::string& k) {
  key(k);
  body_ += "null";
  return *this;
}

JsonObject& JsonObject::addRaw(const std::string& k, const std::string& json) {
  key(k);
  body_ += json;
  return *this;
}

JsonObject& JsonObject::merge(const JsonObject& o) {
  if (o.body_.empty()) return *this;
  if (!body_.empty()) body_ += ",";
  body_ += o.body_;
  return *this;
}

}  // namespace marine_io
