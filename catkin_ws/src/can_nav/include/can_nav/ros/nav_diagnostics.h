#pragma once

/// @file
/// The can_nav node's /diagnostics entries, built from plain numbers so that tests can check
/// them without a roscore: one "<node>: filter" status (level, message, counters, the current
/// hypotheses' weights, range -> odometry latency, every rejection by reason) and one
/// "<node>: input <name>" status per input topic (rate, wall age, staleness).

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <diagnostic_msgs/DiagnosticStatus.h>

namespace can_nav {
namespace ros_glue {

/// What the filter status reports. Times UTC epoch (s); latencies wall (s).
struct FilterReport {
  std::string node_name;  ///< the node's or nodelet's name; a leading '/' is dropped
  std::string estimator;
  bool initialized = false, diverged = false;
  double filter_time = 0.0;
  uint64_t ranges_used = 0, ranges_rejected = 0, ranges_fused_late = 0, inputs_refiltered = 0;
  uint64_t ship_manoeuvres = 0;       ///< seen so far (NavParams::ship_manoeuvre_detection)
  uint64_t clock_second_repairs = 0;  ///< ranges whose TOA second was wrong, repaired
  /// The ranges' scale error and its 1-sigma (unitless; Estimate::range_scale), and where the
  /// sound speed comes from ("ranges" or a profile's source).
  double range_scale = 0.0, range_scale_sigma = 0.0;
  std::string sound_speed_source;
  double range_nis_window_mean = 0.0;  ///< 1 when consistent
  std::vector<std::string> hypothesis_names;
  std::vector<double> hypothesis_weights;  ///< same order, summing to 1
  uint64_t resets = 0, nan_outputs = 0, queue_dropped = 0, nan_markers = 0;
  uint64_t range_circles_without_clone = 0;
  double latency_p50 = 0.0, latency_p99 = 0.0, latency_max = 0.0;  ///< (s)
  size_t latency_window = 0;
  uint64_t latency_count = 0;
  std::map<std::string, uint64_t> rejections;  ///< "reason:sensor" -> count
};

/// ERROR when diverged, WARN before initialization, else OK; every field as a key/value.
diagnostic_msgs::DiagnosticStatus filterDiagnostics(const FilterReport& r);

/// One input topic's status: WARN when `required` and no message came within `timeout` (s,
/// wall). @param age wall time since the last message (s), < 0 when none came; @param rate
/// messages per wall second since the last report (Hz); @param last_stamp its UTC stamp (s).
diagnostic_msgs::DiagnosticStatus inputDiagnostics(const std::string& node_name,
                                                   const std::string& input,
                                                   const std::string& topic, uint64_t count,
                                                   double rate, double age, double last_stamp,
                                                   bool required, double timeout);

}  // namespace ros_glue
}  // namespace can_nav
