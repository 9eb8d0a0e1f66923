// The paper's workflow end to end (issue 3's acceptance): identify the model from lawnmower_a's
// DVL, then navigate both shared dives with can_dyn and no DVL, with default filter settings.
// Bounds are the figures. The test reads truth.csv; the estimator never does.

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

Navigated navigate(const std::string& name, const nc::VehicleModel& model) {
  Navigated n;
  std::string err;
  nc::NavParams p;
  p.applyVariant(nc::Variant::kCanDyn);
  // No DVL file is read: the dive is loaded without it.
  EXPECT_TRUE(readDive(benchmarkDive(name), false, &n.dive, &err)) << err;
  EXPECT_FALSE(n.dive.has_dvl());
  p.tol_slots = n.dive.meta.can_slots_s;
  EXPECT_TRUE(runDive(n.dive, p, model, 1.0, &n.run, &err)) << err;
  EXPECT_TRUE(scoreRun(n.dive, n.run, p.surface_depth, &n.metrics, &err)) << err;
  return n;
}

}  // namespace

TEST(Workflow, IdentifyOnLawnmowerAThenNavigateWithoutDvl) {
  std::string err;
  Dive tuning;
  ASSERT_TRUE(readDive(benchmarkDive("lawnmower_a"), true, &tuning, &err))
      << err << " (set CAN_DATASETS?)";
  IdentificationData data;
  ASSERT_TRUE(identificationDataFromDive(tuning, &data, &err)) << err;
  IdentifyOptions opt;
  opt.verbose = false;
  opt.prop_diameter_m = tuning.meta.prop_diameter_m;
  IdentifyResult id;
  ASSERT_TRUE(identify(data, defaultIdentificationPrior(), opt, &id, &err)) << err;

  const Navigated a = navigate("lawnmower_a", id.model);
  std::printf("lawnmower_a: RMSE %.2f m, max %.2f m, inside 3-sigma %.1f %%\n", a.metrics.xy_rmse,
              a.metrics.xy_max, 100.0 * a.metrics.inside_3sigma);
  EXPECT_LE(a.metrics.xy_rmse, 2.0);
  EXPECT_LE(a.metrics.xy_max, 5.0);
  EXPECT_GE(a.metrics.inside_3sigma, 0.90);

  const Navigated c = navigate("lawnmower_current_a", id.model);
  std::printf("lawnmower_current_a: RMSE %.2f m, max %.2f m, current error %.3f m/s\n",
              c.metrics.xy_rmse, c.metrics.xy_max, c.metrics.current_error_final);
  EXPECT_LE(c.metrics.xy_rmse, 3.0);
  EXPECT_GE(c.metrics.current_error_final, 0.0);
  EXPECT_LE(c.metrics.current_error_final, 0.03);

  // Open-loop surge over 60 s windows on the dive not fitted, with the current the filter
  // estimated (not the true one): what the filter's predictions are worth between ranges.
  Dive current_dvl;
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
