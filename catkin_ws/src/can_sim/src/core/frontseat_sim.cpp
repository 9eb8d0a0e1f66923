#include "can_sim/core/frontseat_sim.h"

#include <algorithm>
#include <cmath>

namespace can_sim {
namespace frontseat {

namespace {
constexpr double kEarthRadiusM = 6378137.0;
}  // namespace

FrontseatSim::FrontseatSim(const SimConfig& cfg, std::unique_ptr<VehicleModel> model)
    : cfg_(cfg), model_(std::move(model)), waypoints_(cfg.mission) {}

std::string FrontseatSim::ack(int type, int status, int err) {
  if (status == 0) {
    ++counters_.acks_ok;
  } else {
    ++counters_.acks_error;
  }
  return protocol::serialize(protocol::Ack{type, status, err, {}}, cfg_.proto);
}

void FrontseatSim::toNorthEast(double lat, double lon, double* n, double* e) const {
  // Flat earth about the origin: plenty for a few km of simulated mission.
  *n = (lat - cfg_.origin_lat_deg) * kDegToRad * kEarthRadiusM;
  *e = (lon - cfg_.origin_lon_deg) * kDegToRad * kEarthRadiusM *
       std::cos(cfg_.origin_lat_deg * kDegToRad);
}

std::pair<double, double> FrontseatSim::latLon() const {
  const auto& s = model_->state();
  const double lat = cfg_.origin_lat_deg + s.north_m / kEarthRadiusM * kRadToDeg;
  const double lon =
      cfg_.origin_lon_deg +
      s.east_m / (kEarthRadiusM * std::cos(cfg_.origin_lat_deg * kDegToRad)) * kRadToDeg;
  return {lat, lon};
}

protocol::Osi FrontseatSim::makeOsi() const {
  const auto& s = model_->state();
  protocol::Osi o;
  for (int i = 0; i < 4; ++i)
    o.fins_raw[i] = finRadToCounts(cfg_.calibration, i, act_.fins_rad[i], nullptr);
  o.motor_raw = motorRadPerSecToCounts(cfg_.calibration, act_.prop_radps, nullptr);
  o.mode = mode_;
  o.next_wp = static_cast<int>(wp_);
  const auto ll = latLon();
  o.lat_deg = ll.first;
  o.lon_deg = ll.second;
  o.speed_mps = std::max(0.0, s.u_mps);
  if (mission_running_ && wp_ < waypoints_.size()) {
    double n, e;
    toNorthEast(waypoints_[wp_].lat_deg, waypoints_[wp_].lon_deg, &n, &e);
    o.dist_to_wp_m = std::hypot(n - s.north_m, e - s.east_m);
  }
  o.error = error_;
  o.altitude_m = model_->altitudeM();
  o.park_time_s = 0.0;
  o.magdec_rad = cfg_.magdec_rad;
  o.mission = mission_running_ ? cfg_.mission_name : "";
  o.heading_rad = s.heading_rad;
  o.depth_m = s.depth_m;
  o.battery_pct = 90.0;
  o.srp_active = "0";
  return o;
}

std::vector<std::string> FrontseatSim::handleLine(const std::string& line, double now) {
  using namespace protocol;
  std::vector<std::string> out;
  ++counters_.lines;
  const ParseResult r = parseLine(line, cfg_.proto);
  if (!r.ok) {
    ++counters_.bad_lines;
    // A known command with bad values gets its documented error ACK; garbage gets nothing.
    static const std::pair<SentenceType, int> kBadValueErr[] = {
        {SentenceType::kOms, 20},  {SentenceType::kOmp, 21},    {SentenceType::kOjw, 19},
        {SentenceType::kOsd, 27},  {SentenceType::kOmstop, 28}, {SentenceType::kOmstart, 30},
        {SentenceType::kOpos, 18}, {SentenceType::kOmw, 36}};
    for (const auto& k : kBadValueErr) {
      if (k.first == r.type) out.push_back(ack(ackTypeOf(r.type), 1, k.second));
    }
    return out;
  }
  ++counters_.received[r.type];
  const auto& s = model_->state();
  if (const auto* osd = std::get_if<OsdRequest>(&r.data)) {
    if (osd->gps) {
      Gprmc g;
      g.utc_s = now;
      // GPS only at the surface, as on the vehicle.
      g.valid = s.depth_m < 0.3;
      if (g.valid) {
        const auto ll = latLon();
        g.lat_deg = ll.first;
        g.lon_deg = ll.second;
        g.speed_mps = std::max(0.0, s.u_mps);
        g.track_rad = s.heading_rad;
      }
      out.push_back(serialize(g, cfg_.proto));
    }
    if (osd->state) out.push_back(serialize(makeOsi(), cfg_.proto));
    if (osd->power) {
      Opi p;
      p.battery_pct = 90.0;
      p.capacity_wh = 540.0;
      p.power_w = -40.0;
      p.voltage_v = 28.0;
      p.current_a = -1.4;
      p.time_s = 10 * 3600.0;
      out.push_back(serialize(p, cfg_.proto));
    }
    if (osd->compass) {
      Compass c;
      c.heading_rad = wrapTwoPi(s.heading_rad - cfg_.magdec_rad);
      c.pitch_rad = s.pitch_rad;
      c.roll_rad = s.roll_rad;
      c.temp_c = 15.0;
      c.depth_m = s.depth_m;
      out.push_back(serialize(c, cfg_.proto));
    }
    out.push_back(ack(8, 0, 0));
    return out;
  }
  if (const auto* oms = std::get_if<OmsCommand>(&r.data)) {
    if (oms->depth_m > cfg_.max_depth_m || oms->depth_m < 0) {
      out.push_back(ack(9, 1, 20));
      return out;
    }
    oms_goal_ = Goal{oms->heading_rad, oms->depth_m, oms->speed_mps, oms->max_pitch_rad};
    backseat_until_s_ = now + oms->timeout_s;
    mode_ = "N";
    out.push_back(ack(9, 0, 0));
    return out;
  }
  if (const auto* omp = std::get_if<OmpCommand>(&r.data)) {
    for (int i = 0; i < 4; ++i) {
      omp_input_.fins_rad[i] =
          std::clamp(finCountsToRad(cfg_.calibration, i, omp->fins_raw[i]),
                     -cfg_.calibration.max_fin_rad, cfg_.calibration.max_fin_rad);
    }
    omp_input_.prop_radps = motorCountsToRadPerSec(cfg_.calibration, omp->motor_raw);
    backseat_until_s_ = now + omp->timeout_s;
    mode_ = "A";
    out.push_back(ack(10, 0, 0));
    return out;
  }
  if (const auto* start = std::get_if<OmstartCommand>(&r.data)) {
    if (start->mission_name != cfg_.mission_name || waypoints_.empty()) {
      out.push_back(ack(3, 1, 1));
      return out;
    }
    mission_running_ = true;
    wp_ = 0;
    error_ = "N";
    mode_ = "W";
    out.push_back(ack(3, 0, 0));
    return out;
  }
  if (std::get_if<OmstopCommand>(&r.data)) {
    mission_running_ = false;
    mode_ = "S";
    out.push_back(ack(1, 0, 0));
    return out;
  }
  if (const auto* jw = std::get_if<OjwCommand>(&r.data)) {
    if (static_cast<std::size_t>(jw->waypoint) >= waypoints_.size()) {
      out.push_back(ack(7, 1, 19));
      return out;
    }
    wp_ = static_cast<std::size_t>(jw->waypoint);
    out.push_back(ack(7, 0, 0));
    return out;
  }
  if (const auto* mw = std::get_if<OmwCommand>(&r.data)) {
    if (mw->stop) {
      waypoints_.clear();
      mission_running_ = false;
      mode_ = "S";
    } else {
      if (mw->clear) {
        waypoints_.clear();
        wp_ = 0;
      }
      waypoints_.push_back(SimWaypoint{mw->lat_deg, mw->lon_deg, mw->depth1_m, mw->speed_mps});
    }
    out.push_back(ack(16, 0, 0));
    return out;
  }
  if (const auto* pos = std::get_if<OposCommand>(&r.data)) {
    VehicleState st = model_->state();
    toNorthEast(pos->lat_deg, pos->lon_deg, &st.north_m, &st.east_m);
    model_->reset(st);
    out.push_back(ack(6, 0, 0));
    return out;
  }
  // UVC-side sentences sent to the UVC (echo or misrouted): ignore.
  ++counters_.bad_lines;
  return out;
}

ActuatorInput FrontseatSim::autopilot(const Goal& g, double dt) {
  const auto& s = model_->state();
  const double fin_max = cfg_.calibration.max_fin_rad;
  ActuatorInput a;
  const double e_h = wrapPi(g.heading_rad - s.heading_rad);
  const double rudder =
      std::clamp(cfg_.heading_kp * e_h - cfg_.heading_kd * s.r_radps, -fin_max, fin_max);
  const double max_pitch = g.max_pitch_rad > 0 ? g.max_pitch_rad : cfg_.default_max_pitch_rad;
  // Deeper goal -> nose down -> negative pitch set-point.
  const double pitch_sp =
      std::clamp(-cfg_.depth_kp * (g.depth_m - s.depth_m), -max_pitch, max_pitch);
  // Positive elevator pitches the nose down, so pitch above its set-point needs positive fin.
  const double elevator = std::clamp(
      cfg_.pitch_kp * (s.pitch_rad - pitch_sp) + cfg_.pitch_kd * s.q_radps, -fin_max, fin_max);
  a.fins_rad = {{rudder, rudder, elevator, elevator}};
  const double e_u = g.speed_mps - s.u_mps;
  speed_integral_radps_ = std::clamp(speed_integral_radps_ + cfg_.speed_ki * e_u * dt,
                                     -cfg_.speed_i_max_radps, cfg_.speed_i_max_radps);
  // The motor saturates where its calibration table ends; an absurd $OMS speed (the parser
  // accepts any non-negative value) must not spin the modelled propeller beyond it.
  const double max_prop = std::max(0.0, motorCountsToRadPerSec(cfg_.calibration, 255));
  a.prop_radps = std::clamp(
      cfg_.speed_ff * g.speed_mps + cfg_.speed_kp * e_u + speed_integral_radps_, 0.0, max_prop);
  return a;
}

void FrontseatSim::step(double dt, double now) {
  now_s_ = now;
  if ((mode_ == "N" || mode_ == "A") && now > backseat_until_s_) {
    // Backseat timeout expired: fall back to the mission, or stop.
    mode_ = mission_running_ ? "W" : "S";
  }
  const auto& s = model_->state();
  if (s.depth_m > cfg_.max_depth_m) {
    error_ = "Sed";
    mission_running_ = false;
    mode_ = "S";
  }
  const bool flying = mode_ == "N" || (mode_ == "W" && mission_running_);
  // A stale integral would kick the next set-point after a stop or direct control.
  if (!flying) speed_integral_radps_ = 0.0;
  if (mode_ == "N") {
    act_ = autopilot(oms_goal_, dt);
  } else if (mode_ == "A") {
    act_ = omp_input_;
  } else if (mode_ == "W" && mission_running_ && wp_ < waypoints_.size()) {
    const SimWaypoint& w = waypoints_[wp_];
    double n, e;
    toNorthEast(w.lat_deg, w.lon_deg, &n, &e);
    const double dn = n - s.north_m, de = e - s.east_m;
    if (std::hypot(dn, de) < cfg_.waypoint_radius_m) {
      ++wp_;
      if (wp_ >= waypoints_.size()) {
        mission_running_ = false;
        mode_ = "S";
      }
    }
    Goal g;
    g.heading_rad = wrapTwoPi(std::atan2(de, dn));
    g.depth_m = w.depth_m;
    g.speed_mps = w.speed_mps;
    g.max_pitch_rad = cfg_.default_max_pitch_rad;
    act_ = mode_ == "W" ? autopilot(g, dt) : ActuatorInput();
  } else {
    act_ = ActuatorInput();
  }
  model_->step(act_, dt);
}

}  // namespace frontseat
}  // namespace can_sim
