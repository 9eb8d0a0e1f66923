#include "can_tools/bound_dive.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "can_nav/core/local_frame.h"

namespace can_tools {

namespace nc = can_nav::core;

bool readBoundTrack(const std::string& path, BoundTrack* track, std::string* error) {
  Table t;
  if (!readCsv(path, {"t", "north_m", "east_m", "depth_m", "u_mps", "v_mps"}, &t, error))
    return false;
  BoundTrack out;
  out.t = t.col("t");
  out.north_m = t.col("north_m");
  out.east_m = t.col("east_m");
  out.depth_m = t.col("depth_m");
  out.u_mps = t.col("u_mps");
  out.v_mps = t.col("v_mps");
  const auto has = [&](const char* c) {
    return std::find(t.columns.begin(), t.columns.end(), c) != t.columns.end();
  };
  out.w_mps = has("w_mps") ? t.col("w_mps") : std::vector<double>(t.rows(), 0.0);
  if (has("var_north_m2") && has("var_east_m2")) {
    out.var_north_m2 = t.col("var_north_m2");
    out.var_east_m2 = t.col("var_east_m2");
  }
  *track = std::move(out);
  return true;
}

BoundTrack boundTrackFromRun(const RunResult& run) {
  BoundTrack out;
  for (const EstimateRow& r : run.rows) {
    out.t.push_back(r.t);
    out.north_m.push_back(r.north_m);
    out.east_m.push_back(r.east_m);
    out.depth_m.push_back(r.depth_m);
    out.u_mps.push_back(r.u);
    out.v_mps.push_back(r.v);
    out.w_mps.push_back(r.w);
    out.var_north_m2.push_back(r.var_n);
    out.var_east_m2.push_back(r.var_e);
  }
  return out;
}

bool readAcceptedRanges(const std::string& path, std::vector<double>* toa, std::string* error) {
  std::ifstream f(path);
  if (!f) {
    *error = "cannot read " + path;
    return false;
  }
  std::string line;
  if (!std::getline(f, line) || line.rfind("t,sensor,accepted", 0) != 0) {
    *error = path + ": line 1 is not innovations.csv's header (t,sensor,accepted,...)";
    return false;
  }
  toa->clear();
  for (size_t n = 2; std::getline(f, line); ++n) {
    if (line.empty() || line == "\r") continue;
    std::stringstream ss(line);
    std::string t, sensor, accepted;
    double value = 0.0;
    if (!std::getline(ss, t, ',') || !std::getline(ss, sensor, ',') ||
        !std::getline(ss, accepted, ',') ||
        parseNumber(t.data(), t.data() + t.size(), &value).ec != std::errc() ||
        !std::isfinite(value)) {
      *error = path + ": line " + std::to_string(n) + " is malformed";
      return false;
    }
    if (sensor == "range" && accepted == "1") toa->push_back(value);
  }
  std::sort(toa->begin(), toa->end());
  return true;
}

std::vector<double> acceptedRanges(const RunResult& run) {
  std::vector<double> toa;
  for (const InnovationRow& r : run.innovations)
    if (r.sensor == "range" && r.accepted) toa.push_back(r.t);
  std::sort(toa.begin(), toa.end());
  return toa;
}

std::string mostProbableHypothesis(const RunResult& run) {
  if (run.rows.empty() || run.hypotheses.size() < 2) return "";
  const std::vector<double>& w = run.rows.back().hypothesis_weights;
  if (w.size() != run.hypotheses.size()) return "";
  return run.hypotheses[static_cast<size_t>(std::max_element(w.begin(), w.end()) - w.begin())];
}

bool mostProbableHypothesis(const std::string& path, std::string* name, std::string* error) {
  Table t;
  if (!readCsv(path, {"t"}, &t, error)) return false;
  name->clear();
  double best = -1.0;
  const std::string prefix = "weight_";
  for (const std::string& c : t.columns) {
    if (c.rfind(prefix, 0) != 0 || t.rows() == 0) continue;
    const double w = t.col(c).back();
    if (w > best) {
      best = w;
      *name = c.substr(prefix.size());
    }
  }
  return true;
}

namespace {

bool contains(const std::vector<double>& sorted, double t, double tol) {
  const auto it = std::lower_bound(sorted.begin(), sorted.end(), t - tol);
  return it != sorted.end() && *it <= t + tol;
}

// Linear interpolation of a sorted series, held at its ends.
double interp(const std::vector<double>& t, const std::vector<double>& y, double x) {
  if (t.empty()) return 0.0;
  if (x <= t.front()) return y.front();
  if (x >= t.back()) return y.back();
  const size_t k = static_cast<size_t>(std::upper_bound(t.begin(), t.end(), x) - t.begin());
  const double w = (x - t[k - 1]) / (t[k] - t[k - 1]);
  return y[k - 1] + w * (y[k] - y[k - 1]);
}

// Counts of a sorted series' times in (a, b].
int countIn(const std::vector<double>& t, double a, double b) {
  return static_cast<int>(std::upper_bound(t.begin(), t.end(), b) -
                          std::upper_bound(t.begin(), t.end(), a));
}

}  // namespace

bool boundInputFromDive(const Dive& dive, const BoundTrack& track,
                        const std::vector<double>* accepted, const nc::VehicleModel& model,
                        const nc::NavParams& params, BoundInput* input, BoundSelection* selection,
                        std::string* error) {
  if (track.t.size() < 2) {
    *error = "the track has fewer than two rows";
    return false;
  }
  if (dive.ahrs.rows() == 0 || dive.depth.rows() == 0) {
    *error = dive.dir + ": the bound needs the AHRS heading and the depth";
    return false;
  }
  const nc::LocalFrame frame(dive.meta.origin_lat_deg, dive.meta.origin_lon_deg);
  BoundInput in;
  BoundSelection sel;
  const auto &h_t = dive.ahrs.col("t"), &h_head = dive.ahrs.col("heading_rad"),
             &h_roll = dive.ahrs.col("roll_rad"), &h_pitch = dive.ahrs.col("pitch_rad");
  const auto &d_t = dive.depth.col("t"), &d_d = dive.depth.col("depth_m");
  const bool has_act = dive.actuators.rows() > 0;
  static const std::vector<double> kNone;
  const std::vector<double>& g_t = dive.vehicle_gps.rows() ? dive.vehicle_gps.col("t") : kNone;
  const std::vector<double>& v_t = params.use_dvl && dive.has_dvl() ? dive.dvl.col("t") : kNone;
  for (size_t i = 0; i < track.t.size(); ++i) {
    BoundSample s;
    s.t = track.t[i];
    s.north_m = track.north_m[i];
    s.east_m = track.east_m[i];
    s.depth_m = interp(d_t, d_d, s.t);
    const size_t h = holdIndex(h_t, s.t);
    s.heading_rad = h_head[h];
    s.roll_rad = h_roll[h];
    s.pitch_rad = h_pitch[h];
    // The velocity over ground stands for the one through the water: the linearization point
    // of the heading, depth and range-rate terms only.
    s.surge_mps = track.u_mps[i];
    s.sway_mps = track.v_mps[i];
    s.heave_mps = track.w_mps[i];
    if (params.dynamic_model && has_act) {
      const size_t a = holdIndex(dive.actuators.col("t"), s.t);
      nc::VehicleInput vin;
      vin.fin = {{dive.actuators.col("fin_top_rad")[a], dive.actuators.col("fin_bottom_rad")[a],
                  dive.actuators.col("fin_port_rad")[a], dive.actuators.col("fin_stbd_rad")[a]}};
      vin.prop_speed = dive.actuators.col("prop_rad_s")[a];
      const double att[3] = {h_roll[h], h_pitch[h], h_head[h]};
      const double nu[6] = {s.surge_mps, s.sway_mps, s.heave_mps, 0.0, 0.0, 0.0};
      s.damping = modelDamping(model, att, nu, vin);
    }
    const double before = i > 0 ? track.t[i - 1] : -1e300;
    if (s.depth_m < params.surface_depth) s.gps = countIn(g_t, before, s.t);
    s.dvl = countIn(v_t, before, s.t);
    s.depth = countIn(d_t, before, s.t);
    in.samples.push_back(s);
  }
  const double t0 = track.t.front(), t1 = track.t.back();
  for (double t = std::ceil(t0); t <= t1; t += 1.0)
    if (interp(d_t, d_d, t) > params.surface_depth) in.output_times.push_back(t);

  // The ship's fixes, for its filter and its velocity at each TOL.
  std::vector<double> s_n, s_e;
  if (dive.ship_gps.rows() > 0) {
    in.ship_fix_times = dive.ship_gps.col("t");
    for (size_t i = 0; i < dive.ship_gps.rows(); ++i) {
      const Eigen::Vector3d p =
          frame.toNed(dive.ship_gps.col("lat_deg")[i], dive.ship_gps.col("lon_deg")[i]);
      s_n.push_back(p(0));
      s_e.push_back(p(1));
    }
  }
  const auto shipVelocity = [&](double t, double* vn, double* ve) {
    *vn = *ve = 0.0;
    const std::vector<double>& st = in.ship_fix_times;
    if (st.size() < 2) return;
    const double a = std::max(st.front(), t - 2.0), b = std::min(st.back(), t + 2.0);
    if (b - a < 0.5) return;
    *vn = (interp(st, s_n, b) - interp(st, s_n, a)) / (b - a);
    *ve = (interp(st, s_e, b) - interp(st, s_e, a)) / (b - a);
  };

  const Table& o = dive.owtt;
  sel.ranges_in_dive = static_cast<int>(o.rows());
  const double gate = std::sqrt(params.gate_range);
  for (size_t i = 0; i < o.rows(); ++i) {
    BoundRange r;
    r.toa = o.col("toa")[i];
    r.tol = o.col("tol")[i];
    if (r.toa < t0 || r.toa > t1) {
      ++sel.ranges_outside;
      continue;
    }
    const Eigen::Vector3d p = frame.toNed(o.col("ship_lat_deg")[i], o.col("ship_lon_deg")[i]);
    r.ship_north_m = p(0);
    r.ship_east_m = p(1);
    r.ship_depth_m = o.col("ship_depth_m")[i];
    r.range_rate_mps = o.col("range_rate_mps")[i];
    r.has_range_rate = params.use_range_rate;
    shipVelocity(r.tol, &r.ship_vn_mps, &r.ship_ve_mps);
    bool use = true;
    if (accepted) {
      use = contains(*accepted, r.toa, 1e-3);
    } else {
      const double n = interp(track.t, track.north_m, r.toa) - r.ship_north_m;
      const double e = interp(track.t, track.east_m, r.toa) - r.ship_east_m;
      const double dz = interp(d_t, d_d, r.toa) - r.ship_depth_m;
      const double slant = std::sqrt(n * n + e * e + dz * dz);
      double var =
          params.sigma_range * params.sigma_range + params.sigma_ship_gps * params.sigma_ship_gps;
      if (!track.var_north_m2.empty() && slant > 0.0) {
        var += (n * n * interp(track.t, track.var_north_m2, r.toa) +
                e * e * interp(track.t, track.var_east_m2, r.toa)) /
               (slant * slant);
      }
      const double measured = o.col("travel_time_s")[i] * dive.meta.sound_speed_mps;
      use = std::abs(measured - slant) <= gate * std::sqrt(var);
    }
    if (!use) {
      ++sel.ranges_refused;
      continue;
    }
    in.ranges.push_back(r);
    ++sel.ranges_used;
  }
  std::sort(in.ranges.begin(), in.ranges.end(),
            [](const BoundRange& a, const BoundRange& b) { return a.toa < b.toa; });
  *input = std::move(in);
  if (selection) *selection = sel;
  return true;
}

}  // namespace can_tools
