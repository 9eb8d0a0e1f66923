#include "can_tools/figures.h"
#include "can_tools/png.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/core.hpp>
#include "can_nav/core/local_frame.h"

#include "can_tools/plot.h"

namespace can_tools {
namespace {

// Colours are BGR.
const cv::Scalar kTruth(30, 30, 30), kEst(200, 90, 20), kEllipse(180, 60, 230),
    kShip(150, 150, 150), kDr(0, 140, 255), kDvl(60, 60, 60), kOther(60, 160, 60);
const std::vector<cv::Scalar> kPalette = {{200, 90, 20}, {40, 40, 220},  {60, 160, 60},
                                          {0, 140, 255}, {160, 60, 160}, {120, 120, 0}};

// "can_dyn smoothed", "can_dyn filtered": the two runs of a smooth figure.
std::string runLabel(const RunResult& run) {
  return run.estimator + (run.smoothed ? " smoothed" : run.estimator.empty() ? "" : " filtered");
}

}  // namespace

bool trackFigure(const Dive& dive, const RunResult& run, const std::string& path,
                 std::string* error, const RunResult* other) {
  std::vector<double> en, ee, sn, se, tn, te, dn, de, on, oe;
  for (const auto& r : run.rows) {
    en.push_back(r.north_m);
    ee.push_back(r.east_m);
  }
  if (other) {
    for (const auto& r : other->rows) {
      on.push_back(r.north_m);
      oe.push_back(r.east_m);
    }
  }
  const can_nav::core::LocalFrame frame(dive.meta.origin_lat_deg, dive.meta.origin_lon_deg);
  const auto &slat = dive.ship_gps.col("lat_deg"), &slon = dive.ship_gps.col("lon_deg");
  for (size_t i = 0; i < dive.ship_gps.rows(); i += 5) {
    const Eigen::Vector3d p = frame.toNed(slat[i], slon[i]);
    sn.push_back(p(0));
    se.push_back(p(1));
  }
  Table truth;
  std::string terr;
  const bool has_truth = readTruth(dive.dir, &truth, &terr);
  if (has_truth) {
    const auto &n = truth.col("north_m"), &e = truth.col("east_m");
    for (size_t i = 0; i < truth.rows(); i += 10) {
      tn.push_back(n[i]);
      te.push_back(e[i]);
    }
  }
  Table dr;
  if (fileExists(dive.dir + "/vehicle_dr.csv") &&
      readCsv(dive.dir + "/vehicle_dr.csv", {"t", "lat_deg", "lon_deg"}, &dr, &terr)) {
    for (size_t i = 0; i < dr.rows(); ++i) {
      const Eigen::Vector3d p = frame.toNed(dr.col("lat_deg")[i], dr.col("lon_deg")[i]);
      dn.push_back(p(0));
      de.push_back(p(1));
    }
  }
  const auto xr = span({ee, se, te, oe});
  const auto yr = span({en, sn, tn, on});
  const std::string title = other ? runLabel(run) + " and " + runLabel(*other) : run.estimator;
  Plot plot(1100, 900, title + " on " + dive.meta.name + ": XY track", "east (m)", "north (m)");
  plot.setRange(xr.first, xr.second, yr.first, yr.second, true);
  plot.markers(se, sn, kShip, 2);
  if (!de.empty()) plot.line(de, dn, kDr, 1);
  if (has_truth) plot.line(te, tn, kTruth, 2);
  if (other) plot.line(oe, on, kOther, 1);
  plot.line(ee, en, kEst, 2);
  for (const auto& f : run.fixes) {
    Eigen::Matrix2d c_xy;  // plot x = east, y = north
    c_xy << f.cov(1, 1), f.cov(0, 1), f.cov(0, 1), f.cov(0, 0);
    plot.ellipse(f.east_m, f.north_m, c_xy, 3.0, kEllipse, 1);
  }
  std::vector<std::pair<std::string, cv::Scalar>> legend = {
      {other ? runLabel(run) : std::string("estimate"), kEst}};
  if (other) legend.push_back({runLabel(*other), kOther});
  if (has_truth) legend.push_back({"truth", kTruth});
  legend.push_back({"3-sigma at acoustic updates", kEllipse});
  legend.push_back({"ship GPS", kShip});
  if (!de.empty()) legend.push_back({"vehicle DR", kDr});
  plot.legend(legend);
  if (!plot.save(path)) {
    *error = "cannot write " + path;
    return false;
  }
  return true;
}

bool errorFigure(const std::vector<ErrorSeries>& series, const std::string& title,
                 const std::string& path, std::string* error) {
  std::vector<std::vector<double>> ts, es;
  double t0 = 1e300;
  for (const auto& s : series) {
    if (!s.t.empty()) t0 = std::min(t0, s.t.front());
  }
  for (const auto& s : series) {
    std::vector<double> tm;
    for (double t : s.t) tm.push_back((t - t0) / 60.0);
    ts.push_back(tm);
    es.push_back(s.err);
  }
  const auto xr = span(ts, 0.0);
  auto yr = span(es, 0.05);
  yr.first = 0.0;
  // Keep a diverging estimator from flattening the others: cap the axis at 60 m.
  yr.second = std::min(yr.second, 60.0);
  Plot plot(1100, 600, title, "time (min)", "XY error (m)");
  plot.setRange(xr.first, xr.second, yr.first, yr.second, false);
  std::vector<std::pair<std::string, cv::Scalar>> legend;
  for (size_t i = 0; i < series.size(); ++i) {
    std::vector<double> clipped = es[i];
    for (double& v : clipped) v = std::min(v, yr.second);
    plot.line(ts[i], clipped, kPalette[i % kPalette.size()], 2);
    legend.push_back({series[i].label, kPalette[i % kPalette.size()]});
  }
  plot.legend(legend);
  if (!plot.save(path)) {
    *error = "cannot write " + path;
    return false;
  }
  return true;
}

bool velocityFigure(const Dive& dive, const RunResult& run, const std::string& path,
                    std::string* error) {
  Table dvl;
  std::string derr;
  if (!fileExists(dive.dir + "/vehicle_dvl.csv") ||
      !readCsv(dive.dir + "/vehicle_dvl.csv", {"t", "u_mps", "v_mps"}, &dvl, &derr)) {
    return true;  // nothing to compare with
  }
  const double t0 = run.rows.front().t;
  std::vector<double> dt, du, dv, et, eu, ev;
  for (size_t i = 0; i < dvl.rows(); ++i) {
    dt.push_back((dvl.data[0][i] - t0) / 60.0);
    du.push_back(dvl.col("u_mps")[i]);
    dv.push_back(dvl.col("v_mps")[i]);
  }
  for (const auto& r : run.rows) {
    et.push_back((r.t - t0) / 60.0);
    eu.push_back(r.u);
    ev.push_back(r.v);
  }
  const auto xr = span({dt, et}, 0.0);
  auto overGround = [&](const std::string& what, const std::string& axis,
                        const std::vector<double>& measured, const std::vector<double>& estimated) {
    Plot p(1100, 450, run.estimator + ": " + what + " over ground vs DVL", "time (min)", axis);
    const auto yr = span({measured, estimated});
    p.setRange(xr.first, xr.second, yr.first, yr.second);
    p.line(dt, measured, kDvl, 1);
    p.line(et, estimated, kEst, 2);
    p.legend({{"DVL", kDvl}, {"estimate", kEst}});
    return p;
  };
  Plot surge = overGround("surge", "u (m/s)", du, eu);
  Plot sway = overGround("sway", "v (m/s)", dv, ev);
  cv::Mat both;
  cv::vconcat(surge.image(), sway.image(), both);
  if (!writePng(path, both)) {
    *error = "cannot write " + path;
    return false;
  }
  return true;
}

bool consistencyFigure(const RunResult& run, const Metrics* metrics, const std::string& title,
                       const std::string& path, std::string* error) {
  if (run.rows.empty()) {
    *error = "no estimate rows to plot";
    return false;
  }
  const double t0 = run.rows.front().t;
  const double t1 = run.rows.back().t;
  auto lg = [](double v) { return std::log10(std::clamp(v, 1e-2, 1e4)); };
  auto minutes = [&](double t) { return (t - t0) / 60.0; };
  const cv::Scalar kLimit(40, 40, 220), kExpected(60, 160, 60), kRejected(0, 140, 255);
  auto hline = [&](Plot* p, double y, const cv::Scalar& c) {
    p->line({0.0, minutes(t1)}, {lg(y), lg(y)}, c, 1);
  };
  std::vector<cv::Mat> panels;
  if (metrics && !metrics->t.empty()) {
    std::vector<double> x, y;
    for (size_t i = 0; i < metrics->t.size() && i < metrics->nees.size(); ++i) {
      x.push_back(minutes(metrics->t[i]));
      y.push_back(lg(metrics->nees[i]));
    }
    char sub[160];
    std::snprintf(sub, sizeof(sub), "%s: XY NEES (truth inside 3-sigma %.1f %%, mean %.2f)",
                  title.c_str(), 100.0 * metrics->inside_3sigma, metrics->nees_mean);
    Plot p(1100, 420, sub, "time (min)", "log10 XY NEES");
    const auto yr = span({y, {lg(kNees2d3Sigma), lg(2.0)}});
    p.setRange(0.0, minutes(t1), yr.first, yr.second);
    hline(&p, kNees2d3Sigma, kLimit);
    hline(&p, 2.0, kExpected);
    p.line(x, y, kEst, 1);
    p.legend({{"XY NEES", kEst}, {"3-sigma (11.83)", kLimit}, {"expected (2)", kExpected}});
    panels.push_back(p.image().clone());
  }
  std::vector<double> xa, ya, xr, yr_;
  for (const auto& row : run.innovations) {
    if (row.sensor != "range" || !(row.accepted || row.reason == "gate")) continue;
    (row.accepted ? xa : xr).push_back(minutes(row.t));
    (row.accepted ? ya : yr_).push_back(lg(row.nis));
  }
  const RangeNis nis = rangeNis(run);
  char sub[160];
  std::snprintf(sub, sizeof(sub), "%s: range NIS (%d tested, %d accepted, mean %.2f)",
                title.c_str(), nis.tested, nis.accepted, nis.mean);
  Plot p(1100, 420, sub, "time (min)", "log10 range NIS");
  const auto yr = span({ya, yr_, {lg(1.0)}});
  p.setRange(0.0, minutes(t1), yr.first, yr.second);
  hline(&p, 1.0, kExpected);
  p.markers(xa, ya, kEst, 2);
  p.markers(xr, yr_, kRejected, 3);
  p.legend({{"accepted", kEst}, {"gated", kRejected}, {"expected (1)", kExpected}});
  panels.push_back(p.image().clone());
  cv::Mat all;
  cv::vconcat(panels, all);
  if (!writePng(path, all)) {
    *error = "cannot write " + path;
    return false;
  }
  return true;
}

}  // namespace can_tools
