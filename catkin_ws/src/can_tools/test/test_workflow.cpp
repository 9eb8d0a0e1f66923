// The paper's workflow end to end: identify the model from DVL data (lawnmower_a alone, and
// lawnmower_a + undulate_s), then navigate the shared dives with can_dyn, no DVL and the default
// filter settings, and check both accuracy and honesty (truth inside 3 sigma, mean NEES) against
// truth.csv. The estimator never reads truth.csv or a DVL file here.
//
// Bounds: issue 10's where today's filter meets them (coverage >= 95 %, mean NEES >= 0.5,
// undulate_s <= 4 m / 10 m), else the measured figure with a margin of about 20 %, so that a
// regression fails the test (measured: can_nav/README.md, "Consistency").

#include <gtest/gtest.h>

#include <cstdlib>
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

  expectHonest("lawnmower_a", navigate("lawnmower_a", id.model), {2.0, 6.0});
  const Navigated c = navigate("lawnmower_current_a", id.model);
  // Issue 10's bounds. Measured 1.66 / 5.82 m; 1.70 / 6.10 m before the soft band past the gates
  // and a tenth of each range-rate fused at its TOA (the maximum then at 402 s, across the line
  // of sight at the end of the second leg, with 6.0 m at 79 s too, before the ranges tell the
  // currents apart; can_nav/README.md, "Consistency").
  expectHonest("lawnmower_current_a", c, {2.0, 6.0});
  EXPECT_GE(c.metrics.current_error_final, 0.0);
  EXPECT_LE(c.metrics.current_error_final, 0.03);
  // Depth manoeuvres the model never saw.
  expectHonest("undulate_s", navigate("undulate_s", id.model), {4.0, 10.0});

  // Open-loop surge over 60 s windows on the dive not fitted, with the current the filter
  // estimated (not the true one): what the filter's predictions are worth between ranges.
  Dive current_dvl;
  std::string err;
  ASSERT_TRUE(readDive(benchmarkDive("lawnmower_current_a"), true, &current_dvl, &err)) << err;
  OpenLoopOptions ol;
  ol.current = c.run.final_current;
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
  // started anti-correlated with the compass bias (2026-12-24; can_nav/README.md,
  // "Consistency"), and 1.53 / 5.86 m with the soft band past the gates and a tenth of each
  // range-rate fused at its TOA: issue 10's bounds.
  expectHonest("lawnmower_current_a (model a+u)", navigate("lawnmower_current_a", id.model),
               {2.0, 6.0});
  expectHonest("undulate_s (model a+u)", navigate("undulate_s", id.model), {3.0, 7.0});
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
// after the legs' geometry turns (can_nav/README.md, "Consistency"): 5 bounds that.
TEST(Workflow, ModelFromLawnmowerAStaysHonestOnHarderCopies) {
  const IdentifyResult id = identifyOn({"lawnmower_a"});
  const std::string tmp = ::testing::TempDir();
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
    const std::string dst = tmp + "/workflow_" + c.name;
    const std::string cmd = "rm -rf " + dst + " && python3 " + CAN_TOOLS_SCRIPTS_DIR +
                            "/harder_dive.py " + c.kind + " " + benchmarkDive(c.source) + " " +
                            dst + " " + c.options + " >/dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const Navigated n = navigate(dst, id.model);
    std::printf("%s: RMSE %.2f m, max %.2f m, inside 3-sigma %.1f %%, mean NEES %.2f\n", c.name,
                n.metrics.xy_rmse, n.metrics.xy_max, 100.0 * n.metrics.inside_3sigma,
                n.metrics.nees_mean);
    EXPECT_LE(n.metrics.xy_rmse, c.rmse) << c.name;
    EXPECT_GE(n.metrics.inside_3sigma, 0.90) << c.name;
    EXPECT_GE(n.metrics.nees_mean, 0.5) << c.name;
    EXPECT_LE(n.metrics.nees_mean, 5.0) << c.name;
  }
}
