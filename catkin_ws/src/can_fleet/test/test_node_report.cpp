// The NODE_REPORT formatter against NodeRecord's parsing rules (node_record_rules.h), and the
// map origin's geodesy against the meridian and parallel radii of WGS-84.
#include <gtest/gtest.h>

#include <cmath>

#include "can_fleet/core/node_report.h"
#include "node_record_rules.h"

namespace cf = can_fleet::core;
using can_fleet::testing::moosIsNumber;
using can_fleet::testing::nodeRecordMissing;
using can_fleet::testing::parseNodeRecord;

namespace {
cf::NodeReport sample() {
  cf::NodeReport n;
  n.name = "auv1";
  n.mode = "MISSION";
  n.x_m = -1234.5678;
  n.y_m = 0.004;
  n.speed_mps = 1.25;
  n.heading_deg = 359.99;
  n.depth_m = 12.5;
  n.lat_deg = 41.51234567;
  n.lon_deg = -70.60123456;
  n.time_s = 1798200000.123;
  return n;
}
}  // namespace

TEST(MoosIsNumber, FollowsMbUtils) {
  for (const char* s : {"1", "-1.5", ".5", "-.5", "+2", "0.00", "-0.00", "1798200000.123"}) {
    EXPECT_TRUE(moosIsNumber(s)) << s;
  }
  for (const char* s : {"", "-", "1e5", "nan", "inf", "1.2.3", "1-2", " 1", "+"}) {
    EXPECT_FALSE(moosIsNumber(s)) << s;
  }
}

TEST(NodeReport, EveryFieldParsesByNodeRecordRules) {
  const cf::NodeReport n = sample();
  std::string text, error;
  ASSERT_TRUE(cf::formatNodeReport(n, &text, &error)) << error;
  const auto r = parseNodeRecord(text);
  EXPECT_EQ(nodeRecordMissing(r), "") << text;
  EXPECT_TRUE(r.refused.empty()) << text;
  EXPECT_EQ(r.text.at("NAME"), "auv1");
  EXPECT_EQ(r.text.at("TYPE"), "UUV");
  EXPECT_EQ(r.text.at("MODE"), "MISSION");
  EXPECT_NEAR(r.numbers.at("X"), n.x_m, 0.005);
  EXPECT_NEAR(r.numbers.at("Y"), n.y_m, 0.005);
  EXPECT_NEAR(r.numbers.at("SPD"), n.speed_mps, 0.005);
  EXPECT_NEAR(r.numbers.at("HDG"), n.heading_deg, 0.005);
  EXPECT_NEAR(r.numbers.at("DEP"), n.depth_m, 0.005);
  EXPECT_NEAR(r.numbers.at("LAT"), n.lat_deg, 5e-9);
  EXPECT_NEAR(r.numbers.at("LON"), n.lon_deg, 5e-9);
  EXPECT_NEAR(r.numbers.at("TIME"), n.time_s, 5e-4);
  for (const char* k :
       {"NAME", "X", "Y", "SPD", "HDG", "DEP", "LAT", "LON", "TYPE", "MODE", "TIME"}) {
    EXPECT_NE(text.find(std::string(k) + "="), std::string::npos) << k;
  }
}

TEST(NodeReport, ExtremeNumbersStayInFixedNotation) {
  cf::NodeReport n = sample();
  n.x_m = 1e-9;
  n.y_m = -3e7;
  n.depth_m = -0.0001;
  std::string text, error;
  ASSERT_TRUE(cf::formatNodeReport(n, &text, &error));
  const auto r = parseNodeRecord(text);
  EXPECT_TRUE(r.refused.empty()) << text;
  EXPECT_EQ(text.find('e'), std::string::npos) << text;
  EXPECT_NEAR(r.numbers.at("Y"), -3e7, 0.005);
}

TEST(NodeReport, RefusesWhatNodeRecordWouldMisread) {
  std::string text = "untouched", error;
  for (const char* name : {"", "auv,1", "auv=1", "auv 1"}) {
    cf::NodeReport n = sample();
    n.name = name;
    EXPECT_FALSE(cf::formatNodeReport(n, &text, &error)) << name;
  }
  cf::NodeReport n = sample();
  n.heading_deg = NAN;
  EXPECT_FALSE(cf::formatNodeReport(n, &text, &error));
  n = sample();
  n.time_s = INFINITY;
  EXPECT_FALSE(cf::formatNodeReport(n, &text, &error));
  EXPECT_EQ(text, "untouched");
}

TEST(NodeReport, ModeNamesTheHelm) {
  cf::StatusReport r;
  r.helm = cf::HelmMode::kMission;
  EXPECT_EQ(cf::nodeReportMode(r), "MISSION");
  r.backseat_commanding = true;
  EXPECT_EQ(cf::nodeReportMode(r), "BACKSEAT");
  r = cf::StatusReport();
  EXPECT_EQ(cf::nodeReportMode(r), "UNKNOWN");
}

TEST(MapOrigin, SmallOffsetsByTheEllipsoidRadii) {
  const double a = 6378137.0, f = 1.0 / 298.257223563, e2 = f * (2 - f);
  const double lat0 = 41.5, lon0 = -70.6, phi = lat0 * M_PI / 180.0;
  const double w = 1.0 - e2 * std::sin(phi) * std::sin(phi);
  const double meridian = a * (1 - e2) / std::pow(w, 1.5);  // radius of curvature north-south
  const double normal = a / std::sqrt(w);                   // east-west
  cf::MapOrigin o(lat0, lon0);
  ASSERT_TRUE(o.valid());
  double lat = 0, lon = 0;
  ASSERT_TRUE(o.toGeodetic(0.0, 0.0, 0.0, &lat, &lon));
  EXPECT_NEAR(lat, lat0, 1e-12);
  EXPECT_NEAR(lon, lon0, 1e-12);
  ASSERT_TRUE(o.toGeodetic(0.0, 500.0, 0.0, &lat, &lon));
  EXPECT_NEAR((lat - lat0) * M_PI / 180.0 * meridian, 500.0, 0.01);
  ASSERT_TRUE(o.toGeodetic(500.0, 0.0, 0.0, &lat, &lon));
  EXPECT_NEAR((lon - lon0) * M_PI / 180.0 * normal * std::cos(phi), 500.0, 0.01);
  EXPECT_FALSE(o.toGeodetic(NAN, 0.0, 0.0, &lat, &lon));
  EXPECT_FALSE(cf::MapOrigin(95.0, 0.0).valid());
  EXPECT_FALSE(cf::MapOrigin(NAN, 0.0).valid());
}
