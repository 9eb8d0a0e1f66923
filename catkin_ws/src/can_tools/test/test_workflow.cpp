// The paper's workflow end to end: identify the model from DVL data (lawnmower_a alone, and
// lawnmower_a + undulate_s), then navigate the shared dives with can_dyn, no DVL and the default
// filter settings, and check both accuracy and honesty (truth inside 3 sigma, mean NEES) against
// truth.csv. The estimator never reads truth.csv or a DVL file here.
//
// Bounds: issue 10's where today's filter meets them (coverage >= 95 %, mean NEES >= 0.5,
// undulate_s <= 4 m / 10 m), else the measured figure with a margin of about 20 %, so that a
// regression fails the test (measured: docs/can_nav_consistency.md).

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

#include "benchmark_dives.h"
#include "can_nav/config_io.h"
#include "can_tools/dataset.h"
#include "can_tools/evaluation.h"
#include "can_tools/identification.h"
#include "can_tools/model_check.h"

using namespace can_tools;
namespace nc = can_nav::core;

namespace {

struct Navigated {
  RunResult run;
  Metrics metrics;
  Dive dive;
};

// `dir`: a dive folder; a bare name is a benchmark dive.
Navigated navigate(const std::string& name, const nc::VehicleModel& model) {
  Navigated n;
  std::string err;
  nc::NavParams p;
  p.applyVariant(nc::Variant::kCanDyn);
  const std::string dir = name.find('/') == std::string::npos ? benchmarkDive(name) : name;
  // No DVL file is read: the dive is loaded without it.
  EXPECT_TRUE(readDive(dir, false, &n.dive, &err)) << err;
  EXPECT_FALSE(n.dive.has_dvl());
  p.tol_slots = n.dive.meta.can_slots_s;
  EXPECT_TRUE(runDive(n.dive, p, model, 1.0, &n.run, &err)) << err;
  EXPECT_TRUE(scoreRun(n.dive, n.run, p.surface_depth, &n.metrics, &err)) << err;
  return n;
}

IdentifyResult identifyOn(const std::vector<std::string>& names) {
  std::vector<IdentificationData> data;
  double diameter = 0.0;
  for (const std::string& name : names) {
    Dive d;
    std::string err;
    EXPECT_TRUE(readDive(benchmarkDive(name), true, &d, &err)) << err << " (set CAN_DATASETS?)";
    IdentificationData one;
    EXPECT_TRUE(identificationDataFromDive(d, &one, &err)) << err;
    data.push_back(std::move(one));
    diameter = d.meta.prop_diameter_m;
  }
  IdentifyOptions opt;
  opt.verbose = false;
  opt.prop_diameter_m = diameter;
  IdentifyResult id;
  std::string err;
  EXPECT_TRUE(identify(data, defaultIdentificationPrior(), opt, &id, &err)) << err;
  return id;
}

struct Bounds {
  double rmse, max;
};

// A copy of a benchmark dive made by harder_dive.py (`kind` and `options` its command line) in
// the test's temporary folder. @return its folder.
std::string harderCopy(const std::string& name, const std::string& kind, const std::string& source,
                       const std::string& options) {
  const std::string dst = ::testing::TempDir() + "/workflow_" + name;
  const std::string cmd = "rm -rf " + dst + " && python3 " + CAN_TOOLS_SCRIPTS_DIR +
                          "/harder_dive.py " + kind + " " + benchmarkDive(source) + " " + dst +
                          " " + options + " >/dev/null";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return dst;
}

// The dive told its water's sound speed by a profile (a CTD cast), as a survey would be.
std::string withProfile(const std::string& source) {
  return harderCopy(source + "_profile", "soundspeed", source, "--percent 0 --profile right");
}

void expectHonest(const std::string& label, const Navigated& n, const Bounds& b) {
  std::printf(
      "%s: RMSE %.2f m, max %.2f m, inside 3-sigma %.1f %%, mean NEES %.2f, "
      "mean range NIS %.2f\n",
      label.c_str(), n.metrics.xy_rmse, n.metrics.xy_max, 100.0 * n.metrics.inside_3sigma,
      n.metrics.nees_mean, n.metrics.range_nis_mean);
  EXPECT_LE(n.metrics.xy_rmse, b.rmse) << label;
  EXPECT_LE(n.metrics.xy_max, b.max) << label;
  // Honest: truth inside the 3-sigma ellipse, and a covariance that is not simply made large
  // (a consistent 2-D estimate has a mean NEES of 2).
  EXPECT_GE(n.metrics.inside_3sigma, 0.95) << label;
  EXPECT_GE(n.metrics.nees_mean, 0.5) << label;
  EXPECT_LE(n.metrics.nees_mean, 4.0) << label;
}

}  // namespace

TEST(Workflow, ModelFromLawnmowerANavigatesAllThreeDivesHonestly) {
  const IdentifyResult id = identifyOn({"lawnmower_a"});
  EXPECT_FALSE(id.model.geometry.thrust_inflow_over_ground);  // defaults: the water

  // Told the water's speed by a profile: issue 10's bounds, and within 5 % of the figures from
  // before the range-scale state, when the filter took the speed as exact (1.20 / 4.70,
  // 1.66 / 5.82 and 1.22 / 2.53 m; docs/sound_speed.md). Measured 1.23 / 4.60, 1.67 / 6.00 and
  // 1.24 / 2.57 m: the profile's 0.3 % leaves 0.9 m of radial freedom at 300 m, and lawnmower_
  // current_a's maximum is at 72 s, before the ship's bearing has turned.
  expectHonest("lawnmower_a (profile)", navigate(withProfile("lawnmower_a"), id.model),
               {1.26, 4.94});
  const Navigated c = navigate(withProfile("lawnmower_current_a"), id.model);
  expectHonest("lawnmower_current_a (profile)", c, {1.75, 6.11});
  EXPECT_GE(c.metrics.current_error_final, 0.0);
  EXPECT_LE(c.metrics.current_error_final, 0.03);
  // Depth manoeuvres the model never saw.
  expectHonest("undulate_s (profile)", navigate(withProfile("undulate_s"), id.model), {1.28, 2.66});
  // As shipped, the dives give one constant speed (meta.json), which the filter allows 1.5 %:
  // measured 1.25 / 4.52, 2.02 / 6.93 and 1.25 / 2.60 m, the current dive paying in its first
  // 400 s while the scale is still unknown to 0.3-0.6 %. The bounds carry about 10 %.
  expectHonest("lawnmower_a", navigate("lawnmower_a", id.model), {1.4, 5.0});
  expectHonest("lawnmower_current_a", navigate("lawnmower_current_a", id.model), {2.25, 7.6});
  expectHonest("undulate_s", navigate("undulate_s", id.model), {1.4, 2.9});

  // Open-loop surge over 60 s windows on the dive not fitted, with the current the filter
  // estimated (not the true one): what the filter's predictions are worth between ranges.
  Dive current_dvl;
  std::string err;
  ASSERT_TRUE(readDive(benchmarkDive("lawnmower_current_a"), true, &current_dvl, &err)) << err;
  OpenLoopOptions ol;
  ol.current = c.run.final_estimate.current;
  OpenLoopResult r;
  ASSERT_TRUE(openLoopPrediction(current_dvl, id.model, ol, &r, &err)) << err;
  std::printf("lawnmower_current_a open-loop: surge %.4f m/s over %d windows\n", r.surge_rmse,
              r.windows);
  EXPECT_GE(r.windows, 20);
  EXPECT_LE(r.surge_rmse, 0.03);
}

TEST(Workflow, ModelFromLawnmowerAAndUndulateSNavigatesTheCurrentDiveHonestly) {
  const IdentifyResult id = identifyOn({"lawnmower_a", "undulate_s"});
  ASSERT_EQ(id.dives.size(), 2u);
  // With 30 s segments the joint fit keeps the steady sway of level flight
  // (2.85 / 12.2 m with 10 s segments: a cross-track drift on the second leg). Measured 2.10 /
  // 7.99 m with one ship noise, the maximum at the end of the second leg (395 s, across the line
  // of sight); 1.65 / 5.87 m once the ship's manoeuvre detector held the ship stiff on its
  // straight runs, and 1.59 / 6.07 m (the maximum at 72 s, in the first 100 s) once the yaw
  // started anti-correlated with the compass bias (2026-12-24; docs/can_nav_consistency.md),
  // and 1.53 / 5.86 m with the soft band past the gates and a tenth of each
  // range-rate fused at its TOA: issue 10's bounds.
  // Told a profile: 1.68 / 6.08 m (1.53 / 5.86 m when the speed was taken as exact); the
  // maximum at 72 s, as with model a. Issue 10's RMSE bound, its maximum with 0.1 m.
  expectHonest("lawnmower_current_a (model a+u, profile)",
               navigate(withProfile("lawnmower_current_a"), id.model), {2.0, 6.2});
  expectHonest("undulate_s (model a+u)", navigate("undulate_s", id.model), {3.0, 7.0});
}

// Issue 21: a sound speed 1 % off (what the modem driver's 1500 m/s default is, near enough, in
// 1482 m/s water), no profile: the range-scale state must find it and stay honest. Before it,
// these copies were 49-70 % inside 3 sigma with a mean NEES of 9-15 (docs/sound_speed.md).
// Bounds: the (>= 95 % inside 3 sigma, mean NEES 0.5-3, RMSE within 1.25 x the same dive
// told the right constant); measured 100 %, 1.3-2.0, and 0.95-1.06 x.
TEST(Workflow, ASoundSpeedOnePercentOffIsFoundAndStaysHonest) {
  const IdentifyResult id = identifyOn({"lawnmower_a"});
  for (const char* source : {"lawnmower_a", "lawnmower_current_a", "undulate_s"}) {
    const Navigated right = navigate(source, id.model);
    for (const char* percent : {"1", "-1"}) {
      const std::string label = std::string(source) + " told " + percent + " %";
      const Navigated n = navigate(harderCopy(std::string(source) + "_ss" + percent, "soundspeed",
                                              source, std::string("--percent ") + percent),
                                   id.model);
      std::printf(
          "%s: RMSE %.2f m (%.2f x), inside 3-sigma %.1f %%, mean NEES %.2f, scale %.4f "
          "+- %.4f\n",
          label.c_str(), n.metrics.xy_rmse, n.metrics.xy_rmse / right.metrics.xy_rmse,
          100.0 * n.metrics.inside_3sigma, n.metrics.nees_mean, n.run.final_estimate.range_scale,
          n.run.final_estimate.range_scale_sigma);
      EXPECT_GE(n.metrics.inside_3sigma, 0.95) << label;
      EXPECT_GE(n.metrics.nees_mean, 0.5) << label;
      EXPECT_LE(n.metrics.nees_mean, 3.0) << label;
      EXPECT_LE(n.metrics.xy_rmse, 1.25 * right.metrics.xy_rmse) << label;
      // Its sign at least: told too fast a speed, the ranges read long (s > 0).
      EXPECT_GT(std::atof(percent) * n.run.final_estimate.range_scale, 0.0) << label;
    }
  }
}

// Issue 21: 3 % of the ranges with a TOA a whole second off (the host clock's second, not the
// modem's): each is repaired and counted, and nothing else changes by more than 5 %.
TEST(Workflow, WrongToaSecondsAreRepairedAndCounted) {
  const IdentifyResult id = identifyOn({"lawnmower_a"});
  for (const char* source : {"lawnmower_a", "lawnmower_current_a"}) {
    const Navigated clean = navigate(source, id.model);
    const std::string dir =
        harderCopy(std::string(source) + "_clock", "clock", source, "--seed 7 --wrong-second 0.03");
    const Navigated n = navigate(dir, id.model);
    // The copy lists the packets it broke.
    std::ifstream meta(dir + "/meta.json");
    const std::string text((std::istreambuf_iterator<char>(meta)),
                           std::istreambuf_iterator<char>());
    const size_t at = text.find("\"wrong_second_rows\"");
    ASSERT_NE(at, std::string::npos);
    const std::string list = text.substr(at, text.find(']', at) - at);
    const size_t wrong = static_cast<size_t>(std::count(list.begin(), list.end(), ',')) + 1;
    ASSERT_GE(wrong, 2u) << list;
    const auto found = n.run.rejections.find("clock_second_repaired:range");
    const uint64_t repaired = found == n.run.rejections.end() ? 0 : found->second;
    std::printf("%s: %zu wrong seconds, %lu repaired; RMSE %.3f -> %.3f m\n", source, wrong,
                static_cast<unsigned long>(repaired), clean.metrics.xy_rmse, n.metrics.xy_rmse);
    EXPECT_EQ(repaired, wrong) << source;
    EXPECT_EQ(n.run.ranges_used, clean.run.ranges_used) << source;
    EXPECT_LE(std::abs(n.metrics.xy_rmse - clean.metrics.xy_rmse), 0.05 * clean.metrics.xy_rmse);
    EXPECT_LE(std::abs(n.metrics.xy_max - clean.metrics.xy_max), 0.05 * clean.metrics.xy_max);
    EXPECT_GE(n.metrics.inside_3sigma, clean.metrics.inside_3sigma - 0.05);
  }
}

// Two copies made the way make robustness makes its own, after the defaults were chosen, to see
// whether they generalize: issue 10's growing, turning current (0.08 -> 0.25 m/s, 90 deg over the
// dive) across lawnmower_a's legs, and lawnmower_current_a with the ship holding station on the
// legs' axis, where a range sees nothing across the line of sight. Before the yaw started
// anti-correlated with the compass bias and the current's rate could turn, they were 8.7 m with
// truth inside 3 sigma 71 % of the time and 15.2 m with 89 %; then 6.0 m, 92.1 % (mean NEES
// 3.90) and 12.9 m, 95.7 %; measured now 6.13 m, 91.9 % (4.42) and 12.8 m, 96.4 % (2.75). The
// issue asks >= 90 % on unseen dives with a mean NEES not far below 2; the RMSE bounds carry
// 20 %. Above, the turning current's NEES says the filter is too sure of its current for 150 s
// after the legs' geometry turns (docs/can_nav_consistency.md): 5 bounds that.
TEST(Workflow, ModelFromLawnmowerAStaysHonestOnHarderCopies) {
  const IdentifyResult id = identifyOn({"lawnmower_a"});
  struct Copy {
    const char* name;
    const char* kind;     // harder_dive.py's subcommand
    const char* source;   // the benchmark dive it copies
    const char* options;  // the rest of its command line
    double rmse;          // bound (m)
  };
  const Copy copies[] = {
      {"turning_current", "current", "lawnmower_a",
       "--seed 41 --profile turning --from 0.08 --to 0.25 --dir-deg 300 --turn-deg 90", 7.5},
      {"ship_holding_station", "ship", "lawnmower_current_a", "--seed 33 --track drift", 16.0},
  };
  for (const Copy& c : copies) {
    const Navigated n = navigate(harderCopy(c.name, c.kind, c.source, c.options), id.model);
    std::printf("%s: RMSE %.2f m, max %.2f m, inside 3-sigma %.1f %%, mean NEES %.2f\n", c.name,
                n.metrics.xy_rmse, n.metrics.xy_max, 100.0 * n.metrics.inside_3sigma,
                n.metrics.nees_mean);
    EXPECT_LE(n.metrics.xy_rmse, c.rmse) << c.name;
    EXPECT_GE(n.metrics.inside_3sigma, 0.90) << c.name;
    EXPECT_GE(n.metrics.nees_mean, 0.5) << c.name;
    EXPECT_LE(n.metrics.nees_mean, 5.0) << c.name;
  }
}
