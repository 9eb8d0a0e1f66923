// The consistency metrics of evaluate (share inside 3 sigma, mean XY NEES, mean range NIS) on a
// hand-made run whose values are worked out by hand below, not by the code under test.

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <tuple>

#include <opencv2/imgcodecs.hpp>

#include "can_tools/evaluation.h"
#include "can_tools/figures.h"
#include "tiny_dive.h"

using namespace can_tools;

namespace {

// An estimate at (n, e) with covariance [vn cne; cne ve]; lat/lon/depth unused here.
EstimateRow row(double t, double n, double e, double vn, double ve, double cne) {
  EstimateRow r;
  std::tie(r.t, r.north_m, r.east_m, r.var_n, r.var_e, r.cov_ne) = std::tie(t, n, e, vn, ve, cne);
  return r;
}

// Truth at the origin, 3 m deep, except at the surface from t = 7 s to 8 s.
Dive diveWithTruth(const std::string& name) {
  Dive dive;
  dive.dir = makeDive(name);
  writeTruth(dive.dir, [](int) { return "0,0,0,0,0,0,0,0,0,0,0,0,0"; });
  return dive;
}

RunResult handMadeRun() {
  RunResult run;
  run.estimator = "can_kin";
  run.rows = {
      row(1, 1.0, 0.0, 1.0, 1.0, 0.0),     // NEES 1
      row(2, 3.0, 0.0, 1.0, 1.0, 0.0),     // 9: inside either way
      row(3, 3.3, 0.0, 1.0, 1.0, 0.0),     // 10.89: inside 11.83, outside the old d^2 <= 9
      row(4, 0.0, 4.0, 1.0, 1.0, 0.0),     // 16: outside
      row(5, 2.0, 2.0, 2.0, 2.0, 1.0),     // [2 2] [[2 1][1 2]]^-1 [2 2]' = 8/3
      row(6, 1.0, -1.0, 2.0, 2.0, 1.0),    // [1 -1] ... = 2
      row(7.5, 50.0, 0.0, 1.0, 1.0, 0.0),  // at the surface: not scored
  };
  run.innovations = {
      InnovationRow{1.5, "range", true, "", 0.5},
      InnovationRow{2.5, "range", true, "", 1.5},
      InnovationRow{3.5, "range", false, "gate", 40.0},
      InnovationRow{4.5, "range", false, "numerical", 0.0},  // never tested: not counted
      InnovationRow{4.6, "range_rate", true, "", 3.0},       // another sensor
      InnovationRow{5.5, "vehicle_gps", false, "gate", 99.0},
  };
  return run;
}

}  // namespace

TEST(ConsistencyMetrics, InsideThreeSigmaAndMeanNeesByHand) {
  const Dive dive = diveWithTruth("consistency_nees");
  const RunResult run = handMadeRun();
  Metrics m;
  std::string err;
  ASSERT_TRUE(scoreRun(dive, run, 0.5, &m, &err)) << err;
  EXPECT_EQ(m.samples, 6);
  EXPECT_NEAR(m.inside_3sigma, 5.0 / 6.0, 1e-12);
  EXPECT_NEAR(m.nees_mean, (1.0 + 9.0 + 10.89 + 16.0 + 8.0 / 3.0 + 2.0) / 6.0, 1e-9);
  ASSERT_EQ(m.nees.size(), 6u);
  EXPECT_NEAR(m.nees[4], 8.0 / 3.0, 1e-9);
  EXPECT_NEAR(m.range_nis_mean, (0.5 + 1.5 + 40.0) / 3.0, 1e-12);
}

TEST(ConsistencyMetrics, RangeNisCountsTestedRangesOnly) {
  const RangeNis n = rangeNis(handMadeRun());
  EXPECT_EQ(n.tested, 3);
  EXPECT_EQ(n.accepted, 2);
  EXPECT_NEAR(n.mean, 14.0, 1e-12);
  EXPECT_NEAR(n.mean_accepted, 1.0, 1e-12);
  EXPECT_EQ(rangeNis(RunResult()).tested, 0);
  EXPECT_EQ(rangeNis(RunResult()).mean, 0.0);
}

TEST(ConsistencyMetrics, WrittenToMetricsJsonAndSummary) {
  const Dive dive = diveWithTruth("consistency_json");
  const RunResult run = handMadeRun();
  Metrics m;
  std::string err;
  ASSERT_TRUE(scoreRun(dive, run, 0.5, &m, &err)) << err;
  const std::string dir = makeDive("consistency_out");
  ASSERT_TRUE(writeMetrics(dir, dive, run, &m, &err)) << err;
  std::ifstream js(dir + "/metrics.json");
  const std::string s((std::istreambuf_iterator<char>(js)), std::istreambuf_iterator<char>());
  EXPECT_NE(s.find("\"inside_3sigma\": 0.833333"), std::string::npos) << s;
  EXPECT_NE(s.find("\"nees_xy_mean\": 6.92611"), std::string::npos) << s;
  EXPECT_NE(s.find("\"range_nis_mean\": 14,"), std::string::npos) << s;
  EXPECT_NE(s.find("\"range_nis_tested\": 3,"), std::string::npos) << s;
  std::ifstream md(dir + "/summary.md");
  const std::string t((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(t.find("mean XY NEES"), std::string::npos) << t;
  EXPECT_NE(t.find("mean range NIS"), std::string::npos) << t;
}

TEST(ConsistencyMetrics, FigureHasBothPanels) {
  const Dive dive = diveWithTruth("consistency_fig");
  const RunResult run = handMadeRun();
  Metrics m;
  std::string err;
  ASSERT_TRUE(scoreRun(dive, run, 0.5, &m, &err)) << err;
  const std::string png = dive.dir + "/consistency.png";
  ASSERT_TRUE(consistencyFigure(run, &m, "test", png, &err)) << err;
  const cv::Mat img = cv::imread(png);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.rows, 2 * 420);
  // Without truth only the NIS panel.
  ASSERT_TRUE(consistencyFigure(run, nullptr, "test", png, &err)) << err;
  EXPECT_EQ(cv::imread(png).rows, 420);
  EXPECT_FALSE(consistencyFigure(RunResult(), nullptr, "test", png, &err));
}
