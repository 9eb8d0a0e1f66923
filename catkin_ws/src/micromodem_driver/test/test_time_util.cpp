#include <gtest/gtest.h>

#include "micromodem_driver/protocol/time_util.h"

using namespace micromodem_driver::protocol;

// Epoch values computed independently with Python's datetime (UTC).
TEST(TimeUtil, CivilEpochRoundTrip) {
  CivilTime c;
  c.year = 2026;
  c.month = 12;
  c.day = 12;
  c.hour = 12;
  c.minute = 0;
  c.second = 1.0;
  EXPECT_DOUBLE_EQ(1797076801.0, civilToEpoch(c));
  const CivilTime back = epochToCivil(1709251199.0);  // 2024-02-29 23:59:59
  EXPECT_EQ(2024, back.year);
  EXPECT_EQ(2, back.month);
  EXPECT_EQ(29, back.day);
  EXPECT_EQ(23, back.hour);
  EXPECT_DOUBLE_EQ(59.0, back.second);
}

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

TEST(TimeUtil, ResolveTimeOfDayAcrossMidnight) {
  const double midnight = 1797120000.0;  // 2026-12-13 00:00:00
  // Time of day just after midnight, host clock still just before it: the next day.
  EXPECT_DOUBLE_EQ(midnight + 0.5, resolveTimeOfDay(0.5, midnight - 0.3));
  // Time of day just before midnight, host clock just after: the previous day.
  EXPECT_DOUBLE_EQ(midnight - 1.0, resolveTimeOfDay(86399.0, midnight + 0.4));
  EXPECT_DOUBLE_EQ(midnight + 3600.0, resolveTimeOfDay(3600.0, midnight + 3601.0));
}
