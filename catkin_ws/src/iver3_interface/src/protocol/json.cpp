#include "iver3_interface/protocol/json.h"

#include "marine_io/json_writer.h"

namespace iver3_interface {
namespace protocol {

using marine_io::JsonObject;

namespace {
std::optional<double> deg(const std::optional<double>& rad) {
  if (!rad) return std::nullopt;
  return *rad * kRadToDeg;
}

struct Renderer {
  JsonObject* j;
  void operator()(const std::monostate&) const {}
  void operator()(const Osi& m) const {
    std::string fins = "[";
    for (int i = 0; i < 4; ++i) fins += (i ? "," : "") + std::to_string(m.fins_raw[i]);
    j->addRaw("fins_raw", fins + "]");
    j->add("motor_raw", static_cast<int>(m.motor_raw));
    j->add("mode", m.mode).add("next_wp", m.next_wp);
    j->add("lat_deg", m.lat_deg).add("lon_deg", m.lon_deg).add("speed_mps", m.speed_mps);
    j->add("dist_to_wp_m", m.dist_to_wp_m).add("error", m.error);
    j->add("altitude_m", m.altitude_m).add("park_time_s", m.park_time_s);
    j->add("magdec_deg", deg(m.magdec_rad)).add("mission", m.mission);
    j->add("mission_time", m.mission_time);
    j->add("heading_deg", m.heading_rad * kRadToDeg).add("depth_m", m.depth_m);
    j->add("battery_pct", m.battery_pct);
    if (m.srp_active) {
      j->add("srp_active", *m.srp_active);
    } else {
      j->addRaw("srp_active", "null");
    }
  }
  void operator()(const Compass& m) const {
    j->add("heading_deg", m.heading_rad * kRadToDeg).add("pitch_deg", m.pitch_rad * kRadToDeg);
    j->add("roll_deg", m.roll_rad * kRadToDeg).add("temp_c", m.temp_c).add("depth_m", m.depth_m);
  }
  void operator()(const Ack& m) const {
    j->add("msg_type", m.msg_type).add("status", m.status).add("err_num", m.err_num);
    j->add("msg_name", ackTypeName(m.msg_type));
    j->add("err_text", m.status == 0 && m.err_num == 0 ? "no error" : ackErrorName(m.err_num));
  }
  void operator()(const Opi& m) const {
    j->add("battery_pct", m.battery_pct).add("capacity_wh", m.capacity_wh);
    j->add("power_w", m.power_w).add("voltage_v", m.voltage_v).add("current_a", m.current_a);
    j->add("time_s", m.time_s).add("state", std::string(1, m.state)).add("leak", m.leak);
  }
  void operator()(const Gprmc& m) const {
    j->add("valid", m.valid).add("utc_sec", m.utc_s).add("lat_deg", m.lat_deg);
    j->add("lon_deg", m.lon_deg).add("speed_mps", m.speed_mps);
    j->add("track_deg", deg(m.track_rad)).add("magvar_deg", deg(m.magvar_rad));
  }
  void operator()(const OsdRequest& m) const {
    j->add("gps", m.gps).add("compass", m.compass).add("state", m.state).add("power", m.power);
    j->add("ysi", m.ysi).add("dvl", m.dvl);
  }
  void operator()(const OmsCommand& m) const {
    j->add("heading_deg", m.heading_rad * kRadToDeg).add("depth_m", m.depth_m);
    j->add("max_pitch_deg", m.max_pitch_rad * kRadToDeg).add("speed_mps", m.speed_mps);
    j->add("timeout_s", m.timeout_s);
  }
  void operator()(const OmpCommand& m) const {
    std::string fins = "[";
    for (int i = 0; i < 4; ++i) fins += (i ? "," : "") + std::to_string(m.fins_raw[i]);
    j->addRaw("fins_raw", fins + "]");
    j->add("motor_raw", static_cast<int>(m.motor_raw)).add("field2", m.field2);
    j->add("timeout_s", m.timeout_s);
  }
  void operator()(const OjwCommand& m) const { j->add("waypoint", m.waypoint); }
  void operator()(const OmwCommand& m) const {
    j->add("stop", m.stop).add("clear", m.clear);
    if (m.stop) return;
    j->add("lat_deg", m.lat_deg).add("lon_deg", m.lon_deg).add("depth1_m", m.depth1_m);
    j->add("depth2_m", m.depth2_m).add("max_pitch_deg", m.max_pitch_rad * kRadToDeg);
    j->add("speed_mps", m.speed_mps).add("park_time_s", m.park_time_s).add("sensors", m.sensors);
  }
  void operator()(const OmstartCommand& m) const {
    j->add("ignore_gps", m.ignore_gps).add("ignore_sounder", m.ignore_sounder);
    j->add("ignore_pressure_cal", m.ignore_pressure_cal).add("mission_type", m.mission_type);
    j->add("mission_name", m.mission_name).add("srp_name", m.srp_name);
  }
  void operator()(const OmstopCommand& m) const { j->add("flag", m.flag); }
  void operator()(const OposCommand& m) const {
    j->add("lat_deg", m.lat_deg).add("lon_deg", m.lon_deg).add("speed_mps", m.speed_mps);
    j->add("conductivity", m.conductivity).add("temperature_c", m.temperature_c);
  }
};
}  // namespace

std::string toJson(const ParseResult& r, const std::optional<double>& stamp_s) {
  JsonObject j;
  j.add("ok", r.ok);
  if (stamp_s) j.add("t", *stamp_s);
  if (r.type != SentenceType::kUnknown) j.add("sentence", sentenceTypeName(r.type));
  if (!r.ok) {
    j.add("error", r.error);
    return j.str();
  }
  std::visit(Renderer{&j}, r.data);
  return j.str();
}

std::string toJson(const UvcLogSample& s) {
  JsonObject j;
  j.add("ok", true).add("sentence", "UVCLOG").add("t", s.stamp_s);
  j.add("lat_deg", s.lat_deg).add("lon_deg", s.lon_deg);
  j.add("heading_deg", deg(s.heading_rad)).add("pitch_deg", deg(s.pitch_rad));
  j.add("roll_deg", deg(s.roll_rad)).add("depth_m", s.depth_m).add("altitude_m", s.altitude_m);
  j.add("speed_mps", s.speed_mps).add("fin_pitch_r", s.fin_pitch_r);
  j.add("fin_pitch_l", s.fin_pitch_l).add("fin_yaw_t", s.fin_yaw_t).add("fin_yaw_b", s.fin_yaw_b);
  j.add("motor_cmd", s.motor_cmd).add("vehicle_state", s.vehicle_state);
  j.add("error", s.error_state);
  return j.str();
}

}  // namespace protocol
}  // namespace iver3_interface
