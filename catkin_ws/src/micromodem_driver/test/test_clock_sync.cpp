// Clock sync tracking and the drift term of a range from a clock that lost PPS. Expected values
// are the model computed here: (c * drift * age)^2, age = observation - last sync.
#include <gtest/gtest.h>

#include <cmath>

#include "micromodem_driver/protocol/clock_sync.h"

using namespace micromodem_driver::protocol;

namespace {
constexpr double kT0 = 1797076800.0;  // host UTC (s)
constexpr double kC = 1500.0;         // m/s

double driftVariance(double drift, double age_s) {
  const double sd = kC * drift * age_s;
  return sd * sd;
}
}  // namespace

TEST(ClockSyncTracker, LastSyncLossAndForget) {
  ClockSyncTracker t;
  EXPECT_FALSE(t.lastSyncSec());
  EXPECT_FALSE(t.observe(false, kT0));  // never synced: no loss to report
  EXPECT_FALSE(t.lastSyncSec());
  EXPECT_FALSE(t.observe(true, kT0 + 1.0));
  ASSERT_TRUE(t.lastSyncSec());
  EXPECT_DOUBLE_EQ(kT0 + 1.0, *t.lastSyncSec());
  EXPECT_TRUE(t.lastObservedSynced());
  EXPECT_TRUE(t.observe(false, kT0 + 5.0));  // the loss is reported once
  EXPECT_FALSE(t.observe(false, kT0 + 6.0));
  EXPECT_DOUBLE_EQ(kT0 + 1.0, *t.lastSyncSec());  // unsynced lines do not move it
  EXPECT_FALSE(t.lastObservedSynced());
  t.observe(true, kT0 + 9.0);  // resync
  EXPECT_DOUBLE_EQ(kT0 + 9.0, *t.lastSyncSec());
  t.forgetSync();
  EXPECT_FALSE(t.lastSyncSec());
}

TEST(ClockRangeVariance, SyncedDegradedStaleNever) {
  OwttParams p;
  EXPECT_DOUBLE_EQ(1e-6, p.clock_drift);
  EXPECT_DOUBLE_EQ(600.0, p.max_unsynced_age_s);
  double v = -1.0, age = -1.0;
  // Synced: nothing added, whatever the history.
  ASSERT_EQ(OwttError::kNone, clockRangeVariance(true, std::nullopt, kT0, kC, p, &v, &age));
  EXPECT_EQ(0.0, v);
  EXPECT_EQ(0.0, age);
  // 60 s after the last sync.
  ASSERT_EQ(OwttError::kNone, clockRangeVariance(false, kT0, kT0 + 60.0, kC, p, &v, &age));
  EXPECT_DOUBLE_EQ(60.0, age);
  EXPECT_NEAR(driftVariance(1e-6, 60.0), v, 1e-15);
  EXPECT_NEAR(std::pow(1500.0 * 60e-6, 2), v, 1e-15);  // 9 cm SD
  // Scales with the configured drift.
  p.clock_drift = 1e-8;
  ASSERT_EQ(OwttError::kNone, clockRangeVariance(false, kT0, kT0 + 60.0, kC, p, &v));
  EXPECT_NEAR(driftVariance(1e-8, 60.0), v, 1e-18);
  p.clock_drift = 1e-6;
  // At the limit still kept; past it refused.
  ASSERT_EQ(OwttError::kNone, clockRangeVariance(false, kT0, kT0 + 600.0, kC, p, &v));
  EXPECT_NEAR(driftVariance(1e-6, 600.0), v, 1e-12);
  EXPECT_EQ(OwttError::kClockStale, clockRangeVariance(false, kT0, kT0 + 600.5, kC, p, &v, &age));
  EXPECT_DOUBLE_EQ(600.5, age);
  EXPECT_EQ(OwttError::kClockNeverSynced, clockRangeVariance(false, std::nullopt, kT0, kC, p, &v));
  // A host clock stepped back: age 0, not a negative (or huge) variance.
  ASSERT_EQ(OwttError::kNone, clockRangeVariance(false, kT0, kT0 - 30.0, kC, p, &v));
  EXPECT_EQ(0.0, v);
  EXPECT_EQ(OwttError::kNotFinite, clockRangeVariance(false, kT0, std::nan(""), kC, p, &v));
  EXPECT_STREQ("clock never PPS-synced", owttErrorName(OwttError::kClockNeverSynced));
  EXPECT_STREQ("clock unsynced for too long", owttErrorName(OwttError::kClockStale));
}

TEST(CheckClockParams, SignsAndWholeSecondBudget) {
  OwttParams p;
  std::string err;
  EXPECT_TRUE(checkClockParams(p, &err)) << err;
  p.clock_drift = -1e-6;
  EXPECT_FALSE(checkClockParams(p, &err));
  EXPECT_NE(std::string::npos, err.find("clock_drift")) << err;
  p.clock_drift = 1e-6;
  p.max_unsynced_age_s = -1.0;
  EXPECT_FALSE(checkClockParams(p, &err));
  EXPECT_NE(std::string::npos, err.find("max_unsynced_age_s")) << err;
  // max_host_error 0.45 s leaves 1 - 2 * 0.45 = 0.1 s for two clocks: 0.05 s each.
  p.max_unsynced_age_s = 0.049 / p.clock_drift;
  EXPECT_TRUE(checkClockParams(p, &err)) << err;
  p.max_unsynced_age_s = 0.051 / p.clock_drift;
  EXPECT_FALSE(checkClockParams(p, &err));
  p.max_host_error_s = 0.2;  // 0.6 s: 0.3 s each
  EXPECT_TRUE(checkClockParams(p, &err)) << err;
}
