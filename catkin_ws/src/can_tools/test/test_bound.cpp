// The bound against closed forms (Fisher information of ranges on a circle, an unobservable
// axis, the ship's regression line, an integrated Ornstein-Uhlenbeck velocity), and the tool
// on dive folders without truth or DVL.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "benchmark_dives.h"
#include "can_tools/bound.h"
#include "can_tools/bound_plan.h"
#include "can_tools/dataset.h"

namespace {

using can_tools::BoundInput;
using can_tools::BoundNoise;
using can_tools::BoundRange;
using can_tools::BoundResult;
using can_tools::BoundSample;

// Only the position: a static vehicle whose velocity is known, no current, bias or scale, a
// ship known exactly.
BoundNoise positionOnly(double sigma0) {
  BoundNoise n;
  n.velocity = n.current = n.current_rate = n.heading_bias = n.range_scale = false;
  n.range_rate = false;
  n.q_position = 0.0;
  n.init_position_m = sigma0;
  n.init_ship_position_m = 0.0;
  n.init_ship_velocity_mps = 0.0;
  return n;
}

// A static vehicle at the origin, depth `depth`, one sample and one row a second over [0, T].
BoundInput staticVehicle(double T, double depth) {
  BoundInput in;
  for (int t = 0; t <= static_cast<int>(T); ++t) {
    BoundSample s;
    s.t = t;
    s.depth_m = depth;
    in.samples.push_back(s);
    in.output_times.push_back(t);
  }
  return in;
}

BoundRange rangeFrom(double toa, double bearing, double radius, double ship_depth) {
  BoundRange r;
  r.toa = toa;
  r.tol = toa - 0.1;
  r.ship_north_m = radius * std::cos(bearing);
  r.ship_east_m = radius * std::sin(bearing);
  r.ship_depth_m = ship_depth;
  r.has_range_rate = false;
  return r;
}

// N ranges from a ship on a circle: J = sum u u' / sigma_r^2 with |u_h| = R / slant, and
// evenly spread bearings give sum cos^2 = sum sin^2 = N / 2, sum cos sin = 0.
TEST(Bound, RangesOnACircleMatchTheFisherInformation) {
  const int N = 12;
  const double radius = 100.0, depth = 30.0, ship_depth = 1.0, sigma_r = 1.0, sigma0 = 1e3;
  BoundInput in = staticVehicle(10.0 * N + 5.0, depth);
  for (int k = 0; k < N; ++k)
    in.ranges.push_back(rangeFrom(5.0 + 10.0 * k, 2.0 * M_PI * k / N, radius, ship_depth));
  BoundNoise noise = positionOnly(sigma0);
  noise.sigma_range_m = sigma_r;
  BoundResult r;
  std::string err;
  ASSERT_TRUE(can_tools::computeBound(in, noise, &r, &err)) << err;
  ASSERT_EQ(r.rows.size(), in.output_times.size());
  EXPECT_EQ(r.ranges_fused, N);
  const double dz = depth - ship_depth;
  const double horizontal2 = radius * radius / (radius * radius + dz * dz);  // |u_h|^2
  const double J = 1.0 / (sigma0 * sigma0) + N * horizontal2 / (2.0 * sigma_r * sigma_r);
  const double expected = 1.0 / std::sqrt(J);
  EXPECT_NEAR(r.rows.back().sigma_north_m, expected, 1e-9);
  // With a vague prior: sigma_r sqrt(2 / N) slant / R.
  EXPECT_NEAR(r.rows.back().sigma_north_m, sigma_r * std::sqrt(2.0 / N) / std::sqrt(horizontal2),
              1e-5);
  EXPECT_NEAR(r.rows.back().sigma_east_m, expected, 1e-9);
  // Nothing moves, so the whole dive's information holds at every time for the smoother.
  EXPECT_NEAR(r.rows.front().smoothed_sigma_north_m, expected, 1e-6);
  EXPECT_NEAR(r.rows.front().smoothed_sigma_east_m, expected, 1e-6);
  EXPECT_NEAR(r.rows.front().sigma_north_m, sigma0, 1e-9);  // before the first range
}

// The ship's position noise adds to each range's variance along the line of sight.
TEST(Bound, ShipNoiseAddsAlongTheLineOfSight) {
  const int N = 8;
  const double radius = 80.0, depth = 20.0, sigma_r = 1.5, sigma_ship = 2.0, sigma0 = 1e3;
  BoundInput in = staticVehicle(10.0 * N + 5.0, depth);
  for (int k = 0; k < N; ++k)
    in.ranges.push_back(rangeFrom(5.0 + 10.0 * k, 2.0 * M_PI * k / N, radius, 0.0));
  BoundNoise noise = positionOnly(sigma0);
  noise.sigma_range_m = sigma_r;
  noise.init_ship_position_m = sigma_ship;  // no fixes: the ship keeps its prior
  BoundResult r;
  std::string err;
  ASSERT_TRUE(can_tools::computeBound(in, noise, &r, &err)) << err;
  const double h2 = radius * radius / (radius * radius + depth * depth);
  const double var = sigma_r * sigma_r + sigma_ship * sigma_ship * h2;
  const double J = 1.0 / (sigma0 * sigma0) + N * h2 / (2.0 * var);
  EXPECT_NEAR(r.rows.back().sigma_north_m, 1.0 / std::sqrt(J), 1e-9);
}

// Ranges from one bearing say nothing across it: east keeps its prior exactly.
TEST(Bound, OneBearingLeavesTheCrossAxisToThePrior) {
  const int N = 10;
  const double radius = 200.0, depth = 50.0, sigma_r = 1.0, sigma0 = 5.0;
  BoundInput in = staticVehicle(10.0 * N + 5.0, depth);
  for (int k = 0; k < N; ++k) in.ranges.push_back(rangeFrom(5.0 + 10.0 * k, 0.0, radius, 0.0));
  BoundNoise noise = positionOnly(sigma0);
  noise.sigma_range_m = sigma_r;
  BoundResult r;
  std::string err;
  ASSERT_TRUE(can_tools::computeBound(in, noise, &r, &err)) << err;
  const double h2 = radius * radius / (radius * radius + depth * depth);
  const double J = 1.0 / (sigma0 * sigma0) + N * h2 / (sigma_r * sigma_r);
  EXPECT_NEAR(r.rows.back().sigma_north_m, 1.0 / std::sqrt(J), 1e-9);
  EXPECT_NEAR(r.rows.back().sigma_east_m, sigma0, 1e-9);
  EXPECT_NEAR(r.rows.front().smoothed_sigma_east_m, sigma0, 1e-9);
}

// A velocity error with the model's damping -1/tau and white acceleration noise q is an
// Ornstein-Uhlenbeck process; the position it drives has, from a known start,
// var = q^2 tau^2 (t - 2 tau (1 - e^{-t/tau}) + tau / 2 (1 - e^{-2t/tau})); tau -> infinity
// gives the integrated random walk q^2 t^3 / 3.
TEST(Bound, DampedVelocityErrorMatchesTheIntegratedOrnsteinUhlenbeck) {
  const double T = 300.0, tau = 10.0, q_surge = 0.03, q_sway = 0.005;
  BoundInput in = staticVehicle(T, 10.0);
  for (BoundSample& s : in.samples) s.damping = Eigen::Vector3d(-1.0 / tau, 0.0, 0.0).asDiagonal();
  BoundNoise noise = positionOnly(0.0);
  noise.velocity = true;
  noise.init_surge_mps = noise.init_sway_mps = 0.0;
  noise.q_surge = q_surge;
  noise.q_sway = q_sway;
  BoundResult r;
  std::string err;
  ASSERT_TRUE(can_tools::computeBound(in, noise, &r, &err)) << err;
  for (double t : {20.0, 100.0, 300.0}) {
    const auto& row = r.rows[static_cast<size_t>(t)];
    const double ou =
        q_surge * q_surge * tau * tau *
        (t - 2.0 * tau * (1.0 - std::exp(-t / tau)) + tau / 2.0 * (1.0 - std::exp(-2.0 * t / tau)));
    EXPECT_NEAR(row.sigma_north_m, std::sqrt(ou), 1e-3 * std::sqrt(ou)) << t;  // heading 0: north
    EXPECT_NEAR(row.sigma_east_m, q_sway * std::sqrt(t * t * t / 3.0), 1e-6) << t;
  }
}

// A ship with no process noise and an unknown velocity: its smoothed position is the
// least-squares line through the fixes, var = sigma^2 (1/N + (t - tbar)^2 / Sxx), and its
// velocity's var = sigma^2 / Sxx.
TEST(Bound, ShipFilterIsTheRegressionLine) {
  BoundNoise n;
  n.q_ship_accel = n.q_ship_position = 0.0;
  // Vague against the fixes' information (about 1e-7 of it), not so vague that the prior's
  // round-off shows.
  n.init_ship_position_m = 1e3;
  n.init_ship_velocity_mps = 1e2;
  n.sigma_ship_gps_m = 1.5;
  const int N = 21;
  std::vector<double> t;
  for (int k = 0; k < N; ++k) t.push_back(k);
  const can_tools::ShipBound ship(t, n);
  const double tbar = (N - 1) / 2.0, s2 = n.sigma_ship_gps_m * n.sigma_ship_gps_m;
  double sxx = 0.0;
  for (double x : t) sxx += (x - tbar) * (x - tbar);
  for (double x : {0.0, 5.0, tbar, 20.0}) {
    const auto v = ship.at(x, true);
    const double pos = s2 * (1.0 / N + (x - tbar) * (x - tbar) / sxx);
    EXPECT_NEAR(v.position_m2, pos, 1e-5 * pos) << x;
    EXPECT_NEAR(v.velocity_m2s2, s2 / sxx, 1e-5 * s2 / sxx) << x;
  }
  // The filter at the last fix has seen every fix: the regression line's variance there too.
  const double last = s2 * (1.0 / N + (20.0 - tbar) * (20.0 - tbar) / sxx);
  EXPECT_NEAR(ship.at(20.0, false).position_m2, last, 1e-5 * last);
  EXPECT_GT(ship.at(5.0, false).position_m2, ship.at(5.0, true).position_m2);
}

// With process noise the smoother's bound is below the filter's, except at the end where they
// meet.
TEST(Bound, SmootherBelowFilterMeetingAtTheEnd) {
  const double T = 600.0;
  BoundInput in = staticVehicle(T, 20.0);
  for (int k = 0; k < 40; ++k) in.ranges.push_back(rangeFrom(10.0 + 15.0 * k, 0.7 * k, 150.0, 1.0));
  BoundNoise noise = positionOnly(3.0);
  noise.q_position = 0.05;
  BoundResult r;
  std::string err;
  ASSERT_TRUE(can_tools::computeBound(in, noise, &r, &err)) << err;
  for (const auto& row : r.rows) {
    EXPECT_LE(row.smoothed_sigma_north_m, row.sigma_north_m + 1e-12);
    EXPECT_LE(row.smoothed_sigma_east_m, row.sigma_east_m + 1e-12);
  }
  EXPECT_NEAR(r.rows.back().smoothed_sigma_north_m, r.rows.back().sigma_north_m, 1e-9);
  const auto& mid = r.rows[300];
  EXPECT_LT(mid.smoothed_sigma_north_m, 0.9 * mid.sigma_north_m);
}

// A dive's bound with its slow states known: a state with no prior and no random walk carries
// nothing, so knowing a still current is the bound without one; not knowing it costs.
TEST(Bound, KnownSlowStatesAreTheBoundWithoutThem) {
  BoundInput in = staticVehicle(600.0, 20.0);
  for (int k = 0; k < 40; ++k) in.ranges.push_back(rangeFrom(10.0 + 15.0 * k, 0.7 * k, 150.0, 1.0));
  BoundNoise none = positionOnly(3.0);
  none.q_position = 0.05;
  BoundNoise unknown = none;
  unknown.current = true;
  unknown.init_current_mps = 0.05;
  unknown.q_current = 0.0;
  BoundNoise known = unknown;
  can_tools::knowSlowStates(&known);
  BoundResult r_none, r_unknown, r_known;
  std::string err;
  ASSERT_TRUE(can_tools::computeBound(in, none, &r_none, &err)) << err;
  ASSERT_TRUE(can_tools::computeBound(in, unknown, &r_unknown, &err)) << err;
  ASSERT_TRUE(can_tools::computeBound(in, known, &r_known, &err)) << err;
  ASSERT_EQ(r_known.rows.size(), r_none.rows.size());
  for (size_t i = 0; i < r_none.rows.size(); ++i) {
    EXPECT_NEAR(r_known.rows[i].sigma_north_m, r_none.rows[i].sigma_north_m, 1e-9);
    EXPECT_NEAR(r_known.rows[i].smoothed_sigma_east_m, r_none.rows[i].smoothed_sigma_east_m, 1e-9);
    EXPECT_GE(r_unknown.rows[i].sigma_north_m, r_none.rows[i].sigma_north_m - 1e-12);
  }
  EXPECT_GT(can_tools::boundRms(r_unknown, false), 1.05 * can_tools::boundRms(r_none, false));
  // One noise for the filter's columns and another for the smoother's: each as its own run.
  BoundResult merged;
  ASSERT_TRUE(can_tools::computeBound(in, unknown, &merged, &err, &none)) << err;
  ASSERT_EQ(merged.rows.size(), r_none.rows.size());
  for (size_t i = 0; i < merged.rows.size(); ++i) {
    EXPECT_EQ(merged.rows[i].smoothed_sigma_north_m, r_none.rows[i].smoothed_sigma_north_m);
    EXPECT_EQ(merged.rows[i].sigma_north_m, r_unknown.rows[i].sigma_north_m);
  }
}

TEST(Bound, RefusesUnsortedOrNonFiniteInput) {
  BoundInput in = staticVehicle(10.0, 5.0);
  in.samples[3].t = in.samples[2].t;
  BoundResult r;
  std::string err;
  EXPECT_FALSE(can_tools::computeBound(in, positionOnly(1.0), &r, &err));
  EXPECT_NE(err.find("sample 3"), std::string::npos) << err;
  in = staticVehicle(10.0, 5.0);
  in.samples[4].north_m = std::nan("");
  EXPECT_FALSE(can_tools::computeBound(in, positionOnly(1.0), &r, &err));
  EXPECT_NE(err.find("not finite"), std::string::npos) << err;
  EXPECT_FALSE(can_tools::computeBound(BoundInput(), positionOnly(1.0), &r, &err));
}

// ---------------------------------------------------------------------------------------------
// The tool.

struct ToolRun {
  int code = -1;
  std::string stderr_text;
};

ToolRun runBound(const std::string& args) {
  const std::string log = std::string(::testing::TempDir()) + "/bound_stderr.txt";
  const std::string cmd = std::string(CAN_TOOLS_BOUND) + " " + args + " >/dev/null 2>" + log;
  const int status = std::system(cmd.c_str());
  ToolRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream f(log);
  std::stringstream ss;
  ss << f.rdbuf();
  r.stderr_text = ss.str();
  return r;
}

std::string tempDir(const std::string& name) {
  const std::string dir = std::string(::testing::TempDir()) + "/" + name;
  std::system(("rm -rf " + dir + " && mkdir -p " + dir).c_str());
  return dir;
}

// bound.csv has the exact header, finite values, one row a second, smoother <= filter.
void checkBoundCsv(const std::string& path, size_t min_rows) {
  std::ifstream f(path);
  ASSERT_TRUE(f.good()) << path;
  std::string line;
  std::getline(f, line);
  EXPECT_EQ(line, "t,sigma_north_m,sigma_east_m,smoothed_sigma_north_m,smoothed_sigma_east_m");
  size_t rows = 0;
  double t_prev = -1.0;
  while (std::getline(f, line)) {
    double v[5];
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3], &v[4]),
              5)
        << line;
    for (double x : v) ASSERT_TRUE(std::isfinite(x)) << line;
    if (t_prev >= 0.0) {
      EXPECT_GE(v[0] - t_prev, 1.0 - 1e-6) << line;
    }
    EXPECT_EQ(v[0], std::round(v[0])) << line;
    EXPECT_GT(v[1], 0.0);
    EXPECT_LE(v[3], v[1] + 1e-4) << line;
    EXPECT_LE(v[4], v[2] + 1e-4) << line;
    t_prev = v[0];
    ++rows;
  }
  EXPECT_GE(rows, min_rows);
}

TEST(BoundTool, RefusesAMissingDiveFolder) {
  const ToolRun r = runBound("--dataset /nonexistent/dive --out " + tempDir("bound_missing"));
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.stderr_text.find("/nonexistent/dive is not a dive folder"), std::string::npos)
      << r.stderr_text;
}

TEST(BoundTool, RefusesBadArgumentsAndBadCsv) {
  EXPECT_EQ(runBound("--dataset x").code, 2);  // no --out
  EXPECT_EQ(runBound("--dataset x --out y --bogus").code, 2);
  const std::string dir = tempDir("bound_bad_csv");
  std::ofstream(dir + "/v.csv") << "north_m,east_m\n0,0\n100,abc\n";
  std::ofstream(dir + "/s.csv") << "north_m,east_m\n0,50\n100,50\n";
  ToolRun r = runBound("--plan-vehicle " + dir + "/v.csv --plan-ship " + dir + "/s.csv --out " +
                       dir + "/out --no-figures");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.stderr_text.find("v.csv: line 3: 'abc' is not a finite number"), std::string::npos)
      << r.stderr_text;
  std::ofstream(dir + "/v.csv") << "north_m,east_m,heading\n0,0,1\n100,0,1\n";
  r = runBound("--plan-vehicle " + dir + "/v.csv --plan-ship " + dir + "/s.csv --out " + dir +
               "/out --no-figures");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.stderr_text.find("unknown column 'heading'"), std::string::npos) << r.stderr_text;
}

TEST(BoundTool, RefusesABadTrack) {
  const std::string dive = benchmarkDive("lawnmower_a");
  const std::string dir = tempDir("bound_bad_track");
  std::ofstream(dir + "/estimate.csv") << "t,north_m,east_m,depth_m,u_mps\n1513004400,0,0,1,1\n";
  const ToolRun r = runBound("--dataset " + dive + " --track " + dir + "/estimate.csv --out " +
                             dir + "/out --no-figures");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.stderr_text.find("estimate.csv"), std::string::npos) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("v_mps"), std::string::npos) << r.stderr_text;
}

TEST(BoundTool, PlansAMission) {
  const std::string dir = tempDir("bound_plan");
  std::ofstream(dir + "/v.csv") << "north_m,east_m,depth_m\n0,0,15\n400,0,15\n400,60,15\n0,60,\n";
  std::ofstream(dir + "/s.csv") << "north_m,east_m,speed_mps\n200,-100,\n200,160,0.5\n";
  const ToolRun r = runBound("--plan-vehicle " + dir + "/v.csv --plan-ship " + dir +
                             "/s.csv --speed 1.4 --estimator can_dyn --out " + dir + "/out");
  ASSERT_EQ(r.code, 0) << r.stderr_text;
  checkBoundCsv(dir + "/out/bound.csv", 500);  // 860 m at 1.4 m/s
  EXPECT_TRUE(can_tools::fileExists(dir + "/out/bound_plan.png"));
}

// On a copy of a shared dive with no truth.csv and no DVL (and no vehicle DR).
TEST(BoundTool, RunsWithoutTruthOrDvl) {
  const std::string src = benchmarkDive("lawnmower_a");
  ASSERT_TRUE(can_tools::fileExists(src + "/meta.json")) << src;
  const std::string dive = tempDir("bound_no_truth") + "/dive";
  ASSERT_EQ(std::system(("cp -r " + src + " " + dive + " && rm -f " + dive + "/truth.csv " + dive +
                         "/vehicle_dvl.csv " + dive + "/vehicle_dr.csv")
                            .c_str()),
            0);
  const std::string out = dive + "_bound";
  const ToolRun r = runBound("--dataset " + dive + " --estimator can_dyn --out " + out);
  ASSERT_EQ(r.code, 0) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("no --track"), std::string::npos) << r.stderr_text;
  checkBoundCsv(out + "/bound.csv", 1000);
  EXPECT_TRUE(can_tools::fileExists(out + "/bound.png"));
}

}  // namespace
