#include "can_tools/evaluation.h"

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <thread>

#include "can_nav/config_io.h"
#include "can_nav/core/geometry.h"
#include "can_nav/core/local_frame.h"
#include "can_nav/core/navigator_bank.h"
#include "can_nav/core/observations.h"
#include "can_nav/core/rts_recorder.h"

namespace can_tools {

namespace nc = can_nav::core;

namespace {

// A time-ordered stream over one table, fed to the navigator in chunks.
struct Stream {
  const Table* table = nullptr;
  const std::vector<double>* time = nullptr;
  size_t next = 0;
  bool done() const { return !table || next >= table->rows(); }
  double nextTime() const {
    return done() ? std::numeric_limits<double>::infinity() : (*time)[next];
  }
};

}  // namespace

namespace {
bool runDiveImpl(const Dive& dive, const nc::NavParams& params, const nc::VehicleModel& model,
                 double output_period, RunResult* result,
                 std::vector<std::vector<nc::RtsSnapshot>>* rts,
                 std::vector<nc::StateLayout>* rts_layout, std::vector<double>* rts_weights,
                 std::string* error, const ProgressFn& progress) {
  nc::NavigatorBank nav(params, model);
  if (rts) nav.enableRtsRecording(output_period);
  if (!nav.configError().empty()) {
    *error = "configuration: " + nav.configError();
    return false;
  }
  if (params.use_dvl && !dive.has_dvl()) {
    *error = nc::variantName(params.variant) + " needs vehicle_dvl.csv";
    return false;
  }
  // readDive checked the profile; one the filter still refuses is counted in its rejections
  // ("bad_profile:range") and the ranges keep meta.json's speed.
  if (!dive.sound_speed_profile.depth_m.empty()) nav.setSoundSpeedProfile(dive.sound_speed_profile);
  RunResult r;
  r.estimator = nc::variantName(params.variant);
  for (int i = 0; i < nav.size(); ++i) r.hypotheses.push_back(nav.hypothesisName(i));
  const nc::LocalFrame frame(dive.meta.origin_lat_deg, dive.meta.origin_lon_deg);

  nav.setUpdateCallback([&](const nc::UpdateRecord& rec) {
    using nc::Sensor;
    if (rec.sensor == Sensor::kRange || rec.sensor == Sensor::kRangeRate ||
        rec.sensor == Sensor::kRangeRateAtToa || rec.sensor == Sensor::kVehicleGps ||
        rec.sensor == Sensor::kShipGps) {
      InnovationRow row;
      row.t = rec.time;
      row.sensor = nc::sensorName(rec.sensor);
      row.accepted = rec.accepted;
      row.reason = rec.reason;
      row.nis = rec.nis;
      for (int i = 0; i < std::min<int>(2, static_cast<int>(rec.innovation.size())); ++i) {
        row.innovation[i] = rec.innovation(i);
        if (i < rec.innovation_variance.size())
          row.sigma[i] = std::sqrt(std::max(0.0, rec.innovation_variance(i)));
      }
      r.innovations.push_back(row);
    }
    if (rec.sensor != Sensor::kRange || !rec.accepted) return;
    // Inside the update: the reporting member's state right after this range (the other
    // members of a bank may not have reached it yet).
    const nc::Estimate e = nav.best().estimate();
    AcousticFix f;
    f.t = rec.time;
    f.north_m = e.position(0);
    f.east_m = e.position(1);
    f.cov = e.position_cov.topLeftCorner<2, 2>();
    f.ship_n = e.ship(0);
    f.ship_e = e.ship(1);
    r.fixes.push_back(f);
  });

  // Precompute columns once; the loop below only indexes them.
  const auto& a = dive.actuators;
  const auto &a_t = a.col("t"), &a_top = a.col("fin_top_rad"), &a_bot = a.col("fin_bottom_rad"),
             &a_port = a.col("fin_port_rad"), &a_stbd = a.col("fin_stbd_rad"),
             &a_prop = a.col("prop_rad_s");
  const auto &h_t = dive.ahrs.col("t"), &h_roll = dive.ahrs.col("roll_rad"),
             &h_pitch = dive.ahrs.col("pitch_rad"), &h_head = dive.ahrs.col("heading_rad");
  const auto &d_t = dive.depth.col("t"), &d_d = dive.depth.col("depth_m");
  const auto &g_t = dive.vehicle_gps.col("t"), &g_lat = dive.vehicle_gps.col("lat_deg"),
             &g_lon = dive.vehicle_gps.col("lon_deg");
  const auto &s_t = dive.ship_gps.col("t"), &s_lat = dive.ship_gps.col("lat_deg"),
             &s_lon = dive.ship_gps.col("lon_deg");
  const auto& o = dive.owtt;
  const auto &o_toa = o.col("toa"), &o_tol = o.col("tol"), &o_tt = o.col("travel_time_s"),
             &o_lat = o.col("ship_lat_deg"), &o_lon = o.col("ship_lon_deg"),
             &o_dep = o.col("ship_depth_m"), &o_rr = o.col("range_rate_mps");

  Stream act{&a, &a_t}, ahrs{&dive.ahrs, &h_t}, dep{&dive.depth, &d_t},
      gps{&dive.vehicle_gps, &g_t}, ship{&dive.ship_gps, &s_t}, owtt{&o, &o_toa}, dvl;
  const std::vector<double>* v_t = nullptr;
  if (params.use_dvl) {
    v_t = &dive.dvl.col("t");
    dvl = Stream{&dive.dvl, v_t};
  }

  double t_begin = std::numeric_limits<double>::infinity(), t_end = -t_begin;
  for (const Stream* s : {&act, &ahrs, &dep, &gps}) {
    if (s->done()) continue;
    t_begin = std::min(t_begin, s->time->front());
    t_end = std::max(t_end, s->time->back());
  }
  const auto start = std::chrono::steady_clock::now();
  double t_out = std::ceil(t_begin / output_period) * output_period;
  while (t_out <= t_end + 1e-9) {
    for (; act.nextTime() <= t_out; ++act.next) {
      nc::VehicleInput in;
      in.fin = {{a_top[act.next], a_bot[act.next], a_port[act.next], a_stbd[act.next]}};
      in.prop_speed = a_prop[act.next];
      nav.add(nc::Measurement::actuators(a_t[act.next], in));
    }
    for (; ahrs.nextTime() <= t_out; ++ahrs.next) {
      const size_t i = ahrs.next;
      nav.add(nc::Measurement::attitude(h_t[i], h_roll[i], h_pitch[i], h_head[i]));
    }
    for (; dep.nextTime() <= t_out; ++dep.next)
      nav.add(nc::Measurement::depth(d_t[dep.next], d_d[dep.next]));
    for (; gps.nextTime() <= t_out; ++gps.next) {
      const Eigen::Vector3d p = frame.toNed(g_lat[gps.next], g_lon[gps.next]);
      nav.add(nc::Measurement::vehicleGps(g_t[gps.next], p(0), p(1)));
    }
    for (; ship.nextTime() <= t_out; ++ship.next) {
      const Eigen::Vector3d p = frame.toNed(s_lat[ship.next], s_lon[ship.next]);
      nav.add(nc::Measurement::shipGps(s_t[ship.next], p(0), p(1)));
    }
    for (; owtt.nextTime() <= t_out; ++owtt.next) {
      const size_t i = owtt.next;
      nc::RangeMeasurement m;
      m.toa = o_toa[i];
      m.tol = o_tol[i];
      m.range = o_tt[i] * dive.meta.sound_speed_mps;
      m.sound_speed = dive.meta.sound_speed_mps;
      m.has_range_rate = true;
      m.range_rate = o_rr[i];
      // The dive's range_rate_mps is d(range)/dt (FORMAT.md), not a Doppler shift turned into
      // m/s with sound_speed_mps: a sound speed that is wrong leaves it right.
      m.range_rate_scaled = false;
      const Eigen::Vector3d p = frame.toNed(o_lat[i], o_lon[i]);
      m.has_ship_position = true;
      m.ship_n = p(0);
      m.ship_e = p(1);
      m.ship_depth = o_dep[i];
      ++r.ranges_total;
      nav.add(nc::Measurement::owtt(m));
    }
    if (params.use_dvl) {
      const auto &du = dive.dvl.col("u_mps"), &dv = dive.dvl.col("v_mps"),
                 &dw = dive.dvl.col("w_mps");
      for (; dvl.nextTime() <= t_out; ++dvl.next) {
        const size_t i = dvl.next;
        nav.add(nc::Measurement::dvl((*v_t)[i], Eigen::Vector3d(du[i], dv[i], dw[i])));
      }
    }
    nav.advanceTo(t_out);
    if (nav.initialized()) {
      const nc::Estimate e = nav.estimate();
      EstimateRow row;
      row.t = t_out;
      row.north_m = e.position(0);
      row.east_m = e.position(1);
      row.depth_m = e.position(2);
      double depth_unused;
      frame.toGeodetic(Eigen::Vector3d(row.north_m, row.east_m, 0.0), &row.lat_deg, &row.lon_deg,
                       &depth_unused);
      row.var_n = e.position_cov(0, 0);
      row.var_e = e.position_cov(1, 1);
      row.cov_ne = e.position_cov(0, 1);
      row.u = e.velocity_ground(0);
      row.v = e.velocity_ground(1);
      row.w = e.velocity_ground(2);
      row.ship_n = e.ship(0);
      row.ship_e = e.ship(1);
      row.heading_bias = e.heading_bias;
      row.current_n = e.current(0);
      row.current_e = e.current(1);
      row.heading_bias_sigma = e.heading_bias_sigma;
      row.current_sigma_n = std::sqrt(std::max(0.0, e.current_cov(0, 0)));
      row.current_sigma_e = std::sqrt(std::max(0.0, e.current_cov(1, 1)));
      row.range_scale = e.range_scale;
      row.range_scale_sigma = e.range_scale_sigma;
      row.range_bias = e.range_bias;
      row.range_bias_sigma = e.range_bias_sigma;
      row.hypothesis_weights = nav.weights();
      r.rows.push_back(row);
    }
    t_out += output_period;
    if (progress) progress(std::min(1.0, (t_out - t_begin) / std::max(1e-9, t_end - t_begin)));
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (r.rows.empty()) {
    *error = "the filter never initialized (needs a vehicle GPS fix, attitude and depth)";
    return false;
  }
  r.data_s = r.rows.back().t - r.rows.front().t;
  r.rejections = nav.rejections();
  r.ranges_used = nav.rangesUsed();
  r.ranges_rejected = nav.rangesRejected();
  r.ship_manoeuvres = nav.shipManoeuvres();
  r.ship_manoeuvre_refilters = nav.shipManoeuvreRefilters();
  r.diverged = nav.diverged();
  r.final_estimate = nav.estimate();
  if (rts) {
    // Every member's recording, and the bank's final weights: each hypothesis's probability
    // given the whole dive, what the smoothed members are mixed with.
    rts->clear();
    rts_layout->clear();
    for (int i = 0; i < nav.size(); ++i) {
      rts->push_back(nav.takeRtsRecording(i));
      rts_layout->push_back(nav.member(i).layout());
    }
    *rts_weights = nav.weights();
    if (rts_weights->size() != rts->size()) rts_weights->assign(rts->size(), 1.0 / rts->size());
  }
  *result = std::move(r);
  return true;
}
}  // namespace

bool runDive(const Dive& dive, const nc::NavParams& params, const nc::VehicleModel& model,
             double output_period, RunResult* result, std::string* error) {
  return runDiveImpl(dive, params, model, output_period, result, nullptr, nullptr, nullptr, error,
                     nullptr);
}

bool smoothDive(const Dive& dive, const nc::NavParams& params, const nc::VehicleModel& model,
                double output_period, RunResult* filtered, RunResult* smoothed,
                double* smooth_wall_s, std::string* error, const ProgressFn& progress,
                const nc::NavParams* smoother_params) {
  std::vector<std::vector<nc::RtsSnapshot>> members;
  std::vector<nc::StateLayout> layouts;
  std::vector<double> weights;
  // The forward pass is most of the time: its progress is the dive's.
  const ProgressFn forward = [&progress](double f) {
    if (progress) progress(std::min(f, 0.99));
  };
  // With a model of its own the smoother records its own forward pass; the filter's run, which
  // `filtered` reports, goes beside it on the other core (the two share only const inputs).
  RunResult own_pass;
  RunResult* pass = smoother_params ? &own_pass : filtered;
  bool filter_ok = true;
  std::string filter_error;
  std::thread filter_thread;
  if (smoother_params) {
    filter_thread = std::thread(
        [&] { filter_ok = runDive(dive, params, model, output_period, filtered, &filter_error); });
  }
  const bool pass_ok =
      runDiveImpl(dive, smoother_params ? *smoother_params : params, model, output_period, pass,
                  &members, &layouts, &weights, error, forward);
  if (filter_thread.joinable()) filter_thread.join();
  if (!pass_ok) return false;
  if (!filter_ok) {
    *error = filter_error;
    return false;
  }
  const auto start = std::chrono::steady_clock::now();
  const nc::LocalFrame frame(dive.meta.origin_lat_deg, dive.meta.origin_lon_deg);
  // Each member smoothed on its own, its rows keyed by time (a re-filter takes its snapshots
  // again, but a row whose snapshot is missing is skipped).
  std::vector<std::map<long long, EstimateRow>> smoothed_rows(members.size());
  for (size_t mi = 0; mi < members.size(); ++mi) {
    const std::vector<nc::RtsSnapshot>& snaps = members[mi];
    const nc::StateLayout& L = layouts[mi];
    std::vector<Eigen::VectorXd> xs;
    std::vector<Eigen::MatrixXd> Ps;
    if (!nc::rtsSmooth(snaps, nc::kYaw, &xs, &Ps)) {
      *error = "smoother: a snapshot's covariance or gain is not finite (hypothesis " +
               std::to_string(mi) + ")";
      return false;
    }
    for (size_t k = 0; k < snaps.size(); ++k) {
      const Eigen::VectorXd& x = xs[k];
      const Eigen::MatrixXd& P = Ps[k];
      EstimateRow row;
      row.t = snaps[k].t;
      row.north_m = x(nc::kPosN);
      row.east_m = x(nc::kPosE);
      row.depth_m = x(nc::kPosD);
      row.var_n = P(nc::kPosN, nc::kPosN);
      row.var_e = P(nc::kPosE, nc::kPosE);
      row.cov_ne = P(nc::kPosN, nc::kPosE);
      const nc::Prediction vg = nc::predictDvl(x, L);
      row.u = vg.h(0);
      row.v = vg.h(1);
      row.w = vg.h(2);
      row.ship_n = x(L.ship() + nc::kShipN);
      row.ship_e = x(L.ship() + nc::kShipE);
      if (L.has_bias) {
        row.heading_bias = x(L.bias());
        row.heading_bias_sigma = std::sqrt(std::max(0.0, P(L.bias(), L.bias())));
      }
      if (L.has_current) {
        row.current_n = x(nc::kCurrentN);
        row.current_e = x(nc::kCurrentE);
        row.current_sigma_n = std::sqrt(std::max(0.0, P(nc::kCurrentN, nc::kCurrentN)));
        row.current_sigma_e = std::sqrt(std::max(0.0, P(nc::kCurrentE, nc::kCurrentE)));
      }
      if (L.has_range_scale) {
        row.range_scale = x(L.rangeScale());
        row.range_scale_sigma = std::sqrt(std::max(0.0, P(L.rangeScale(), L.rangeScale())));
      }
      if (L.has_range_bias) {
        row.range_bias = x(L.rangeBias());
        row.range_bias_sigma = std::sqrt(std::max(0.0, P(L.rangeBias(), L.rangeBias())));
      }
      smoothed_rows[mi][std::llround(row.t * 1000.0)] = row;
    }
  }
  RunResult s = *pass;
  std::vector<EstimateRow> rows;
  for (const EstimateRow& f : pass->rows) {
    const long long key = std::llround(f.t * 1000.0);
    // The members with a row at this time, mixed with the final weights (renormalized):
    // moment-matched, the spread of the members' means in the covariance.
    double wsum = 0.0;
    std::vector<std::pair<double, const EstimateRow*>> have;
    for (size_t mi = 0; mi < smoothed_rows.size(); ++mi) {
      const auto it = smoothed_rows[mi].find(key);
      if (it == smoothed_rows[mi].end()) continue;
      have.emplace_back(weights[mi], &it->second);
      wsum += weights[mi];
    }
    if (have.empty() || !(wsum > 0.0)) continue;
    EstimateRow row = f;
    const EstimateRow* best = have.front().second;
    double wbest = -1.0;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    double depth = 0.0, u = 0.0, v = 0.0, w = 0.0;
    for (const auto& h : have) {
      const double wi = h.first / wsum;
      mean += wi * Eigen::Vector2d(h.second->north_m, h.second->east_m);
      depth += wi * h.second->depth_m;
      u += wi * h.second->u;
      v += wi * h.second->v;
      w += wi * h.second->w;
      if (h.first > wbest) {
        wbest = h.first;
        best = h.second;
      }
    }
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (const auto& h : have) {
      const double wi = h.first / wsum;
      const Eigen::Vector2d d = Eigen::Vector2d(h.second->north_m, h.second->east_m) - mean;
      Eigen::Matrix2d Pi;
      Pi << h.second->var_n, h.second->cov_ne, h.second->cov_ne, h.second->var_e;
      cov += wi * (Pi + d * d.transpose());
    }
    row = *best;  // the slow states of the most probable member
    row.hypothesis_weights = f.hypothesis_weights;
    row.north_m = mean(0);
    row.east_m = mean(1);
    row.depth_m = depth;
    row.u = u;
    row.v = v;
    row.w = w;
    row.var_n = cov(0, 0);
    row.var_e = cov(1, 1);
    row.cov_ne = cov(0, 1);
    double depth_unused;
    frame.toGeodetic(Eigen::Vector3d(row.north_m, row.east_m, 0.0), &row.lat_deg, &row.lon_deg,
                     &depth_unused);
    rows.push_back(row);
  }
  s.rows = std::move(rows);
  s.smoothed = true;
  // The ellipses of the track figure: the smoothed estimate where the filter fused a range.
  s.fixes.clear();
  size_t j = 0;
  for (const AcousticFix& f : pass->fixes) {
    while (j + 1 < s.rows.size() && s.rows[j + 1].t <= f.t) ++j;
    if (s.rows.empty() || std::abs(s.rows[j].t - f.t) > output_period) continue;
    const EstimateRow& row = s.rows[j];
    AcousticFix g = f;
    g.t = row.t;
    g.north_m = row.north_m;
    g.east_m = row.east_m;
    g.cov << row.var_n, row.cov_ne, row.cov_ne, row.var_e;
    g.ship_n = row.ship_n;
    g.ship_e = row.ship_e;
    s.fixes.push_back(g);
  }
  *smooth_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  s.wall_s += *smooth_wall_s;
  *smoothed = std::move(s);
  if (progress) progress(1.0);
  return true;
}

bool readBoundCsv(const std::string& path, BoundTable* bound, std::string* error) {
  static const std::vector<std::string> kColumns = {
      "t", "sigma_north_m", "sigma_east_m", "smoothed_sigma_north_m", "smoothed_sigma_east_m"};
  Table table;
  if (!readCsv(path, kColumns, &table, error)) return false;
  if (table.columns != kColumns) {
    *error = path + ": the header must be exactly t,sigma_north_m,sigma_east_m," +
             "smoothed_sigma_north_m,smoothed_sigma_east_m";
    return false;
  }
  if (table.rows() == 0) {
    *error = path + ": no rows";
    return false;
  }
  BoundTable b;
  double sf = 0.0, ss = 0.0;
  for (size_t i = 0; i < table.rows(); ++i) {
    for (size_t c = 1; c < kColumns.size(); ++c) {
      const double v = table.data[c][i];
      if (!std::isfinite(v) || v < 0.0) {
        *error = path + ": row " + std::to_string(i + 2) + ": " + kColumns[c] +
                 " is not a finite sigma >= 0";
        return false;
      }
    }
    b.t.push_back(table.data[0][i]);
    b.filter_sigma_m.push_back(std::hypot(table.data[1][i], table.data[2][i]));
    b.smoother_sigma_m.push_back(std::hypot(table.data[3][i], table.data[4][i]));
    sf += b.filter_sigma_m.back() * b.filter_sigma_m.back();
    ss += b.smoother_sigma_m.back() * b.smoother_sigma_m.back();
  }
  b.filter_rms_m = std::sqrt(sf / table.rows());
  b.smoother_rms_m = std::sqrt(ss / table.rows());
  *bound = std::move(b);
  return true;
}

bool scoreRun(const Dive& dive, const RunResult& run, double surface_depth, Metrics* m,
              std::string* error) {
  Table truth;
  if (!readTruth(dive.dir, &truth, error)) return false;
  Metrics out;
  double se = 0.0, su = 0.0, sv = 0.0, nees = 0.0;
  int inside = 0;
  for (const auto& row : run.rows) {
    double tn, te, td, tyaw, tu, tv;
    if (!interpolate(truth, "north_m", row.t, &tn) || !interpolate(truth, "east_m", row.t, &te) ||
        !interpolate(truth, "depth_m", row.t, &td) || !interpolate(truth, "u_mps", row.t, &tu) ||
        !interpolate(truth, "v_mps", row.t, &tv) || !interpolate(truth, "yaw_deg", row.t, &tyaw))
      continue;
    if (td < surface_depth) continue;
    const Eigen::Vector2d d(row.north_m - tn, row.east_m - te);
    const double e = d.norm();
    Eigen::Matrix2d c;
    c << row.var_n, row.cov_ne, row.cov_ne, row.var_e;
    const double d2 = d.dot(c.ldlt().solve(d));
    if (d2 <= kNees2d3Sigma) ++inside;
    nees += d2;
    se += e * e;
    su += (row.u - tu) * (row.u - tu);
    sv += (row.v - tv) * (row.v - tv);
    out.xy_max = std::max(out.xy_max, e);
    out.xy_final = e;
    out.t.push_back(row.t);
    out.err.push_back(e);
    out.nees.push_back(d2);
    ++out.samples;
  }
  if (out.samples == 0) {
    *error = "no submerged samples overlap the truth";
    return false;
  }
  const double n = out.samples;
  out.xy_rmse = std::sqrt(se / n);
  out.surge_rmse = std::sqrt(su / n);
  out.sway_rmse = std::sqrt(sv / n);
  out.inside_3sigma = inside / n;
  out.nees_mean = nees / n;
  out.range_nis_mean = rangeNis(run).mean;
  out.heading_bias_deg = run.final_estimate.heading_bias * nc::kRadToDeg;
  double cn, ce;
  const double t_last = run.rows.back().t;
  if (run.estimator == "can_dyn" || run.estimator == "can_dyn_dvl") {
    if (interpolate(truth, "current_n_mps", t_last, &cn) &&
        interpolate(truth, "current_e_mps", t_last, &ce)) {
      out.current_error_final = (run.final_estimate.current - Eigen::Vector2d(cn, ce)).norm();
    }
  }
  // The vehicle's own dead reckoning, when the dive has it: the DR baseline.
  Table dr;
  std::string dr_err;
  if (fileExists(dive.dir + "/vehicle_dr.csv") &&
      readCsv(dive.dir + "/vehicle_dr.csv", {"t", "lat_deg", "lon_deg"}, &dr, &dr_err)) {
    const nc::LocalFrame frame(dive.meta.origin_lat_deg, dive.meta.origin_lon_deg);
    double s_dr = 0.0, s_diff = 0.0, s_aligned = 0.0;
    Eigen::Vector2d offset0 = Eigen::Vector2d::Zero();
    int k = 0, kd = 0;
    for (size_t i = 0; i < dr.rows(); ++i) {
      const double t = dr.data[0][i];
      double tn, te, td;
      if (!interpolate(truth, "north_m", t, &tn) || !interpolate(truth, "east_m", t, &te) ||
          !interpolate(truth, "depth_m", t, &td) || td < surface_depth)
        continue;
      const Eigen::Vector3d p = frame.toNed(dr.col("lat_deg")[i], dr.col("lon_deg")[i]);
      s_dr += (p.head<2>() - Eigen::Vector2d(tn, te)).squaredNorm();
      ++k;
      // Nearest estimate row (rows are at a fixed period).
      auto it = std::lower_bound(run.rows.begin(), run.rows.end(), t,
                                 [](const EstimateRow& r, double tt) { return r.t < tt; });
      if (it != run.rows.end() && std::abs(it->t - t) < 0.51) {
        const Eigen::Vector2d diff = p.head<2>() - Eigen::Vector2d(it->north_m, it->east_m);
        if (kd == 0) offset0 = diff;
        s_diff += diff.squaredNorm();
        s_aligned += (diff - offset0).squaredNorm();
        ++kd;
      }
    }
    if (k > 0) {
      out.has_vehicle_dr = true;
      out.vehicle_dr_xy_rmse = std::sqrt(s_dr / k);
      out.diff_to_vehicle_dr_rms = kd > 0 ? std::sqrt(s_diff / kd) : -1.0;
      out.diff_to_vehicle_dr_aligned_rms = kd > 0 ? std::sqrt(s_aligned / kd) : -1.0;
    }
  }
  *m = std::move(out);
  return true;
}

RangeNis rangeNis(const RunResult& run) {
  RangeNis r;
  double s = 0.0, sa = 0.0;
  for (const auto& row : run.innovations) {
    if (row.sensor != "range" || !(row.accepted || row.reason == "gate")) continue;
    ++r.tested;
    s += row.nis;
    if (row.accepted) {
      ++r.accepted;
      sa += row.nis;
    }
  }
  r.mean = r.tested > 0 ? s / r.tested : 0.0;
  r.mean_accepted = r.accepted > 0 ? sa / r.accepted : 0.0;
  return r;
}

namespace {

// A CSV written through to_chars into one buffer: the same text as an ostream in std::fixed
// with that precision (both round correctly), without the locale and printf machinery that
// cost as much as reading the dive.
class CsvText {
 public:
  CsvText& fixed(double v, int precision) {
    char buf[64];
    const std::to_chars_result r =
        std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::fixed, precision);
    text_.append(buf, r.ec == std::errc() ? r.ptr : buf);
    return *this;
  }
  CsvText& operator<<(const std::string& s) {
    text_ += s;
    return *this;
  }
  CsvText& operator<<(const char* s) {
    text_ += s;
    return *this;
  }
  CsvText& operator<<(char c) {
    text_ += c;
    return *this;
  }
  bool write(const std::string& path, std::string* error) const {
    std::ofstream out(path, std::ios::binary);
    out.write(text_.data(), static_cast<std::streamsize>(text_.size()));
    if (!out) *error = "cannot write " + path;
    return static_cast<bool>(out);
  }

 private:
  std::string text_;
};

}  // namespace

bool writeEstimateCsv(const std::string& path, const RunResult& run, std::string* error) {
  CsvText out;
  out << "t,lat_deg,lon_deg,depth_m,north_m,east_m,var_north_m2,var_east_m2,cov_north_east_m2,"
         "u_mps,v_mps,w_mps\n";
  for (const auto& r : run.rows) {
    // Each column with its digits after the point, in the header's order.
    const std::pair<double, int> columns[] = {
        {r.t, 3},     {r.lat_deg, 8}, {r.lon_deg, 8}, {r.depth_m, 3}, {r.north_m, 3}, {r.east_m, 3},
        {r.var_n, 5}, {r.var_e, 5},   {r.cov_ne, 5},  {r.u, 4},       {r.v, 4},       {r.w, 4}};
    const size_t n = sizeof(columns) / sizeof(columns[0]);
    for (size_t i = 0; i < n; ++i)
      out.fixed(columns[i].first, columns[i].second) << (i + 1 < n ? ',' : '\n');
  }
  return out.write(path, error);
}

bool writeStateCsv(const std::string& path, const RunResult& run, std::string* error) {
  CsvText out;
  // A bank's weights follow, one column per current hypothesis (weight_changing, ...).
  out << "t,heading_bias_deg,current_n_mps,current_e_mps,ship_north_m,ship_east_m,"
         "heading_bias_sigma_deg,current_sigma_n_mps,current_sigma_e_mps,range_scale,"
         "range_scale_sigma,range_bias_m,range_bias_sigma_m";
  const bool bank = run.hypotheses.size() > 1;
  if (bank) {
    for (const std::string& h : run.hypotheses) out << ",weight_" << h;
  }
  out << '\n';
  for (const auto& r : run.rows) {
    out.fixed(r.t, 3) << ',';
    out.fixed(r.heading_bias * nc::kRadToDeg, 3) << ',';
    out.fixed(r.current_n, 4) << ',';
    out.fixed(r.current_e, 4) << ',';
    out.fixed(r.ship_n, 2) << ',';
    out.fixed(r.ship_e, 2) << ',';
    out.fixed(r.heading_bias_sigma * nc::kRadToDeg, 3) << ',';
    out.fixed(r.current_sigma_n, 4) << ',';
    out.fixed(r.current_sigma_e, 4) << ',';
    out.fixed(r.range_scale, 6) << ',';
    out.fixed(r.range_scale_sigma, 6) << ',';
    out.fixed(r.range_bias, 3) << ',';
    out.fixed(r.range_bias_sigma, 3);
    if (bank) {
      for (double w : r.hypothesis_weights) {
        out << ',';
        out.fixed(w, 4);
      }
    }
    out << '\n';
  }
  return out.write(path, error);
}

bool writeInnovationCsv(const std::string& path, const RunResult& run, std::string* error) {
  CsvText out;
  out << "t,sensor,accepted,reason,nis,innovation_0,innovation_1,sigma_0,sigma_1\n";
  for (const auto& r : run.innovations) {
    out.fixed(r.t, 3) << ',' << r.sensor << ',' << (r.accepted ? "1" : "0") << ',' << r.reason
                      << ',';
    out.fixed(r.nis, 4) << ',';
    out.fixed(r.innovation[0], 4) << ',';
    out.fixed(r.innovation[1], 4) << ',';
    out.fixed(r.sigma[0], 4) << ',';
    out.fixed(r.sigma[1], 4) << '\n';
  }
  return out.write(path, error);
}

bool writeMetrics(const std::string& dir, const Dive& dive, const RunResult& run, const Metrics* m,
                  std::string* error, double bound_rms_m) {
  std::ofstream js(dir + "/metrics.json");
  if (!js) {
    *error = "cannot write " + dir + "/metrics.json";
    return false;
  }
  const double rtf = run.wall_s > 0 ? run.data_s / run.wall_s : 0.0;
  js << std::setprecision(6) << "{\n";
  js << "  \"dive\": \"" << dive.meta.name << "\",\n";
  js << "  \"estimator\": \"" << run.estimator << "\",\n";
  js << "  \"smoothed\": " << (run.smoothed ? "true" : "false") << ",\n";
  if (bound_rms_m > 0.0) js << "  \"bound_rms_m\": " << bound_rms_m << ",\n";
  if (m && bound_rms_m > 0.0)
    js << "  \"xy_rmse_over_bound_rms\": " << m->xy_rmse / bound_rms_m << ",\n";
  if (m) {
    js << "  \"samples\": " << m->samples << ",\n";
    js << "  \"xy_rmse_m\": " << m->xy_rmse << ",\n";
    js << "  \"xy_max_m\": " << m->xy_max << ",\n";
    js << "  \"xy_final_m\": " << m->xy_final << ",\n";
    js << "  \"surge_rmse_mps\": " << m->surge_rmse << ",\n";
    js << "  \"sway_rmse_mps\": " << m->sway_rmse << ",\n";
    js << "  \"inside_3sigma\": " << m->inside_3sigma << ",\n";
    js << "  \"nees_xy_mean\": " << m->nees_mean << ",\n";
    js << "  \"inside_3sigma_rule\": \"xy nees <= " << kNees2d3Sigma << "\",\n";
    if (m->current_error_final >= 0)
      js << "  \"current_error_final_mps\": " << m->current_error_final << ",\n";
    if (m->has_vehicle_dr) {
      js << "  \"vehicle_dr_xy_rmse_m\": " << m->vehicle_dr_xy_rmse << ",\n";
      js << "  \"rms_distance_to_vehicle_dr_m\": " << m->diff_to_vehicle_dr_rms << ",\n";
      js << "  \"rms_distance_to_vehicle_dr_start_aligned_m\": "
         << m->diff_to_vehicle_dr_aligned_rms << ",\n";
    }
  }
  js << "  \"heading_bias_deg\": " << run.final_estimate.heading_bias * nc::kRadToDeg << ",\n";
  js << "  \"heading_bias_sigma_deg\": " << run.final_estimate.heading_bias_sigma * nc::kRadToDeg
     << ",\n";
  js << "  \"current_n_mps\": " << run.final_estimate.current(0) << ",\n";
  js << "  \"current_e_mps\": " << run.final_estimate.current(1) << ",\n";
  js << "  \"range_scale\": " << run.final_estimate.range_scale << ",\n";
  js << "  \"range_scale_sigma\": " << run.final_estimate.range_scale_sigma << ",\n";
  js << "  \"range_bias_m\": " << run.final_estimate.range_bias << ",\n";
  js << "  \"range_bias_sigma_m\": " << run.final_estimate.range_bias_sigma << ",\n";
  const RangeNis nis = rangeNis(run);
  js << "  \"range_nis_mean\": " << nis.mean << ",\n";
  js << "  \"range_nis_mean_accepted\": " << nis.mean_accepted << ",\n";
  js << "  \"range_nis_tested\": " << nis.tested << ",\n";
  js << "  \"ranges_total\": " << run.ranges_total << ",\n";
  js << "  \"ranges_used\": " << run.ranges_used << ",\n";
  js << "  \"ranges_rejected\": " << run.ranges_rejected << ",\n";
  js << "  \"ship_manoeuvres\": " << run.ship_manoeuvres << ",\n";
  js << "  \"ship_manoeuvre_refilters\": " << run.ship_manoeuvre_refilters << ",\n";
  js << "  \"diverged\": " << (run.diverged ? "true" : "false") << ",\n";
  js << "  \"rejections\": {";
  bool first = true;
  for (const auto& kv : run.rejections) {
    js << (first ? "" : ", ") << "\"" << kv.first << "\": " << kv.second;
    first = false;
  }
  js << "},\n";
  js << "  \"wall_time_s\": " << run.wall_s << ",\n";
  js << "  \"data_duration_s\": " << run.data_s << ",\n";
  js << "  \"real_time_factor\": " << rtf << "\n";
  js << "}\n";

  std::ofstream md(dir + "/summary.md");
  md << std::fixed << std::setprecision(2);
  md << "# " << run.estimator << (run.smoothed ? " (RTS smoothed)" : "") << " on " << dive.meta.name
     << "\n\n";
  md << "| metric | value |\n|---|---|\n";
  if (m) {
    md << "| XY RMSE (m) | " << m->xy_rmse << " |\n";
    if (bound_rms_m > 0.0)
      md << "| bound RMS (m), XY RMSE / bound | " << bound_rms_m << ", " << m->xy_rmse / bound_rms_m
         << " |\n";
    md << "| XY max (m) | " << m->xy_max << " |\n";
    md << "| XY final (m) | " << m->xy_final << " |\n";
    md << "| surge RMSE (m/s) | " << std::setprecision(3) << m->surge_rmse << " |\n";
    md << "| sway RMSE (m/s) | " << m->sway_rmse << " |\n";
    md << "| truth inside 3σ (XY NEES ≤ 11.83) | " << std::setprecision(1)
       << 100.0 * m->inside_3sigma << " % |\n";
    md << "| mean XY NEES (2 when consistent) | " << std::setprecision(2) << m->nees_mean << " |\n";
    if (m->current_error_final >= 0)
      md << "| current error at end (m/s) | " << std::setprecision(3) << m->current_error_final
         << " |\n";
    if (m->has_vehicle_dr)
      md << "| vehicle DR XY RMSE (m) | " << std::setprecision(2) << m->vehicle_dr_xy_rmse
         << " |\n";
  }
  md << "| heading bias (deg) | " << std::setprecision(2)
     << run.final_estimate.heading_bias * nc::kRadToDeg << " |\n";
  md << "| mean range NIS, " << nis.tested << " ranges tested (1 when consistent) | "
     << std::setprecision(2) << nis.mean << " |\n";
  md << "| mean range NIS, accepted only | " << nis.mean_accepted << " |\n";
  md << "| ranges used / rejected / received | " << run.ranges_used << " / " << run.ranges_rejected
     << " / " << run.ranges_total << " |\n";
  md << "| ship manoeuvres seen / re-filtered | " << run.ship_manoeuvres << " / "
     << run.ship_manoeuvre_refilters << " |\n";
  md << "| wall time (s) | " << std::setprecision(3) << run.wall_s << " |\n";
  md << "| real-time factor | " << std::setprecision(0) << rtf << " |\n";
  return static_cast<bool>(js) && static_cast<bool>(md);
}

namespace {

// can_nav's config/NAME where its sources were at build time, else in an installed workspace
// on CMAKE_PREFIX_PATH (share/can_nav/config). Not rospack: its crawl cost 25 ms, a tenth of a
// whole run, and these tools are ROS-free. The first candidate when none exists.
std::string findNavConfig(const std::string& can_nav_config_dir, const std::string& name) {
  std::string path = can_nav_config_dir + "/" + name;
  const char* prefixes = std::getenv("CMAKE_PREFIX_PATH");
  std::stringstream search(prefixes ? prefixes : "");
  for (std::string prefix; !fileExists(path) && std::getline(search, prefix, ':');)
    if (!prefix.empty()) path = prefix + "/share/can_nav/config/" + name;
  return fileExists(path) ? path : can_nav_config_dir + "/" + name;
}

}  // namespace

bool loadEstimatorParams(const std::string& estimator, const std::string& model_path,
                         const std::string& config_path, const std::string& can_nav_config_dir,
                         can_nav::core::NavParams* params, can_nav::core::VehicleModel* model,
                         std::vector<std::string>* notes, std::string* error, bool smoother) {
  namespace nc = can_nav::core;
  nc::Variant variant;
  if (!nc::parseVariant(estimator, &variant)) {
    *error = "unknown estimator " + estimator;
    return false;
  }
  params->applyVariant(variant);
  std::vector<std::string> renamed;  // keys of a config read under their old names
  // An overlay of can_nav's config/: false on a file that cannot be read; a missing one is a
  // warning (`without`: what runs instead), a used one a note when `used` is given.
  auto overlay = [&](const std::string& name, const std::string& without, const std::string& used) {
    const std::string path = findNavConfig(can_nav_config_dir, name);
    if (!fileExists(path)) {
      notes->push_back("warning: no " + path + " (is the workspace sourced?); " + without);
      return true;
    }
    if (!can_nav::loadNavParams(path, params, error, /*apply_estimator_key=*/false, &renamed))
      return false;
    if (!used.empty()) notes->push_back(used + path);
    return true;
  };
  // The un-identified prior navigates with its own overlay, as can_nav.launch does: without it
  // the filter trusts a model whose surge is known to be off and is confidently wrong
  // (config/nav_prior_model.yaml, docs/can_nav_smaller_choices.md).
  if (model_path.empty() && params->dynamic_model && !params->use_dvl &&
      !overlay("nav_prior_model.yaml", "the prior model runs without its overlay",
               "no --model given: the built-in REMUS-class prior, with its filter overlay "))
    return false;
  // The smoother's model: a lasting error of the model's speed is what the whole dive's ranges
  // observe and the filter's fast process noise cannot carry (config/nav_smoother.yaml,
  // docs/can_tools_smoother_design.md).
  if (smoother && params->dynamic_model && !params->use_dvl && !params->estimate_model_error &&
      !overlay("nav_smoother.yaml", "the smoother runs the filter's model", ""))
    return false;
  if (!config_path.empty() && !can_nav::loadNavParams(config_path, params, error,
                                                      /*apply_estimator_key=*/false, &renamed))
    return false;
  for (const std::string& w : renamed) notes->push_back("warning: " + w);
  *model = nc::defaultRemusModel();
  if (!model_path.empty()) return can_nav::loadVehicleModel(model_path, model, error);
  if (params->dynamic_model && params->use_dvl)
    notes->push_back("no --model given; using the built-in REMUS-class prior");
  return true;
}

void applyDiveMeta(const Dive& dive, nc::NavParams* params) {
  if (!dive.meta.can_slots_s.empty()) {
    params->tol_slots = dive.meta.can_slots_s;
    params->tdma_cycle = dive.meta.cycle_s;
  }
  params->default_ship_depth = dive.meta.ship_transducer_depth_m;
}

bool loadSmootherParams(const std::string& estimator, const std::string& model_path,
                        const std::string& config_path, const std::string& can_nav_config_dir,
                        can_nav::core::NavParams* params, std::vector<std::string>* notes,
                        std::string* error) {
  can_nav::core::VehicleModel unused;
  std::vector<std::string> all;
  if (!loadEstimatorParams(estimator, model_path, config_path, can_nav_config_dir, params, &unused,
                           &all, error, /*smoother=*/true))
    return false;
  notes->clear();
  for (const std::string& n : all)
    if (n.find("nav_smoother") != std::string::npos) notes->push_back(n);
  return true;
}

}  // namespace can_tools
