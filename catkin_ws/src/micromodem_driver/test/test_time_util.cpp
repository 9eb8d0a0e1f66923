#include <gtest/gtest.h>

#include "micromodem_driver/protocol/time_util.h"

using namespace micromodem_driver::protocol;

// Epoch values computed independently with Python's datetime (UTC).
// The calendar (epoch <-> civil, time-of-day resolution) is tested in marine_io.
TEST(TimeUtil, ParseAndFormat) {
  double t = 0;
  ASSERT_TRUE(parseCompactDateTime("20261212120006.123456", &t));
  EXPECT_NEAR(1797076806.123456, t, 1e-6);
  EXPECT_EQ("20261212120006.123456", formatCompactDateTime(t));
  EXPECT_EQ("120006.1234", formatHhmmss(t, 4));
  EXPECT_EQ("120006", formatHhmmss(t, 0));
  ASSERT_TRUE(parseIso8601("2026-12-12T12:00:01Z", &t));
  EXPECT_DOUBLE_EQ(1797076801.0, t);
  EXPECT_EQ("2026-12-12T12:00:01Z", formatIso8601(t + 0.9));
  double sod = 0;
  ASSERT_TRUE(parseHhmmss("235959.9999", &sod));
  EXPECT_NEAR(86399.9999, sod, 1e-9);
  EXPECT_FALSE(parseHhmmss("240000", &sod));
  EXPECT_FALSE(parseHhmmss("12000", &sod));
  EXPECT_FALSE(parseHhmmss("120060", &sod));
  // A bare trailing dot is a zero fraction (some firmware prints it).
  ASSERT_TRUE(parseHhmmss("120000.", &sod));
  EXPECT_DOUBLE_EQ(43200.0, sod);
  EXPECT_FALSE(parseCompactDateTime("20260230120000.0", &t));  // no 30 February
  EXPECT_FALSE(parseIso8601("2026-12-12 12:00", &t));
}
