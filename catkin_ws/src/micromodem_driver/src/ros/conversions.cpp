#include "micromodem_driver/ros/conversions.h"

#include <cmath>
#include <sstream>

namespace micromodem_driver {

ros::Time toRosTime(double sec) {
  if (!std::isfinite(sec) || sec <= 0.0 || sec > 4294967295.0) return ros::Time(0);
  ros::Time t;
  t.fromSec(sec);
  return t;
}

double toSec(const ros::Time& t) {
  return t.toSec();
}

can_msgs::OwttRange toMsg(const protocol::OwttResult& r, const std::string& frame_id) {
  can_msgs::OwttRange m;
  m.header.stamp = toRosTime(r.toa_sec);
  m.header.frame_id = frame_id;
  m.tol = toRosTime(r.tol_sec);
  m.toa = toRosTime(r.toa_sec);
  m.src = static_cast<uint8_t>(r.src);
  m.dest = static_cast<uint8_t>(r.dest == 0 ? 255 : r.dest);
  m.travel_time = r.travel_time_sec;
  m.sound_speed = r.sound_speed_mps;
  m.range = r.range_m;
  m.range_variance = r.range_variance;
  m.range_rate = r.range_rate_mps;
  m.range_rate_variance = r.range_rate_variance;
  m.range_rate_valid = r.range_rate_valid;
  m.ship_latitude = r.ship_lat_deg;
  m.ship_longitude = r.ship_lon_deg;
  m.ship_depth = r.ship_depth_m;  // positive down, as in the message definition
  m.ship_position_valid = r.ship_position_valid;
  m.clock_mode = static_cast<uint8_t>(r.clock_mode < 0 ? 0 : r.clock_mode);
  return m;
}

bool allFinite(const can_msgs::OwttRange& m) {
  for (double v : {m.travel_time, m.sound_speed, m.range, m.range_variance, m.range_rate,
                   m.range_rate_variance, m.ship_latitude, m.ship_longitude, m.ship_depth}) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

protocol::ShipFix fromNavSatFix(const sensor_msgs::NavSatFix& f, double receive_sec) {
  protocol::ShipFix s;
  s.lat_deg = f.latitude;
  s.lon_deg = f.longitude;
  s.stamp_sec = f.header.stamp.isZero() ? receive_sec : f.header.stamp.toSec();
  s.valid = f.status.status >= sensor_msgs::NavSatStatus::STATUS_FIX && std::isfinite(f.latitude) &&
            std::isfinite(f.longitude) && std::fabs(f.latitude) <= 90.0 &&
            std::fabs(f.longitude) <= 180.0;
  return s;
}

namespace {
void kv(diagnostic_msgs::DiagnosticStatus* d, const std::string& k, const std::string& v) {
  diagnostic_msgs::KeyValue p;
  p.key = k;
  p.value = v;
  d->values.push_back(p);
}
template <typename T>
void kvn(diagnostic_msgs::DiagnosticStatus* d, const std::string& k, T v) {
  std::ostringstream o;
  o << v;
  kv(d, k, o.str());
}
}  // namespace

diagnostic_msgs::DiagnosticStatus toDiagnostic(const DiagInput& in) {
  diagnostic_msgs::DiagnosticStatus d;
  d.name = in.name;
  d.hardware_id = "micromodem";
  const auto& e = in.engine;
  const double toa_age = e.last_toa_host_sec > 0.0 ? in.now_sec - e.last_toa_host_sec : -1.0;
  if (!in.link.connected && !in.link.finished) {
    d.level = diagnostic_msgs::DiagnosticStatus::ERROR;
    d.message = "modem link down";
  } else if (in.vehicle && (toa_age < 0.0 || toa_age > in.toa_age_warn_sec)) {
    d.level = diagnostic_msgs::DiagnosticStatus::WARN;
    d.message = "no recent TOA";
  } else {
    d.level = diagnostic_msgs::DiagnosticStatus::OK;
    d.message = "ok";
  }
  kvn(&d, "connected", in.link.connected);
  kvn(&d, "reconnects", in.link.disconnects);
  kvn(&d, "rx_lines", e.rx_lines);
  kvn(&d, "tx_lines", e.tx_lines);
  kvn(&d, "checksum_errors", e.checksum_errors);
  kvn(&d, "frame_errors",
      e.frame_errors + in.link.framer.overflow_lines + in.link.framer.restarted_lines);
  kvn(&d, "garbage_bytes", in.link.framer.garbage_bytes);
  kvn(&d, "parse_errors", e.parse_errors);
  for (const auto& r : e.parse_error_reasons) kvn(&d, "parse_error/" + r.first, r.second);
  kvn(&d, "unknown_sentences", e.unknown_sentences);
  kvn(&d, "can_tx", e.can_tx);
  kvn(&d, "can_rx", e.can_rx);
  kvn(&d, "can_crc_errors", e.can_crc_errors);
  kvn(&d, "can_other_errors", e.can_other_errors);
  kvn(&d, "can_wrong_src", e.can_wrong_src);
  kvn(&d, "modem_bad_crc", e.modem_bad_crc);
  kvn(&d, "packet_timeouts", e.packet_timeouts);
  kvn(&d, "ranges", e.ranges);
  kvn(&d, "rejected_clock_mode", e.rejected_clock);
  kvn(&d, "rejected_clock_never_synced", e.rejected_clock_never_synced);
  kvn(&d, "rejected_clock_stale", e.rejected_clock_stale);
  kvn(&d, "ranges_clock_degraded", e.ranges_clock_degraded);
  kvn(&d, "rejected_other", e.rejected_other);
  kvn(&d, "tol_mismatch", e.tol_mismatch);
  kvn(&d, "modem_errors", e.modem_errors);
  kvn(&d, "modem_reboots", e.reboots);
  kvn(&d, "clock_mode", e.last_clock_mode);
  kvn(&d, "last_toa_age_sec", toa_age);
  kvn(&d, "modem_clock_skew_sec", e.modem_clock_skew_sec);
  // -1 = never seen PPS-synced (as last_toa_age_sec).
  kvn(&d, "clock_sync_age_sec",
      e.clock_last_sync_sec > 0.0 ? in.now_sec - e.clock_last_sync_sec : -1.0);
  for (const auto& s : e.sender_clock_last_sync_sec) {
    kvn(&d, "sender_clock_sync_age_sec/" + std::to_string(s.first), in.now_sec - s.second);
  }
  kvn(&d, "tdma_slots_fired", in.tdma.fired);
  kvn(&d, "tdma_resyncs", in.tdma.resyncs);
  kvn(&d, "sound_speed_mps", in.sound_speed_mps);
  kv(&d, "firmware", e.firmware);
  return d;
}

}  // namespace micromodem_driver
