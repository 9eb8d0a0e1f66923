#include "can_nav/ros/nav_diagnostics.h"

#include <iomanip>
#include <sstream>
#include <utility>

#include <marine_io/ros/diagnostics.h>

namespace can_nav {
namespace ros_glue {
diagnostic_msgs::DiagnosticStatus filterDiagnostics(const FilterReport& r) {
  using diagnostic_msgs::DiagnosticStatus;
  marine_io::DiagnosticBuilder filter(r.node_name + ": filter", "can_nav");
  if (r.diverged) {
    filter.level(DiagnosticStatus::ERROR, "diverged: range NIS window mean " +
                                              marine_io::diagnosticNumber(r.range_nis_window_mean));
  } else if (!r.initialized) {
    filter.level(DiagnosticStatus::WARN, "not initialized (needs attitude, depth and a GPS fix)");
  } else {
    filter.level(DiagnosticStatus::OK, "ok");
  }
  filter.add("estimator", r.estimator);
  filter.add("filter_time", r.filter_time);
  // Counters, in full. inputs_refiltered: inputs of any kind that came after later-stamped ones
  // and were re-filtered in time order. ship_manoeuvres: turns, starts and stops of the ship its
  // fixes showed, each re-filtering up to max_input_delay. clock_second_repairs: TOAs whose whole
  // second came from a wrong host clock, moved back to their real TOA. *_skipped: outputs and
  // markers not published because they were not finite.
  const std::pair<const char*, uint64_t> counters[] = {
      {"ranges_used", r.ranges_used},
      {"ranges_rejected", r.ranges_rejected},
      {"ranges_fused_late", r.ranges_fused_late},
      {"inputs_refiltered", r.inputs_refiltered},
      {"ship_manoeuvres", r.ship_manoeuvres},
      {"clock_second_repairs", r.clock_second_repairs},
      {"resets", r.resets},
      {"nan_outputs_skipped", r.nan_outputs},
      {"queue_dropped", r.queue_dropped},
      {"nan_markers_skipped", r.nan_markers},
      {"range_circles_without_clone", r.range_circles_without_clone},
  };
  for (const auto& c : counters) filter.add(c.first, c.second);
  // How far the sound speed the ranges use seems off (0.01: ranges 1 % long), and how sure.
  filter.add("range_scale", r.range_scale);
  filter.add("range_scale_sigma", r.range_scale_sigma);
  filter.add("sound_speed_source", r.sound_speed_source);
  filter.add("range_nis_window_mean", r.range_nis_window_mean);
  filter.add("diverged", r.diverged);
  // The current hypotheses' posterior probabilities, e.g. "changing 0.04 steady 0.95 none 0.01"
  // (one filter: "single 1").
  std::ostringstream hypotheses;
  for (size_t i = 0; i < r.hypothesis_names.size() && i < r.hypothesis_weights.size(); ++i)
    hypotheses << (i ? " " : "") << r.hypothesis_names[i] << " " << std::setprecision(3)
               << r.hypothesis_weights[i];
  filter.add("current_hypotheses", hypotheses.str());
  // Wall time from a range's arrival in the subscriber callback to the first ~odom that
  // includes it, over the last ranges.
  const double ms = 1000.0;
  filter.add("range_to_odom_latency_p50_ms", ms * r.latency_p50);
  filter.add("range_to_odom_latency_p99_ms", ms * r.latency_p99);
  filter.add("range_to_odom_latency_max_ms", ms * r.latency_max);
  filter.add("range_to_odom_latency_window", r.latency_window);
  filter.add("range_to_odom_latency_count", r.latency_count);
  for (const auto& kv : r.rejections) filter.add("rejected/" + kv.first, kv.second);
  return filter.status();
}

diagnostic_msgs::DiagnosticStatus inputDiagnostics(const std::string& node_name,
                                                   const std::string& input,
                                                   const std::string& topic, uint64_t count,
                                                   double rate, double age, double last_stamp,
                                                   bool required, double timeout) {
  const bool seen = age >= 0.0;
  const bool stale = !seen || age > timeout;
  marine_io::DiagnosticBuilder s(node_name + ": input " + input, "can_nav");
  s.level(required && stale ? diagnostic_msgs::DiagnosticStatus::WARN
                            : diagnostic_msgs::DiagnosticStatus::OK,
          !seen ? "no messages" : (stale ? "stale" : "ok"));
  s.add("topic", topic);
  s.add("count", count);
  s.add("rate_hz", rate);
  s.add("age_wall_s", age);
  s.add("last_stamp", last_stamp);
  return s.status();
}

}  // namespace ros_glue
}  // namespace can_nav
