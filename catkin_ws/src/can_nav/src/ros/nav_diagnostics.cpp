#include "can_nav/ros/nav_diagnostics.h"

#include <iomanip>
#include <sstream>

namespace can_nav {
namespace ros_glue {
namespace {

// "can_nav: filter", the usual diagnostic_aggregator form, without the leading slash.
std::string prefixOf(const std::string& name) {
  return name.empty() || name[0] != '/' ? name : name.substr(1);
}

void add(diagnostic_msgs::DiagnosticStatus* s, const std::string& k, const std::string& v) {
  diagnostic_msgs::KeyValue e;
  e.key = k;
  e.value = v;
  s->values.push_back(e);
}

std::string num(double v) {
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

}  // namespace

diagnostic_msgs::DiagnosticStatus filterDiagnostics(const FilterReport& r) {
  diagnostic_msgs::DiagnosticStatus filter;
  filter.name = prefixOf(r.node_name) + ": filter";
  filter.hardware_id = "can_nav";
  if (r.diverged) {
    filter.level = diagnostic_msgs::DiagnosticStatus::ERROR;
    filter.message = "diverged: range NIS window mean " + num(r.range_nis_window_mean);
  } else if (!r.initialized) {
    filter.level = diagnostic_msgs::DiagnosticStatus::WARN;
    filter.message = "not initialized (needs attitude, depth and a GPS fix)";
  } else {
    filter.level = diagnostic_msgs::DiagnosticStatus::OK;
    filter.message = "ok";
  }
  add(&filter, "estimator", r.estimator);
  add(&filter, "filter_time", num(r.filter_time));
  add(&filter, "ranges_used", std::to_string(r.ranges_used));
  add(&filter, "ranges_rejected", std::to_string(r.ranges_rejected));
  add(&filter, "ranges_fused_late", std::to_string(r.ranges_fused_late));
  // Inputs of any kind that came after later-stamped ones and were re-filtered in time order.
  add(&filter, "inputs_refiltered", std::to_string(r.inputs_refiltered));
  // Turns, starts and stops of the ship its fixes showed; each re-filters up to max_input_delay.
  add(&filter, "ship_manoeuvres", std::to_string(r.ship_manoeuvres));
  // A TOA whose whole second came from a wrong host clock: moved back to its real TOA.
  add(&filter, "clock_second_repairs", std::to_string(r.clock_second_repairs));
  // How far the sound speed the ranges use seems off (0.01: ranges 1 % long), and how sure.
  add(&filter, "range_scale", num(r.range_scale));
  add(&filter, "range_scale_sigma", num(r.range_scale_sigma));
  add(&filter, "sound_speed_source", r.sound_speed_source);
  add(&filter, "range_nis_window_mean", num(r.range_nis_window_mean));
  add(&filter, "diverged", r.diverged ? "true" : "false");
  // The current hypotheses' posterior probabilities, e.g. "changing 0.04 steady 0.95 none 0.01"
  // (one filter: "single 1").
  std::ostringstream hypotheses;
  for (size_t i = 0; i < r.hypothesis_names.size() && i < r.hypothesis_weights.size(); ++i)
    hypotheses << (i ? " " : "") << r.hypothesis_names[i] << " " << std::setprecision(3)
               << r.hypothesis_weights[i];
  add(&filter, "current_hypotheses", hypotheses.str());
  add(&filter, "resets", std::to_string(r.resets));
  add(&filter, "nan_outputs_skipped", std::to_string(r.nan_outputs));
  add(&filter, "queue_dropped", std::to_string(r.queue_dropped));
  // Wall time from a range's arrival in the subscriber callback to the first ~odom that
  // includes it, over the last ranges.
  const double ms = 1000.0;
  add(&filter, "range_to_odom_latency_p50_ms", num(ms * r.latency_p50));
  add(&filter, "range_to_odom_latency_p99_ms", num(ms * r.latency_p99));
  add(&filter, "range_to_odom_latency_max_ms", num(ms * r.latency_max));
  add(&filter, "range_to_odom_latency_window", std::to_string(r.latency_window));
  add(&filter, "range_to_odom_latency_count", std::to_string(r.latency_count));
  add(&filter, "nan_markers_skipped", std::to_string(r.nan_markers));
  add(&filter, "range_circles_without_clone", std::to_string(r.range_circles_without_clone));
  for (const auto& kv : r.rejections)
    add(&filter, "rejected/" + kv.first, std::to_string(kv.second));
  return filter;
}

diagnostic_msgs::DiagnosticStatus inputDiagnostics(const std::string& node_name,
                                                   const std::string& input,
                                                   const std::string& topic, uint64_t count,
                                                   double rate, double age, double last_stamp,
                                                   bool required, double timeout) {
  diagnostic_msgs::DiagnosticStatus s;
  s.name = prefixOf(node_name) + ": input " + input;
  s.hardware_id = "can_nav";
  const bool seen = age >= 0.0;
  const bool stale = !seen || age > timeout;
  s.level = required && stale ? diagnostic_msgs::DiagnosticStatus::WARN
                              : diagnostic_msgs::DiagnosticStatus::OK;
  s.message = !seen ? "no messages" : (stale ? "stale" : "ok");
  add(&s, "topic", topic);
  add(&s, "count", std::to_string(count));
  add(&s, "rate_hz", num(rate));
  add(&s, "age_wall_s", num(age));
  add(&s, "last_stamp", num(last_stamp));
  return s;
}

}  // namespace ros_glue
}  // namespace can_nav
