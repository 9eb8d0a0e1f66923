/**
 * @file diagnostics.h
 * @brief The one builder of diagnostic_msgs::DiagnosticStatus for every package's glue.
 *
 * Key/value pairs were built by hand in each package, each formatting numbers its own way; one
 * builder gives every /diagnostics reader (rqt_robot_monitor, a log review script) the same
 * formats: integers in full, other numbers with 6 significant digits, flags as true/false.
 */
#pragma once

#include <diagnostic_msgs/DiagnosticArray.h>
#include <diagnostic_msgs/DiagnosticStatus.h>

#include <cstdint>
#include <string>
#include <type_traits>

namespace marine_io {

/** @return @p v as a /diagnostics value: 6 significant digits, "nan"/"inf" spelled out. */
std::string diagnosticNumber(double v);

class DiagnosticBuilder {
 public:
  /**
   * @param name status name, usually "<node name>: <part>" (a leading '/' is dropped, the form
   * diagnostic_aggregator analyzers match).
   * @param hardware_id the device or package the status speaks for.
   */
  DiagnosticBuilder(const std::string& name, const std::string& hardware_id);

  /** Sets the level (diagnostic_msgs::DiagnosticStatus::OK, WARN, ERROR, STALE) and message. */
  DiagnosticBuilder& level(uint8_t level, const std::string& message);
  /** Raises the level to @p level when it is above the current one, appending @p message. */
  DiagnosticBuilder& raise(uint8_t level, const std::string& message);

  DiagnosticBuilder& add(const std::string& key, const std::string& value);
  DiagnosticBuilder& add(const std::string& key, const char* value);
  DiagnosticBuilder& add(const std::string& key, bool value);
  DiagnosticBuilder& add(const std::string& key, double value);
  /** Integers in full (counters must not round to 6 digits). */
  template <typename T,
            typename std::enable_if<std::is_integral<T>::value && !std::is_same<T, bool>::value,
                                    int>::type = 0>
  DiagnosticBuilder& add(const std::string& key, T value) {
    return add(key, std::to_string(value));
  }

  uint8_t currentLevel() const { return status_.level; }
  const diagnostic_msgs::DiagnosticStatus& status() const { return status_; }

 private:
  diagnostic_msgs::DiagnosticStatus status_;
};

}  // namespace marine_io
