// evaluate's accuracy scores (XY RMSE, max, final, surge and sway RMSE, current error) and its
// consistency scores (inside 3 sigma with the NEES <= 11.83 rule, mean XY NEES, mean range NIS)
// on a hand-made run against a moving truth, every expected value worked out by hand below.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include <sstream>
#include "can_tools/evaluation.h"

#include "tiny_dive.h"

using namespace can_tools;

namespace {

// Truth at 1 Hz for t = 0..10: north 2t, east -t (m), surge 1 + 0.1 t, sway 0.2 (m/s), current
// (0.01 t, 0.05) m/s; 3 m deep except at the surface (0.2 m) at t = 7 and 8.
Dive movingTruthDive(const std::string& name) {
  Dive dive;
  dive.dir = makeDive(name);
  writeTruth(dive.dir, [](int t) {
    std::ostringstream row;
    row << 2.0 * t << "," << -1.0 * t << ",0,0,0," << 1.0 + 0.1 * t << ",0.2,0,0,0,0," << 0.01 * t
        << ",0.05";
    return row.str();
  });
  return dive;
}

// An estimate row: the truth at t (interpolated by hand) plus the error (dn, de) and (du, dv).
EstimateRow offset(double t, double dn, double de, double du, double dv, double var_n, double var_e,
                   double cov_ne) {
  EstimateRow r;
  r.t = t;
  r.north_m = 2.0 * t + dn;
  r.east_m = -t + de;
  r.u = 1.0 + 0.1 * t + du;
  r.v = 0.2 + dv;
  r.var_n = var_n;
  r.var_e = var_e;
  r.cov_ne = cov_ne;
  return r;
}

RunResult handMadeRun() {
  RunResult run;
  run.estimator = "can_dyn";
  run.rows = {
      offset(-1.0, 9, 9, 0, 0, 1, 1, 0),  // before the truth: not scored
      // error (3, 4): 5 m; NEES 9/4 + 16/4 = 6.25
      offset(1.5, 3, 4, 0.3, -0.4, 4, 4, 0),
      // error (1, 0): NEES 1 / (1/11.82) = 11.82, just inside 11.83
      offset(2.5, 1, 0, -0.1, 0, 1.0 / 11.82, 1, 0),
      // error (0, -1): NEES 11.84, just outside
      offset(3.5, 0, -1, 0, 0.1, 1, 1.0 / 11.84, 0),
      // no error: NEES 0
      offset(4.5, 0, 0, 0.2, 0, 1, 1, 0),
      // error (2, -1), P = [[2 1][1 2]], P^-1 = [[2 -1][-1 2]] / 3:
      // (2*4 - 2*(2)(-1) + 2*1) / 3 = 14/3
      offset(5.5, 2, -1, 0, 0, 2, 2, 1),
      // at the surface (truth depth 0.2 m between t = 7 and 8): not scored
      offset(7.5, 50, 0, 5, 5, 1, 1, 0),
  };
  // Current estimated at the end (t = 7.5, truth (0.075, 0.05)): off by (0.03, -0.04), 0.05.
  run.final_estimate.current = Eigen::Vector2d(0.105, 0.01);
  run.innovations = {
      InnovationRow{0.0, "range", true, "", 0.2},
      InnovationRow{0.0, "range", true, "", 1.8},
      InnovationRow{0.0, "range", false, "gate", 7.0},
      InnovationRow{0.0, "range", false, "no_ship_fix", 0.0},
      InnovationRow{0.0, "range_rate", true, "", 5.0},
      InnovationRow{0.0, "ship_gps", false, "gate", 30.0},
  };
  return run;
}

}  // namespace

TEST(Scoring, AccuracyAgainstAMovingTruthByHand) {
  const Dive dive = movingTruthDive("scoring_accuracy");
  Metrics m;
  std::string err;
  ASSERT_TRUE(scoreRun(dive, handMadeRun(), 0.5, &m, &err)) << err;
  ASSERT_EQ(m.samples, 5);
  // Errors 5, 1, 1, 0, sqrt(5) m.
  EXPECT_NEAR(m.xy_rmse, std::sqrt((25.0 + 1.0 + 1.0 + 0.0 + 5.0) / 5.0), 1e-9);
  EXPECT_NEAR(m.xy_max, 5.0, 1e-9);
  EXPECT_NEAR(m.xy_final, std::sqrt(5.0), 1e-9);  // the last scored sample, not the surface one
  EXPECT_NEAR(m.surge_rmse, std::sqrt((0.09 + 0.01 + 0.0 + 0.04 + 0.0) / 5.0), 1e-9);
  EXPECT_NEAR(m.sway_rmse, std::sqrt((0.16 + 0.0 + 0.01 + 0.0 + 0.0) / 5.0), 1e-9);
  EXPECT_NEAR(m.current_error_final, 0.05, 1e-9);
  ASSERT_EQ(m.t.size(), 5u);
  EXPECT_DOUBLE_EQ(m.t.front(), 1.5);
  EXPECT_DOUBLE_EQ(m.t.back(), 5.5);
  EXPECT_NEAR(m.err[0], 5.0, 1e-9);
  EXPECT_FALSE(m.has_vehicle_dr);  // the folder has no vehicle_dr.csv
}

TEST(Scoring, InsideThreeSigmaIsNeesAtMost11_83AndMeanNees) {
  const Dive dive = movingTruthDive("scoring_nees");
  Metrics m;
  std::string err;
  ASSERT_TRUE(scoreRun(dive, handMadeRun(), 0.5, &m, &err)) << err;
  ASSERT_EQ(m.nees.size(), 5u);
  const double expected[5] = {6.25, 11.82, 11.84, 0.0, 14.0 / 3.0};
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(m.nees[i], expected[i], 1e-9) << i;
  EXPECT_NEAR(m.inside_3sigma, 4.0 / 5.0, 1e-12);  // all but 11.84
  EXPECT_NEAR(m.nees_mean, (6.25 + 11.82 + 11.84 + 0.0 + 14.0 / 3.0) / 5.0, 1e-9);
  EXPECT_DOUBLE_EQ(kNees2d3Sigma, 11.83);
}

TEST(Scoring, MeanRangeNisOverTestedRanges) {
  // Tested: the accepted ranges (0.2, 1.8) and the gated one (7.0); a range refused before any
  // innovation (no ship fix) and the other sensors do not count.
  const RunResult run = handMadeRun();
  const RangeNis n = rangeNis(run);
  EXPECT_EQ(n.tested, 3);
  EXPECT_EQ(n.accepted, 2);
  EXPECT_NEAR(n.mean, 3.0, 1e-12);
  EXPECT_NEAR(n.mean_accepted, 1.0, 1e-12);
  const Dive dive = movingTruthDive("scoring_nis");
  Metrics m;
  std::string err;
  ASSERT_TRUE(scoreRun(dive, run, 0.5, &m, &err)) << err;
  EXPECT_NEAR(m.range_nis_mean, 3.0, 1e-12);
}

TEST(Scoring, NoScoredSampleIsAnError) {
  const Dive dive = movingTruthDive("scoring_none");
  RunResult run = handMadeRun();
  run.rows = {run.rows.front(), run.rows.back()};  // before the truth, and at the surface
  Metrics m;
  std::string err;
  EXPECT_FALSE(scoreRun(dive, run, 0.5, &m, &err));
  EXPECT_NE(err.find("no submerged samples"), std::string::npos) << err;
}
