// Epoch values computed independently with Python's datetime (UTC).
#include <gtest/gtest.h>

#include <cmath>

#include "marine_io/civil_time.h"

using namespace marine_io;

TEST(CivilTime, DaysFromCivilKnownDates) {
  EXPECT_EQ(0, daysFromCivil(1970, 1, 1));
  EXPECT_EQ(10957, daysFromCivil(2000, 1, 1));
  EXPECT_EQ(11016, daysFromCivil(2000, 2, 29));
  EXPECT_EQ(-1, daysFromCivil(1969, 12, 31));
  EXPECT_EQ(20799, daysFromCivil(2026, 12, 12));
  int y, m, d;
  civilFromDays(11016, &y, &m, &d);
  EXPECT_EQ(2000, y);
  EXPECT_EQ(2, m);
  EXPECT_EQ(29, d);
}

TEST(CivilTime, EpochRoundTrip) {
  CivilTime c;
  c.year = 2026;
  c.month = 12;
  c.day = 12;
  c.hour = 12;
  c.second = 1.0;
  EXPECT_DOUBLE_EQ(1797076801.0, civilToEpoch(c));
  const CivilTime back = epochToCivil(1709251199.0);  // 2024-02-29 23:59:59
  EXPECT_EQ(2024, back.year);
  EXPECT_EQ(2, back.month);
  EXPECT_EQ(29, back.day);
  EXPECT_EQ(23, back.hour);
  EXPECT_EQ(59, back.minute);
  EXPECT_DOUBLE_EQ(59.0, back.second);
  // Rounds to the microsecond instead of printing second 59.9999999.
  const CivilTime r = epochToCivil(1797076801.0 - 1e-8);
  EXPECT_EQ(1, static_cast<int>(r.second));
}

TEST(CivilTime, Validity) {
  CivilTime c;
  c.year = 2026;
  c.month = 2;
  c.day = 29;
  EXPECT_FALSE(isValidCivil(c));
  c.year = 2024;
  EXPECT_TRUE(isValidCivil(c));
  c.hour = 24;
  EXPECT_FALSE(isValidCivil(c));
}

TEST(CivilTime, ResolveTimeOfDayAcrossMidnight) {
  const double midnight = 1797120000.0;  // 2026-12-13 00:00:00
  EXPECT_DOUBLE_EQ(midnight, startOfDay(midnight + 3599.5));
  // Time of day just after midnight, reference still just before it: the next day.
  EXPECT_DOUBLE_EQ(midnight + 0.5, resolveTimeOfDay(0.5, midnight - 0.3));
  // Time of day just before midnight, reference just after: the previous day.
  EXPECT_DOUBLE_EQ(midnight - 1.0, resolveTimeOfDay(86399.0, midnight + 0.4));
  EXPECT_DOUBLE_EQ(midnight + 3600.0, resolveTimeOfDay(3600.0, midnight + 3601.0));
}

TEST(CivilTime, WallClockIsUtcEpoch) {
  // After 2024-01-01 and before 2200: a sanity bound, not a precision test.
  EXPECT_GT(wallNow(), 1704067200.0);
  EXPECT_LT(wallNow(), 7258118400.0);
}
