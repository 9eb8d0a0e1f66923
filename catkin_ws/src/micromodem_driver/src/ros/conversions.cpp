#include "micromodem_driver/ros/conversions.h"

#include <cmath>
#include <utility>

#include "marine_io/ros/diagnostics.h"
#include "marine_io/ros/time.h"

namespace micromodem_driver {

can_msgs::OwttRange toMsg(const protocol::OwttResult& r, const std::string& frame_id) {
  can_msgs::OwttRange m;
  m.header.stamp = marine_io::toRosTimeOr(r.toa_s);
  m.header.frame_id = frame_id;
  m.tol = marine_io::toRosTimeOr(r.tol_s);
  m.toa = marine_io::toRosTimeOr(r.toa_s);
  m.src = static_cast<uint8_t>(r.src);
  m.dest = static_cast<uint8_t>(r.dest == 0 ? 255 : r.dest);
  m.travel_time = r.travel_time_s;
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

protocol::ShipFix fromNavSatFix(const sensor_msgs::NavSatFix& f, double receive_s) {
  protocol::ShipFix s;
  s.lat_deg = f.latitude;
  s.lon_deg = f.longitude;
  s.stamp_s = f.header.stamp.isZero() ? receive_s : f.header.stamp.toSec();
  s.valid = f.status.status >= sensor_msgs::NavSatStatus::STATUS_FIX && std::isfinite(f.latitude) &&
            std::isfinite(f.longitude) && std::fabs(f.latitude) <= 90.0 &&
            std::fabs(f.longitude) <= 180.0;
  return s;
}

can_msgs::ModemData toMsg(const protocol::UplinkFrame& f, const std::string& frame_id) {
  auto m =
      marine_io::stampedMessage<can_msgs::ModemData>(marine_io::toRosTimeOr(f.host_s), frame_id);
  m.src = f.src;
  m.dest = f.dest;
  m.rate = f.rate;
  m.data = f.data;
  return m;
}

protocol::UplinkPayload fromModemData(const can_msgs::ModemData& m, double receive_s) {
  protocol::UplinkPayload p;
  p.data = m.data;
  p.stamp_s = m.header.stamp.isZero() ? receive_s : m.header.stamp.toSec();
  return p;
}

diagnostic_msgs::DiagnosticStatus toDiagnostic(const DiagInput& in) {
  using diagnostic_msgs::DiagnosticStatus;
  marine_io::DiagnosticBuilder d(in.name, "micromodem");
  const auto& e = in.engine;
  const double toa_age = e.last_toa_host_s > 0.0 ? in.now_s - e.last_toa_host_s : -1.0;
  if (!in.link.connected && !in.link.finished) {
    d.level(DiagnosticStatus::ERROR, "modem link down");
  } else if (in.vehicle && (toa_age < 0.0 || toa_age > in.toa_age_warn_s)) {
    d.level(DiagnosticStatus::WARN, "no recent TOA");
  } else {
    d.level(DiagnosticStatus::OK, "ok");
  }
  d.add("connected", in.link.connected);
  d.add("reconnects", in.link.disconnects);
  d.add("rx_lines", e.rx_lines);
  d.add("tx_lines", e.tx_lines);
  d.add("checksum_errors", e.checksum_errors);
  d.add("frame_errors",
        e.frame_errors + in.link.framer.overflow_lines + in.link.framer.restarted_lines);
  d.add("garbage_bytes", in.link.framer.garbage_bytes);
  d.add("parse_errors", e.parse_errors);
  for (const auto& r : e.parse_error_reasons) d.add("parse_error/" + r.first, r.second);
  const std::pair<const char*, uint64_t> counters[] = {
      {"unknown_sentences", e.unknown_sentences},
      {"can_tx", e.can_tx},
      {"can_rx", e.can_rx},
      {"can_crc_errors", e.can_crc_errors},
      {"can_other_errors", e.can_other_errors},
      {"can_wrong_src", e.can_wrong_src},
      {"modem_bad_crc", e.modem_bad_crc},
      {"packet_timeouts", e.packet_timeouts},
      {"ranges", e.ranges},
      {"rejected_clock_mode", e.rejected_clock},
      {"rejected_clock_never_synced", e.rejected_clock_never_synced},
      {"rejected_clock_stale", e.rejected_clock_stale},
      {"ranges_clock_degraded", e.ranges_clock_degraded},
      {"rejected_other", e.rejected_other},
      {"tol_mismatch", e.tol_mismatch},
      {"modem_errors", e.modem_errors},
      {"modem_reboots", e.reboots},
      {"uplink_tx", e.uplink_tx},
      {"uplink_none", e.uplink_none},
      {"uplink_stale", e.uplink_stale},
      {"uplink_too_big", e.uplink_too_big},
      {"uplink_rx", e.uplink_rx},
      {"uplink_empty", e.uplink_empty},
      {"uplink_foreign", e.uplink_foreign},
      {"uplink_bad", e.uplink_bad},
  };
  for (const auto& c : counters) d.add(c.first, c.second);
  d.add("clock_mode", e.last_clock_mode);
  // Diagnostic keys keep their published names (log review scripts read them).
  d.add("last_toa_age_sec", toa_age);
  d.add("modem_clock_skew_sec", e.modem_clock_skew_s);
  // -1 = never seen PPS-synced (as last_toa_age_sec).
  d.add("clock_sync_age_sec", e.clock_last_sync_s > 0.0 ? in.now_s - e.clock_last_sync_s : -1.0);
  for (const auto& s : e.sender_clock_last_sync_s) {
    d.add("sender_clock_sync_age_sec/" + std::to_string(s.first), in.now_s - s.second);
  }
  d.add("tdma_slots_fired", in.tdma.fired);
  d.add("tdma_resyncs", in.tdma.resyncs);
  d.add("sound_speed_mps", in.sound_speed_mps);
  d.add("firmware", e.firmware);
  return d.status();
}

}  // namespace micromodem_driver
