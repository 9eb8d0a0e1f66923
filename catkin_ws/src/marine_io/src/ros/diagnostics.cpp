#include "marine_io/ros/diagnostics.h"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace marine_io {

std::string diagnosticNumber(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

DiagnosticBuilder::DiagnosticBuilder(const std::string& name, const std::string& hardware_id) {
  status_.name = !name.empty() && name[0] == '/' ? name.substr(1) : name;
  status_.hardware_id = hardware_id;
  status_.level = diagnostic_msgs::DiagnosticStatus::OK;
}

DiagnosticBuilder& DiagnosticBuilder::level(uint8_t level, const std::string& message) {
  status_.level = level;
  status_.message = message;
  return *this;
}

DiagnosticBuilder& DiagnosticBuilder::raise(uint8_t level, const std::string& message) {
  if (level > status_.level) status_.level = level;
  if (!message.empty()) {
    status_.message = status_.message.empty() ? message : status_.message + "; " + message;
  }
  return *this;
}

DiagnosticBuilder& DiagnosticBuilder::add(const std::string& key, const std::string& value) {
  diagnostic_msgs::KeyValue kv;
  kv.key = key;
  kv.value = value;
  status_.values.push_back(kv);
  return *this;
}

DiagnosticBuilder& DiagnosticBuilder::add(const std::string& key, const char* value) {
  return add(key, std::string(value ? value : ""));
}

DiagnosticBuilder& DiagnosticBuilder::add(const std::string& key, bool value) {
  return add(key, std::string(value ? "true" : "false"));
}

DiagnosticBuilder& DiagnosticBuilder::add(const std::string& key, double value) {
  return add(key, diagnosticNumber(value));
}

}  // namespace marine_io
