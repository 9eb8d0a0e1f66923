#include <gtest/gtest.h>

#include <cmath>

#include "moos_bridge/core/mapping.h"

using namespace moos_bridge::core;

namespace {
std::vector<OutputRule> defaults() {
  std::vector<OutputRule> r;
  for (const char* n : {"nav_x", "nav_y", "nav_lat", "nav_long", "nav_depth", "nav_heading",
                        "nav_yaw", "nav_speed"}) {
    std::string var = n;
    for (auto& c : var) c = static_cast<char>(std::toupper(c));
    r.push_back({var, *navFieldFromName(n), 0.0});
  }
  r.push_back({"CAN_NAV_STATUS", NavField::kStatus, 1.0});
  return r;
}
const Posting* find(const std::vector<Posting>& ps, const std::string& v) {
  for (const auto& p : ps) {
    if (p.var == v) return &p;
  }
  return nullptr;
}
}  // namespace

TEST(Units, HeadingWrapsToZeroThreeSixty) {
  EXPECT_NEAR(headingDeg(0.0), 0.0, 1e-12);
  EXPECT_NEAR(headingDeg(M_PI / 2), 90.0, 1e-12);
  EXPECT_NEAR(headingDeg(-M_PI / 2), 270.0, 1e-12);
  EXPECT_NEAR(headingDeg(2 * M_PI + 0.1), 0.1 * 180 / M_PI, 1e-9);
  EXPECT_NEAR(headingDeg(-7 * M_PI), 180.0, 1e-9);
  const double h = headingDeg(-1e-17);  // rounds to 360 before the wrap
  EXPECT_GE(h, 0.0);
  EXPECT_LT(h, 360.0);
}

TEST(Units, MoosYawIsMinusHeadingInRadians) {
  // MOOS-IvP: yaw counter-clockwise from north (grid +y), i.e. -heading.
  EXPECT_NEAR(moosYaw(0.0), 0.0, 1e-12);
  EXPECT_NEAR(moosYaw(M_PI / 2), -M_PI / 2, 1e-12);     // heading east -> yaw -90 deg
  EXPECT_NEAR(moosYaw(3 * M_PI / 2), M_PI / 2, 1e-12);  // heading west -> +90 deg
  EXPECT_NEAR(moosYaw(M_PI), -M_PI, 1e-12);             // [-pi, pi)
}

TEST(Mapper, FixAndMotionToNavVariables) {
  NavMapper m(defaults(), MoosGrid(41.5, -70.6, GridKind::kLocalGrid));
  NavFix f;
  f.lat_deg = 41.51;
  f.lon_deg = -70.59;
  f.depth_m = 5.25;
  f.var_east_m2 = 4.0;
  f.var_north_m2 = 1.0;
  f.cov_en_m2 = 0.0;
  FilterHealth h;
  h.known = true;
  h.estimator = "can_dyn";
  h.initialized = true;
  h.ranges_used = 7;
  const auto ps = m.fromFix(f, h, 100.0);
  ASSERT_TRUE(find(ps, "NAV_X") && find(ps, "NAV_Y"));
  EXPECT_NEAR(find(ps, "NAV_X")->value, 832.373814, 1e-5);
  EXPECT_NEAR(find(ps, "NAV_Y")->value, 1111.550861, 1e-5);
  EXPECT_EQ(find(ps, "NAV_LAT")->value, 41.51);
  EXPECT_EQ(find(ps, "NAV_LONG")->value, -70.59);
  EXPECT_EQ(find(ps, "NAV_DEPTH")->value, 5.25);
  ASSERT_TRUE(find(ps, "CAN_NAV_STATUS"));
  EXPECT_TRUE(find(ps, "CAN_NAV_STATUS")->is_string);
  const std::string s = find(ps, "CAN_NAV_STATUS")->text;
  EXPECT_NE(s.find("sigma_major=2.000000"), std::string::npos) << s;
  EXPECT_NE(s.find("estimator=can_dyn"), std::string::npos);
  EXPECT_NE(s.find("initialized=true"), std::string::npos);
  EXPECT_NE(s.find("ranges_used=7"), std::string::npos);
  EXPECT_FALSE(find(ps, "NAV_HEADING"));  // motion fields come from odometry

  NavMotion mo;
  mo.heading_rad = 3 * M_PI / 2;
  mo.speed_mps = 1.4;
  const auto pm = m.fromMotion(mo, 100.0);
  EXPECT_NEAR(find(pm, "NAV_HEADING")->value, 270.0, 1e-9);
  EXPECT_NEAR(find(pm, "NAV_YAW")->value, M_PI / 2, 1e-9);
  EXPECT_EQ(find(pm, "NAV_SPEED")->value, 1.4);
  EXPECT_FALSE(find(pm, "NAV_X"));
}

TEST(Mapper, RateLimitsPerVariable) {
  NavMapper m(defaults(), MoosGrid(41.5, -70.6, GridKind::kLocalGrid));
  NavFix f;
  f.lat_deg = 41.5;
  f.lon_deg = -70.6;
  FilterHealth h;
  int status = 0, x = 0;
  for (int i = 0; i < 30; ++i) {  // 10 Hz for 3 s
    const auto ps = m.fromFix(f, h, 100.0 + 0.1 * i);
    status += find(ps, "CAN_NAV_STATUS") != nullptr;
    x += find(ps, "NAV_X") != nullptr;
  }
  EXPECT_EQ(x, 30);
  EXPECT_EQ(status, 3);  // 1 s interval: t = 100, 101, 102
  // A clock that jumps back does not silence the variable.
  EXPECT_TRUE(find(m.fromFix(f, h, 50.0), "CAN_NAV_STATUS"));
}

TEST(Mapper, NonFiniteIsNeverPostedAndIsCounted) {
  NavMapper m(defaults(), MoosGrid(41.5, -70.6, GridKind::kLocalGrid));
  NavFix f;
  f.lat_deg = NAN;
  f.lon_deg = -70.6;
  f.depth_m = NAN;
  const auto ps = m.fromFix(f, FilterHealth(), 1.0);
  for (const auto& p : ps) {
    EXPECT_TRUE(p.is_string) << p.var;  // only the status string, which says "unknown"
  }
  NavMotion mo;
  mo.heading_rad = NAN;
  mo.speed_mps = NAN;
  EXPECT_TRUE(m.fromMotion(mo, 1.0).empty());
  EXPECT_EQ(m.refused().at("NAV_X"), 1u);
  EXPECT_EQ(m.refused().at("NAV_DEPTH"), 1u);
  EXPECT_EQ(m.refused().at("NAV_HEADING"), 1u);
  EXPECT_EQ(m.refused().at("NAV_SPEED"), 1u);
}

TEST(Status, UnknownCovarianceAndRotatedEllipse) {
  NavFix f;
  EXPECT_LT(sigmaMajor(f), 0.0);
  EXPECT_NE(statusString(f, FilterHealth()).find("sigma_major=unknown"), std::string::npos);
  // [[2, 1], [1, 2]]: eigenvalues 3 and 1 -> major 1-sigma sqrt(3).
  f.var_east_m2 = 2.0;
  f.var_north_m2 = 2.0;
  f.cov_en_m2 = 1.0;
  EXPECT_NEAR(sigmaMajor(f), std::sqrt(3.0), 1e-12);
  f.cov_en_m2 = NAN;
  EXPECT_LT(sigmaMajor(f), 0.0);
}

TEST(Fields, Names) {
  EXPECT_FALSE(navFieldFromName("nav_z"));
  EXPECT_TRUE(isFixField(NavField::kX));
  EXPECT_FALSE(isFixField(NavField::kSpeed));
}
