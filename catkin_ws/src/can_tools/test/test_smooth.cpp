// The smooth program end to end on a short copy of lawnmower_a (its first kSeconds, rows copied
// byte for byte).
//
// Independent expectations: the filter it smooths over is evaluate's, byte for byte (recording
// changes nothing the filter outputs); the RTS terminal condition (the last smoothed row is the
// last filtered one, to a hundredth of a sigma) and the RTS covariance inequality (smoothed <=
// filtered at every row, one filter: a smoother only adds measurements); a dive without truth.csv
// and vehicle_dvl.csv still smooths, every row finite; --bound reports the RMS of the horizontal
// sigma of a file written here, worked out by hand, and refuses a file with another header.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "benchmark_dives.h"
#include "can_tools/dataset.h"
#include "dive_copy.h"

namespace {

constexpr double kSeconds = 420.0;  // the first leg, its turn and part of the second

// A number after "key": in a metrics.json; NaN when absent.
double jsonNumber(const std::string& json, const std::string& key) {
  const std::string k = "\"" + key + "\": ";
  const size_t at = json.find(k);
  return at == std::string::npos ? std::nan("")
                                 : std::strtod(json.c_str() + at + k.size(), nullptr);
}

struct Rows {
  std::vector<double> t, n, e, vn, ve, cne;
};

Rows estimate(const std::string& path) {
  Rows r;
  can_tools::Table t;
  std::string err;
  EXPECT_TRUE(can_tools::readCsv(
      path, {"t", "north_m", "east_m", "var_north_m2", "var_east_m2", "cov_north_east_m2"}, &t,
      &err))
      << err;
  if (t.rows() == 0) return r;
  r.t = t.col("t");
  r.n = t.col("north_m");
  r.e = t.col("east_m");
  r.vn = t.col("var_north_m2");
  r.ve = t.col("var_east_m2");
  r.cne = t.col("cov_north_east_m2");
  return r;
}

class Smooth : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::string pattern = std::string(::testing::TempDir()) + "/smooth_XXXXXX";
    if (!::mkdtemp(&pattern[0])) {
      ADD_FAILURE() << "cannot create " << pattern;
      return;
    }
    tmp_ = pattern;
    with_truth_ = tmp_ + "/with_truth";
    blind_ = tmp_ + "/blind";
    const std::string src = benchmarkDive("lawnmower_a");
    ok_ = truncatedCopy(src, with_truth_, kSeconds) && truncatedCopy(src, blind_, kSeconds);
    // What an estimator never needs: at sea there is no truth, and this vehicle has no DVL.
    ok_ = ok_ && std::remove((blind_ + "/truth.csv").c_str()) == 0 &&
          std::remove((blind_ + "/vehicle_dvl.csv").c_str()) == 0;
  }

  static void TearDownTestSuite() {
    const ::testing::TestSuite* suite = ::testing::UnitTest::GetInstance()->current_test_suite();
    if (!tmp_.empty() && suite && !suite->Failed() &&
        std::system(("rm -rf '" + tmp_ + "'").c_str()) != 0)
      std::cerr << "cannot remove " << tmp_ << "\n";
  }

  static Process run(const std::string& exe, const std::string& args, const std::string& out) {
    return runProcess(exe + " " + args + " --out " + tmp_ + "/" + out, tmp_ + "/" + out + "_log");
  }

  static std::string tmp_, with_truth_, blind_;
  static bool ok_;
};

std::string Smooth::tmp_, Smooth::with_truth_, Smooth::blind_;
bool Smooth::ok_ = false;

TEST_F(Smooth, RunsWithoutTruthOrDvlAndKeepsTheFilter) {
  ASSERT_TRUE(ok_);
  // No --model: the prior with its overlay, one filter; no --estimator: can_dyn.
  const Process s = run(CAN_TOOLS_SMOOTH, "--dataset " + blind_ + " --no-figures", "blind");
  ASSERT_EQ(s.rc, 0) << s.err;
  const Process e = run(CAN_TOOLS_EVALUATE,
                        "--dataset " + blind_ + " --estimator can_dyn --no-figures", "blind_eval");
  ASSERT_EQ(e.rc, 0) << e.err;
  const std::string dir = tmp_ + "/blind";
  EXPECT_EQ(slurp(dir + "/filtered/estimate.csv"), slurp(tmp_ + "/blind_eval/estimate.csv"));
  EXPECT_EQ(slurp(dir + "/filtered/state.csv"), slurp(tmp_ + "/blind_eval/state.csv"));
  EXPECT_TRUE(finiteCsv(dir + "/estimate.csv"));
  EXPECT_TRUE(finiteCsv(dir + "/state.csv"));
  // Every filtered row after the first snapshot (taken at the first output time) is smoothed.
  const Rows f = estimate(dir + "/filtered/estimate.csv"), sm = estimate(dir + "/estimate.csv");
  ASSERT_GT(f.t.size(), 300u);
  ASSERT_EQ(sm.t.size(), f.t.size() - 1);
  for (size_t i = 0; i < sm.t.size(); ++i) ASSERT_EQ(sm.t[i], f.t[i + 1]) << i;
  // No truth: no accuracy in the metrics, the run's own figures are still there.
  const std::string metrics = slurp(dir + "/metrics.json");
  EXPECT_NE(metrics.find("\"smoothed\": true"), std::string::npos) << metrics;
  EXPECT_EQ(metrics.find("xy_rmse_m"), std::string::npos) << metrics;
  EXPECT_NE(slurp(dir + "/filtered/metrics.json").find("\"smoothed\": false"), std::string::npos);
  EXPECT_NE(s.out.find("can_dyn smoothed on lawnmower_a"), std::string::npos) << s.out;
}

// With a model file the smoother runs its own model (config/nav_smoother.yaml) beside the filter:
// filtered/ is still evaluate's run byte for byte, the smoothed rows are finite, and they are
// not the smoothing of the filter's own run (the overlay turned off by --config).
TEST_F(Smooth, RunsItsOwnModelBesideTheFilter) {
  ASSERT_TRUE(ok_);
  const std::string model = std::string(CAN_NAV_CONFIG_DIR) + "/remus_prior_model.yaml";
  const std::string args = "--dataset " + with_truth_ + " --model " + model + " --no-figures";
  const Process s = run(CAN_TOOLS_SMOOTH, args, "own");
  ASSERT_EQ(s.rc, 0) << s.err;
  const Process e = run(CAN_TOOLS_EVALUATE, args + " --estimator can_dyn", "own_eval");
  ASSERT_EQ(e.rc, 0) << e.err;
  EXPECT_EQ(slurp(tmp_ + "/own/filtered/estimate.csv"), slurp(tmp_ + "/own_eval/estimate.csv"));
  EXPECT_TRUE(finiteCsv(tmp_ + "/own/estimate.csv"));
  EXPECT_TRUE(finiteCsv(tmp_ + "/own/state.csv"));
  const std::string off = tmp_ + "/no_model_error.yaml";
  FILE* f = std::fopen(off.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs("nav:\n  estimate_model_error: false\n  q_accel_linear: 0.03\n", f);
  std::fclose(f);
  const Process p = run(CAN_TOOLS_SMOOTH, args + " --config " + off, "filter_model");
  ASSERT_EQ(p.rc, 0) << p.err;
  EXPECT_EQ(slurp(tmp_ + "/filter_model/filtered/estimate.csv"),
            slurp(tmp_ + "/own_eval/estimate.csv"));
  const Rows own = estimate(tmp_ + "/own/estimate.csv");
  const Rows plain = estimate(tmp_ + "/filter_model/estimate.csv");
  ASSERT_EQ(own.t.size(), plain.t.size());
  double largest = 0.0;
  for (size_t i = 0; i < own.t.size(); ++i)
    largest = std::max(largest, std::hypot(own.n[i] - plain.n[i], own.e[i] - plain.e[i]));
  EXPECT_GT(largest, 0.01) << "the smoother's own model changed nothing";
}

TEST_F(Smooth, SmoothedCovarianceIsNeverLargerAndEndsAtTheFilter) {
  ASSERT_TRUE(ok_);
  const Process s = run(CAN_TOOLS_SMOOTH, "--dataset " + with_truth_ + " --no-figures", "single");
  ASSERT_EQ(s.rc, 0) << s.err;
  const Rows f = estimate(tmp_ + "/single/filtered/estimate.csv");
  const Rows sm = estimate(tmp_ + "/single/estimate.csv");
  ASSERT_EQ(sm.t.size() + 1, f.t.size());
  for (size_t i = 0; i < sm.t.size(); ++i) {
    Eigen::Matrix2d pf, ps;
    pf << f.vn[i + 1], f.cne[i + 1], f.cne[i + 1], f.ve[i + 1];
    ps << sm.vn[i], sm.cne[i], sm.cne[i], sm.ve[i];
    const Eigen::Vector2d ev =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(pf - ps).eigenvalues();
    // Not exact: a re-filter (a late input, a ship manoeuvre) takes the snapshots after its
    // checkpoint again, after the filter wrote those rows, so a smoothed row may stand on a
    // filtered state a few parts per million from the one written.
    ASSERT_GE(ev(0), -1e-5 * pf.trace()) << "t " << sm.t[i] << "\n" << pf << "\n" << ps;
    ASSERT_GT(ps.determinant(), 0.0) << "t " << sm.t[i];
  }
  // The terminal condition: the last smoothed row is the state given every input, which the
  // filter's last row is too, but for its Schmidt (consider) updates of the slow states: the
  // recorder's update of a snapshot is the optimal one. A hundredth of a sigma.
  const double sn = std::sqrt(f.vn.back()), se = std::sqrt(f.ve.back());
  EXPECT_NEAR(sm.n.back(), f.n.back(), 0.01 * sn);
  EXPECT_NEAR(sm.e.back(), f.e.back(), 0.01 * se);
  EXPECT_NEAR(std::sqrt(sm.vn.back()), sn, 1e-3 * sn);
  EXPECT_NEAR(std::sqrt(sm.ve.back()), se, 1e-3 * se);
  // Scored against truth, both runs.
  const double rf = jsonNumber(slurp(tmp_ + "/single/filtered/metrics.json"), "xy_rmse_m");
  const double rs = jsonNumber(slurp(tmp_ + "/single/metrics.json"), "xy_rmse_m");
  EXPECT_TRUE(std::isfinite(rf) && std::isfinite(rs)) << rf << " " << rs;
}

TEST_F(Smooth, BoundIsReportedAgainstItsRms) {
  ASSERT_TRUE(ok_);
  // Alternate rows (3, 4) and (6, 8) m for the filter: horizontal sigma 5 and 10 m, RMS
  // sqrt((25 + 100) / 2); (0.6, 0.8) m for the smoother: 1 m.
  can_tools::DiveMeta meta;
  std::string err;
  ASSERT_TRUE(can_tools::readDiveMeta(with_truth_, &meta, &err)) << err;
  std::vector<std::string> rows = {
      "t,sigma_north_m,sigma_east_m,smoothed_sigma_north_m,smoothed_sigma_east_m"};
  for (int i = 0; i < 400; ++i) {
    char line[128];
    std::snprintf(line, sizeof(line), "%.3f,%s,0.6,0.8", meta.start_utc + 10.0 + i,
                  i % 2 ? "6,8" : "3,4");
    rows.push_back(line);
  }
  writeLines(tmp_ + "/bound.csv", rows);
  const double filter_rms = std::sqrt((25.0 + 100.0) / 2.0);
  const Process s =
      run(CAN_TOOLS_SMOOTH,
          "--dataset " + with_truth_ + " --no-figures --bound " + tmp_ + "/bound.csv", "bound");
  ASSERT_EQ(s.rc, 0) << s.err;
  const std::string mf = slurp(tmp_ + "/bound/filtered/metrics.json");
  const std::string ms = slurp(tmp_ + "/bound/metrics.json");
  EXPECT_NEAR(jsonNumber(mf, "bound_rms_m"), filter_rms, 1e-4) << mf;
  EXPECT_NEAR(jsonNumber(ms, "bound_rms_m"), 1.0, 1e-6) << ms;
  EXPECT_NEAR(jsonNumber(mf, "xy_rmse_over_bound_rms"), jsonNumber(mf, "xy_rmse_m") / filter_rms,
              1e-4);
  EXPECT_NEAR(jsonNumber(ms, "xy_rmse_over_bound_rms"), jsonNumber(ms, "xy_rmse_m"), 1e-4);
  EXPECT_NE(s.out.find("bound RMS 7.91 m"), std::string::npos) << s.out;
  // evaluate takes the same file, the filter's columns.
  const Process e = run(CAN_TOOLS_EVALUATE,
                        "--dataset " + with_truth_ + " --estimator can_dyn --no-figures --bound " +
                            tmp_ + "/bound.csv",
                        "bound_eval");
  ASSERT_EQ(e.rc, 0) << e.err;
  EXPECT_NEAR(jsonNumber(slurp(tmp_ + "/bound_eval/metrics.json"), "bound_rms_m"), filter_rms,
              1e-4);
  // Another header: refused before any run, saying why.
  rows[0] = "t,sigma_n,sigma_e,smoothed_sigma_n,smoothed_sigma_e";
  writeLines(tmp_ + "/bad_bound.csv", rows);
  const Process bad = run(
      CAN_TOOLS_SMOOTH,
      "--dataset " + with_truth_ + " --no-figures --bound " + tmp_ + "/bad_bound.csv", "bad_bound");
  EXPECT_EQ(bad.rc, 1);
  EXPECT_NE(bad.err.find("smooth: --bound: "), std::string::npos) << bad.err;
}

TEST_F(Smooth, DrawsTheFiguresOfBothRuns) {
  ASSERT_TRUE(ok_);
  const Process s = run(CAN_TOOLS_SMOOTH, "--dataset " + with_truth_, "figures");
  ASSERT_EQ(s.rc, 0) << s.err;
  for (const char* f : {"track.png", "error.png", "consistency.png", "filtered/consistency.png"}) {
    struct stat st;
    EXPECT_EQ(::stat((tmp_ + "/figures/" + f).c_str(), &st), 0) << f;
  }
}

}  // namespace
