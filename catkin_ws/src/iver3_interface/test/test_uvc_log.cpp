// UVC log reader: columns by header name, units per UVC version, malformed rows skipped.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "iver3_interface/protocol/messages.h"
#include "iver3_interface/protocol/uvc_log.h"

using namespace iver3_interface;
using namespace iver3_interface::protocol;

TEST(UvcLog, Uvc47HeaderMetresAndKnots) {
  std::ifstream in(TEST_DATA_DIR "/uvc47_sample.log");
  ASSERT_TRUE(in.good());
  UvcLogReader r;
  ASSERT_TRUE(r.readHeader(in)) << r.error();
  EXPECT_EQ(r.column("Latitude"), 0);
  EXPECT_EQ(r.column("DFS Depth (m)"), 14);
  EXPECT_EQ(r.column("Fin Yaw B"), 41);
  UvcLogSample s;
  ASSERT_TRUE(r.next(in, &s));
  EXPECT_DOUBLE_EQ(*s.stamp_s, 1559743387.0);  // 2019-06-05 14:03:07 UTC (calendar.timegm)
  EXPECT_DOUBLE_EQ(*s.lat_deg, 41.525);
  EXPECT_DOUBLE_EQ(*s.lon_deg, -70.672);
  EXPECT_NEAR(*s.heading_rad, 271.3 * kDegToRad, 1e-12);
  EXPECT_NEAR(*s.pitch_rad, -2.5 * kDegToRad, 1e-12);
  EXPECT_DOUBLE_EQ(*s.depth_m, 3.25);
  EXPECT_DOUBLE_EQ(*s.altitude_m, 12.4);
  EXPECT_NEAR(*s.speed_mps, 2.5 * 1852.0 / 3600.0, 1e-12);
  EXPECT_DOUBLE_EQ(*s.fin_pitch_r, 130);
  EXPECT_DOUBLE_EQ(*s.fin_yaw_b, 129);
  EXPECT_DOUBLE_EQ(*s.motor_cmd, 180);
  EXPECT_EQ(s.error_state, "N");
  ASSERT_TRUE(r.next(in, &s));
  EXPECT_DOUBLE_EQ(*s.stamp_s, 1559743388.5);
  EXPECT_FALSE(s.altitude_m);  // empty cell
  EXPECT_EQ(s.error_state, "Sop");
  // Short row skipped; the garbage row still yields a sample with the bad cells absent.
  ASSERT_TRUE(r.next(in, &s));
  EXPECT_EQ(r.badRows(), 1u);
  EXPECT_FALSE(s.lat_deg);
  EXPECT_FALSE(s.stamp_s);
  EXPECT_FALSE(s.depth_m);
  EXPECT_DOUBLE_EQ(*s.lon_deg, -70.67204);
  EXPECT_FALSE(r.next(in, &s));
}

TEST(UvcLog, Uvc3HeaderFeetTwelveHourClockAndDuplicateNames) {
  std::ifstream in(TEST_DATA_DIR "/uvc3_sample.log");
  UvcLogOptions o;
  o.utc_offset_s = 3600.0;
  UvcLogReader r(o);
  ASSERT_TRUE(r.readHeader(in));
  UvcLogSample s;
  ASSERT_TRUE(r.next(in, &s));
  EXPECT_DOUBLE_EQ(*s.stamp_s, 1278252930.25 + 3600.0);  // 2010-07-04 14:15:30.25 + 1 h
  EXPECT_NEAR(*s.depth_m, 10.0 * 0.3048, 1e-12);         // feet before UVC 4.7
  EXPECT_NEAR(*s.altitude_m, 20.0 * 0.3048, 1e-12);
  EXPECT_NEAR(*s.speed_mps, 3.0 * 1852.0 / 3600.0, 1e-12);
  EXPECT_NEAR(*s.pitch_rad, 3.0 * kDegToRad, 1e-12);  // first "Pitch Angle", not the goal
  EXPECT_DOUBLE_EQ(*s.fin_pitch_r, 140);
  EXPECT_DOUBLE_EQ(*s.motor_cmd, 200);
  EXPECT_EQ(s.vehicle_state, "W");
}

TEST(UvcLog, DateTimeParsing) {
  EXPECT_DOUBLE_EQ(*UvcLogReader::parseDateTime("1/1/1970", "00:00:00.00"), 0.0);
  EXPECT_DOUBLE_EQ(*UvcLogReader::parseDateTime("1/1/1970", "12:00:00 AM"), 0.0);
  EXPECT_DOUBLE_EQ(*UvcLogReader::parseDateTime("3/1/20", "01:00:00"),
                   *UvcLogReader::parseDateTime("3/1/2020", "01:00:00"));
  EXPECT_DOUBLE_EQ(*UvcLogReader::parseDateTime("1/1/1970", "12:00:01 PM"), 43201.0);
  EXPECT_FALSE(UvcLogReader::parseDateTime("13/1/2020", "00:00:00"));
  EXPECT_FALSE(UvcLogReader::parseDateTime("1/1/2020", "24:00:00"));
  EXPECT_FALSE(UvcLogReader::parseDateTime("1-1-2020", "00:00:00"));
  EXPECT_FALSE(UvcLogReader::parseDateTime("1/1/2020", "13:00:00 PM"));
}

TEST(UvcLog, EmptyOrHeaderlessInput) {
  std::istringstream empty("");
  UvcLogReader r;
  EXPECT_FALSE(r.readHeader(empty));
  std::istringstream one("justonecolumn\n");
  EXPECT_FALSE(r.readHeader(one));
}
