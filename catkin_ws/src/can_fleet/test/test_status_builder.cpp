// The vehicle's report builder: the latest inputs in the next report, refusals counted.
#include <gtest/gtest.h>

#include <cmath>

#include "can_fleet/core/status_builder.h"

namespace cf = can_fleet::core;

namespace {
constexpr double kT0 = 1798200000.0;

cf::NavEstimate estimate() {
  cf::NavEstimate e;
  e.time_s = kT0 - 0.5;
  e.east_m = 120.0;
  e.north_m = -40.0;
  e.depth_m = 8.0;
  e.covariance_valid = true;
  e.var_east_m2 = 9.0;
  e.var_north_m2 = 4.0;
  e.heading_valid = e.speed_valid = true;
  e.heading_rad = 1.0;
  e.speed_mps = 1.5;
  return e;
}
}  // namespace

TEST(StatusBuilder, NoEstimateYetSendsHealthAtNow) {
  cf::StatusBuilder b;
  cf::NavHealth h;
  h.estimator = "can_dyn";
  h.initialized = false;
  h.ranges_used = 0;
  b.setHealth(h);
  const cf::StatusReport r = b.next(kT0);
  EXPECT_DOUBLE_EQ(r.time_s, kT0);
  EXPECT_FALSE(r.position_valid);
  EXPECT_FALSE(r.ellipse_valid);
  EXPECT_EQ(r.estimator, cf::Estimator::kCanDyn);
  EXPECT_EQ(r.helm, cf::HelmMode::kUnknown);
  EXPECT_EQ(r.fault, cf::kFaultUnknown);
  EXPECT_EQ(r.battery_percent, cf::kBatteryUnknown);
}

TEST(StatusBuilder, LatestInputsInTheReport) {
  cf::StatusBuilder b;
  ASSERT_TRUE(b.setEstimate(estimate()));
  cf::NavHealth h;
  h.estimator = "can_kin_dvl";
  h.initialized = true;
  h.diverged = true;
  h.ranges_used = 1000;  // 1000 mod 256 = 232
  h.ranges_rejected = 7;
  b.setHealth(h);
  cf::FrontseatState f;
  f.mode = "W";
  f.error = "Sed";
  f.battery_percent = 64.6;
  f.backseat_commanding = true;
  b.setFrontseat(f);
  const cf::StatusReport r = b.next(kT0);
  EXPECT_DOUBLE_EQ(r.time_s, kT0 - 0.5);
  EXPECT_TRUE(r.position_valid);
  EXPECT_DOUBLE_EQ(r.east_m, 120.0);
  EXPECT_DOUBLE_EQ(r.north_m, -40.0);
  EXPECT_TRUE(r.ellipse_valid);
  EXPECT_NEAR(r.sigma_major_m, 3.0, 1e-12);
  EXPECT_NEAR(r.sigma_minor_m, 2.0, 1e-12);
  EXPECT_NEAR(r.orientation_rad, 0.0, 1e-12);
  EXPECT_TRUE(r.depth_valid);
  EXPECT_DOUBLE_EQ(r.depth_m, 8.0);
  EXPECT_EQ(r.estimator, cf::Estimator::kCanKinDvl);
  EXPECT_TRUE(r.initialized && r.diverged);
  EXPECT_EQ(r.ranges_used, 232u);
  EXPECT_EQ(r.ranges_rejected, 7u);
  EXPECT_EQ(r.helm, cf::HelmMode::kMission);
  EXPECT_STREQ(cf::faultCode(r.fault), "Sed");
  EXPECT_EQ(r.battery_percent, 65);
  EXPECT_TRUE(r.backseat_commanding);
  EXPECT_EQ(b.next(kT0).seq, static_cast<uint8_t>(r.seq + 1));
}

TEST(StatusBuilder, BadInputsCountedAndTheRestKept) {
  cf::StatusBuilder b;
  ASSERT_TRUE(b.setEstimate(estimate()));
  cf::NavEstimate bad = estimate();
  bad.north_m = NAN;
  EXPECT_FALSE(b.setEstimate(bad));
  EXPECT_NEAR(b.next(kT0).north_m, -40.0, 1e-12);  // the last good one
  cf::NavEstimate no_psd = estimate();
  no_psd.cov_en_m2 = 100.0;  // not positive semi-definite
  EXPECT_TRUE(b.setEstimate(no_psd));
  const cf::StatusReport r = b.next(kT0);
  EXPECT_TRUE(r.position_valid);
  EXPECT_FALSE(r.ellipse_valid);
  EXPECT_EQ(b.counters().bad_estimates, 1u);
  EXPECT_EQ(b.counters().bad_covariances, 1u);
  cf::FrontseatState f;
  f.battery_percent = -1.0;  // the driver's "not reported"
  b.setFrontseat(f);
  EXPECT_EQ(b.next(kT0).battery_percent, cf::kBatteryUnknown);
}
