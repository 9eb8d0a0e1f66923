/**
 * @file json_writer.h
 * @brief A one-line JSON object writer for the decode_log tools (ROS-free).
 *
 * The output is always valid JSON whatever the input bytes: strings are escaped (every control
 * and non-ASCII byte as \u00XX), and NaN or infinity are written as null, never as a number.
 */
#pragma once

#include <optional>
#include <string>

namespace marine_io {

/** Builds one flat or nested JSON object; keys come out in insertion order. */
class JsonObject {
 public:
  JsonObject& add(const std::string& key, const std::string& value);
  JsonObject& add(const std::string& key, const char* value);
  JsonObject& add(const std::string& key, bool value);
  JsonObject& add(const std::string& key, int value);
  JsonObject& add(const std::string& key, long value);
  /** Shortest form that round-trips 15 significant digits; non-finite values are null. */
  JsonObject& add(const std::string& key, double value);
  /** An empty optional is null. */
  JsonObject& add(const std::string& key, const std::optional<double>& value);
  /** @p value with exactly @p decimals decimals (times, positions); non-finite is null. */
  JsonObject& addFixed(const std::string& key, double value, int decimals);
  JsonObject& addNull(const std::string& key);
  /** Insert pre-rendered JSON (an array or object) as the value. */
  JsonObject& addRaw(const std::string& key, const std::string& json);
  /** Append every member of @p other, after the members already here. */
  JsonObject& merge(const JsonObject& other);

  bool empty() const { return body_.empty(); }
  /** @return "{...}" */
  std::string str() const { return "{" + body_ + "}"; }

  /** @return @p s as a quoted, escaped JSON string. */
  static std::string quote(const std::string& s);

 private:
  void key(const std::string& k);
  std::string body_;
};

}  // namespace marine_io
