#include "can_tools/bound_plan.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "can_tools/dataset.h"

namespace can_tools {

namespace nc = can_nav::core;

namespace {

std::vector<std::string> splitLine(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string item;
  while (std::getline(ss, item, ',')) {
    while (!item.empty() && (item.back() == '\r' || item.back() == ' ')) item.pop_back();
    while (!item.empty() && item.front() == ' ') item.erase(0, 1);
    out.push_back(item);
  }
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// A path with its waypoints' arrival times.
struct Path {
  std::vector<Waypoint> w;
  std::vector<double> t;
  Path(const std::vector<Waypoint>& wps, double default_speed) : w(wps), t(wps.size(), 0.0) {
    for (size_t k = 1; k < w.size(); ++k) {
      const double speed = w[k].speed_mps > 0.0 ? w[k].speed_mps : default_speed;
      t[k] = t[k - 1] +
             std::hypot(w[k].north_m - w[k - 1].north_m, w[k].east_m - w[k - 1].east_m) / speed;
    }
  }
  // Position, the leg's heading (rad) and speed (m/s) at t; held at the last waypoint.
  void at(double time, double default_depth, double default_speed, double* n, double* e, double* d,
          double* heading, double* speed) const {
    size_t k = static_cast<size_t>(std::upper_bound(t.begin(), t.end(), time) - t.begin());
    k = std::clamp<size_t>(k, 1, w.size() - 1);
    const Waypoint &a = w[k - 1], &b = w[k];
    const double span = t[k] - t[k - 1];
    const double f = span > 0.0 ? std::clamp((time - t[k - 1]) / span, 0.0, 1.0) : 1.0;
    *n = a.north_m + f * (b.north_m - a.north_m);
    *e = a.east_m + f * (b.east_m - a.east_m);
    const double da = a.depth_m >= 0.0 ? a.depth_m : default_depth;
    const double db = b.depth_m >= 0.0 ? b.depth_m : default_depth;
    *d = da + f * (db - da);
    *heading = std::atan2(b.east_m - a.east_m, b.north_m - a.north_m);
    *speed = time >= t.back() ? 0.0 : (b.speed_mps > 0.0 ? b.speed_mps : default_speed);
  }
};

// The propeller speed whose steady surge is `speed` (rad/s): the steady speed grows with it.
double propellerFor(const nc::VehicleModel& model, double speed) {
  double lo = 0.0, hi = 1.0;
  while (nc::steadySurgeSpeed(model, hi) < speed && hi < 1e4) hi *= 2.0;
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    (nc::steadySurgeSpeed(model, mid) < speed ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

bool readWaypoints(const std::string& path, bool vehicle, std::vector<Waypoint>* waypoints,
                   std::string* error) {
  std::ifstream f(path);
  if (!f) {
    *error = "cannot read " + path;
    return false;
  }
  std::string line;
  if (!std::getline(f, line)) {
    *error = path + ": empty (a header north_m,east_m,... is needed)";
    return false;
  }
  const std::vector<std::string> header = splitLine(line);
  int in = -1, ie = -1, id = -1, is = -1;
  for (size_t i = 0; i < header.size(); ++i) {
    const std::string& c = header[i];
    const int idx = static_cast<int>(i);
    if (c == "north_m") {
      in = idx;
    } else if (c == "east_m") {
      ie = idx;
    } else if (c == "depth_m" && vehicle) {
      id = idx;
    } else if (c == "speed_mps") {
      is = idx;
    } else {
      *error = path + ": line 1: unknown column '" + c + "' (" +
               (vehicle ? "north_m,east_m[,depth_m][,speed_mps]" : "north_m,east_m[,speed_mps]") +
               ")";
      return false;
    }
  }
  if (in < 0 || ie < 0) {
    *error = path + ": line 1: north_m and east_m are required";
    return false;
  }
  std::vector<Waypoint> out;
  for (size_t n = 2; std::getline(f, line); ++n) {
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> v = splitLine(line);
    const std::string where = path + ": line " + std::to_string(n) + ": ";
    if (v.size() != header.size()) {
      *error = where + std::to_string(v.size()) + " fields, the header has " +
               std::to_string(header.size());
      return false;
    }
    double x[4] = {0.0, 0.0, -1.0, -1.0};
    const int cols[4] = {in, ie, id, is};
    for (int k = 0; k < 4; ++k) {
      if (cols[k] < 0) continue;
      const std::string& s = v[static_cast<size_t>(cols[k])];
      if (s.empty() && k >= 2) continue;  // optional value left to the default
      const auto r = parseNumber(s.data(), s.data() + s.size(), &x[k]);
      if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(x[k])) {
        *error = where + "'" + s + "' is not a finite number";
        return false;
      }
    }
    if (id >= 0 && !v[static_cast<size_t>(id)].empty() && x[2] < 0.0) {
      *error = where + "depth_m must not be negative";
      return false;
    }
    out.push_back(Waypoint{x[0], x[1], x[2], x[3]});
  }
  if (out.size() < 2) {
    *error = path + ": at least two waypoints are needed";
    return false;
  }
  *waypoints = std::move(out);
  return true;
}

bool planInput(const std::vector<Waypoint>& vehicle, const std::vector<Waypoint>& ship,
               const PlanOptions& opt, const nc::VehicleModel& model, bool dynamic_model,
               BoundInput* input, PlanTracks* tracks, std::string* error) {
  if (vehicle.size() < 2 || ship.size() < 2) {
    *error = "the vehicle and the ship need two waypoints each";
    return false;
  }
  if (!(opt.speed_mps > 0.0) || !(opt.ship_speed_mps > 0.0) || !(opt.cycle_s > 0.0) ||
      !(opt.sound_speed_mps > 0.0) || !(opt.sample_period_s > 0.0) ||
      !(opt.ship_fix_period_s > 0.0) || !(opt.depth_period_s > 0.0)) {
    *error = "speeds, the cycle, the sound speed and the periods must be positive";
    return false;
  }
  for (double s : opt.slots_s) {
    if (!(s >= 0.0 && s < opt.cycle_s)) {
      *error = "a TDMA slot must be within [0, cycle)";
      return false;
    }
  }
  const Path vp(vehicle, opt.speed_mps), sp(ship, opt.ship_speed_mps);
  const double t_end = vp.t.back();
  if (!(t_end > opt.sample_period_s)) {
    *error = "the vehicle's path is shorter than one sample period";
    return false;
  }
  BoundInput in;
  PlanTracks tr;
  std::map<double, Eigen::Matrix3d> damping_by_speed;
  for (double t = 0.0; t <= t_end + 1e-9; t += opt.sample_period_s) {
    BoundSample s;
    s.t = t;
    double speed;
    vp.at(t, opt.depth_m, opt.speed_mps, &s.north_m, &s.east_m, &s.depth_m, &s.heading_rad, &speed);
    s.surge_mps = speed;
    if (dynamic_model) {
      auto it = damping_by_speed.find(speed);
      if (it == damping_by_speed.end()) {
        const nc::VehicleInput vin{{{0.0, 0.0, 0.0, 0.0}}, propellerFor(model, speed)};
        const double att[3] = {0.0, 0.0, 0.0};
        const double nu[6] = {speed, 0.0, 0.0, 0.0, 0.0, 0.0};
        it = damping_by_speed.emplace(speed, modelDamping(model, att, nu, vin)).first;
      }
      s.damping = it->second;
    }
    s.depth = static_cast<int>(std::lround(opt.sample_period_s / opt.depth_period_s));
    in.samples.push_back(s);
    in.output_times.push_back(t);
    double sn, se, sd, sh, ss;
    sp.at(t, 0.0, opt.ship_speed_mps, &sn, &se, &sd, &sh, &ss);
    tr.t.push_back(t);
    tr.vehicle_n.push_back(s.north_m);
    tr.vehicle_e.push_back(s.east_m);
    tr.ship_n.push_back(sn);
    tr.ship_e.push_back(se);
  }
  for (double t = 0.0; t <= t_end; t += opt.ship_fix_period_s) in.ship_fix_times.push_back(t);
  for (double cycle = 0.0; cycle <= t_end; cycle += opt.cycle_s) {
    for (double slot : opt.slots_s) {
      BoundRange r;
      r.tol = cycle + slot;
      double sn, se, sd, sh, ss, vn, ve, vd, vh, vs;
      sp.at(r.tol, 0.0, opt.ship_speed_mps, &sn, &se, &sd, &sh, &ss);
      r.ship_north_m = sn;
      r.ship_east_m = se;
      r.ship_depth_m = opt.ship_depth_m;
      r.ship_vn_mps = ss * std::cos(sh);
      r.ship_ve_mps = ss * std::sin(sh);
      // The time of flight to where the vehicle is then (it moves a metre or two meanwhile).
      vp.at(r.tol, opt.depth_m, opt.speed_mps, &vn, &ve, &vd, &vh, &vs);
      const double slant = std::sqrt((vn - sn) * (vn - sn) + (ve - se) * (ve - se) +
                                     (vd - r.ship_depth_m) * (vd - r.ship_depth_m));
      r.toa = r.tol + slant / opt.sound_speed_mps;
      if (r.toa > t_end) continue;
      in.ranges.push_back(r);
    }
  }
  std::sort(in.ranges.begin(), in.ranges.end(),
            [](const BoundRange& a, const BoundRange& b) { return a.toa < b.toa; });
  *input = std::move(in);
  if (tracks) *tracks = std::move(tr);
  return true;
}

}  // namespace can_tools
