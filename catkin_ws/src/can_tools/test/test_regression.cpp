// Accuracy regression on the benchmark dive lawnmower_a (read from ../shared/datasets, or
// $CAN_DATASETS). Bounds are the acceptance figures, not fitted to this dive.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "benchmark_dives.h"
#include "can_nav/config_io.h"
#include "can_tools/evaluation.h"
#include "can_tools/ros/dive_to_bag.h"

using namespace can_tools;
namespace nc = can_nav::core;

namespace {

struct Outcome {
  RunResult run;
  Metrics metrics;
};

Outcome evaluate(const std::string& dive_name, nc::Variant v) {
  Outcome o;
  Dive dive;
  std::string err;
  nc::NavParams p;
  p.applyVariant(v);
  // The shipped prior model navigates with its own overlay (config/nav_prior_model.yaml).
  if (v == nc::Variant::kCanDyn) {
    EXPECT_TRUE(can_nav::loadNavParams(std::string(CAN_NAV_CONFIG_DIR) + "/nav_prior_model.yaml",
                                       &p, &err, false))
        << err;
  }
  const std::string dir = benchmarkDive(dive_name);
  EXPECT_TRUE(readDive(dir, p.use_dvl, &dive, &err)) << err << " (set CAN_DATASETS?)";
  if (!err.empty()) return o;
  p.tol_slots = dive.meta.can_slots_s;
  nc::VehicleModel model;
  EXPECT_TRUE(can_nav::loadVehicleModel(std::string(CAN_NAV_CONFIG_DIR) + "/remus_prior_model.yaml",
                                        &model, &err))
      << err;
  EXPECT_TRUE(runDive(dive, p, model, 1.0, &o.run, &err)) << err;
  EXPECT_TRUE(scoreRun(dive, o.run, p.surface_depth, &o.metrics, &err)) << err;
  return o;
}

bool allFinite(const RunResult& r) {
  for (const auto& row : r.rows) {
    const double vals[] = {row.north_m, row.east_m, row.var_n, row.var_e, row.cov_ne, row.u, row.v};
    for (double v : vals)
      if (!std::isfinite(v)) return false;
  }
  return !r.rows.empty();
}

}  // namespace

// CAN-KIN with a DVL: accurate, and honest about it (its DVL's scale factor integrates into
// position; NavParams::applyVariant). Measured 1.05 / 2.10 / 1.31 m RMSE, 100 % inside 3 sigma,
// mean NEES 1.31 / 2.22 / 1.42 (2026-12-24); the 2.5 m bound allows for the current dive's 2.1 m.
TEST(Regression, CanKinDvlIsAccurateAndHonest) {
  for (const char* dive : {"lawnmower_a", "lawnmower_current_a", "undulate_s"}) {
    const Outcome o = evaluate(dive, nc::Variant::kCanKinDvl);
    EXPECT_LE(o.metrics.xy_rmse, 2.5) << dive;
    EXPECT_GE(o.metrics.inside_3sigma, 0.95) << dive;
    EXPECT_GE(o.metrics.nees_mean, 0.5) << dive;
    EXPECT_TRUE(allFinite(o.run)) << dive;
  }
}

TEST(Regression, CanDynWithoutDvlIsStableWithinFiveMetres) {
  for (const char* dive : {"lawnmower_a", "lawnmower_current_a"}) {
    const Outcome o = evaluate(dive, nc::Variant::kCanDyn);
    EXPECT_LE(o.metrics.xy_rmse, 5.0) << dive;
    EXPECT_TRUE(allFinite(o.run)) << dive;
    EXPECT_FALSE(o.run.diverged) << dive;
    EXPECT_GT(o.run.ranges_used, 0.9 * o.run.ranges_total) << dive;
    // innovations.csv's rows tell the same story as the counters.
    uint64_t accepted = 0, rejected = 0;
    for (const auto& r : o.run.innovations) {
      if (r.sensor != "range") continue;
      (r.accepted ? accepted : rejected) += 1;
      EXPECT_TRUE(std::isfinite(r.nis) && r.sigma[0] > 0.0) << dive;
    }
    EXPECT_EQ(accepted, o.run.ranges_used) << dive;
    EXPECT_EQ(rejected, o.run.ranges_rejected) << dive;
  }
}

TEST(Regression, CanKinWithoutDvlRunsToTheEndWithoutNan) {
  const Outcome o = evaluate("lawnmower_a", nc::Variant::kCanKin);
  EXPECT_TRUE(allFinite(o.run));
  EXPECT_GT(o.metrics.samples, 1500);
}

TEST(Regression, DeadReckoningMatchesTheVehicleDr) {
  const Outcome o = evaluate("lawnmower_a", nc::Variant::kDr);
  ASSERT_TRUE(o.metrics.has_vehicle_dr);
  // The two drift alike: once their starting offsets are removed, the tracks differ by less
  // than 20 % of the vehicle DR's own RMS error.
  EXPECT_LT(o.metrics.diff_to_vehicle_dr_aligned_rms, 0.2 * o.metrics.vehicle_dr_xy_rmse);
  // And the error itself is of the same size (the start offsets differ by a GPS fix or two).
  EXPECT_NEAR(o.metrics.xy_rmse, o.metrics.vehicle_dr_xy_rmse, 0.35 * o.metrics.vehicle_dr_xy_rmse);
}

TEST(Regression, ImportedBagNavigatesLikeTheDiveFolder) {
  // The bag path (import, then read back) must give the offline evaluator's result.
  const std::string dir = benchmarkDive("lawnmower_a");
  Dive dive;
  std::string err;
  ASSERT_TRUE(readDive(dir, false, &dive, &err)) << err;
  const std::string bag = std::string(::testing::TempDir()) + "/can_tools_test_regression.bag";
  std::map<std::string, size_t> counts, skipped;
  ASSERT_TRUE(writeDiveBag(dive, bag, BagTopics(), &counts, &err)) << err;
  Dive from_bag;
  ASSERT_TRUE(diveFromBag(bag, BagTopics(), dir, &from_bag, &skipped, &err)) << err;
  EXPECT_DOUBLE_EQ(from_bag.meta.origin_lat_deg, dive.meta.origin_lat_deg);  // truth's frame
  nc::NavParams p;
  p.applyVariant(nc::Variant::kCanDyn);
  nc::VehicleModel model;
  ASSERT_TRUE(can_nav::loadVehicleModel(std::string(CAN_NAV_CONFIG_DIR) + "/remus_prior_model.yaml",
                                        &model, &err));
  RunResult a, b;
  Metrics ma, mb;
  ASSERT_TRUE(runDive(dive, p, model, 1.0, &a, &err)) << err;
  ASSERT_TRUE(runDive(from_bag, p, model, 1.0, &b, &err)) << err;
  ASSERT_TRUE(scoreRun(dive, a, p.surface_depth, &ma, &err)) << err;
  ASSERT_TRUE(scoreRun(from_bag, b, p.surface_depth, &mb, &err)) << err;
  EXPECT_NEAR(ma.xy_rmse, mb.xy_rmse, 0.05);
  EXPECT_EQ(a.ranges_used, b.ranges_used);
}
