// The simulated ship's track and GPS, against geometry worked out by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "can_sim/core/ship_track.h"

using can_sim::ship::NoisyGps;
using can_sim::ship::ShipSample;
using can_sim::ship::ShipTrack;
using can_sim::ship::ShipTrackParams;

namespace {
// A 100 m square flown at 2 m/s: 50 s per side, 200 s per loop.
ShipTrackParams square(bool loop) {
  ShipTrackParams p;
  p.origin_lat_deg = 41.5;
  p.origin_lon_deg = -70.6;
  p.waypoints_ne = {{0, 0}, {100, 0}, {100, 100}, {0, 100}};
  p.speed_mps = 2.0;
  p.loop = loop;
  return p;
}
}  // namespace

TEST(ShipTrack, FliesTheSquareAtItsSpeed) {
  std::string err;
  ASSERT_TRUE(ShipTrack::validate(square(true), &err)) << err;
  const ShipTrack t(square(true));
  EXPECT_DOUBLE_EQ(t.length(), 400.0);
  ShipSample s = t.at(25.0);  // half way up the first (northward) side
  EXPECT_NEAR(s.north_m, 50.0, 1e-9);
  EXPECT_NEAR(s.east_m, 0.0, 1e-9);
  EXPECT_NEAR(s.vel_north_mps, 2.0, 1e-12);
  EXPECT_NEAR(s.vel_east_mps, 0.0, 1e-12);
  s = t.at(75.0);  // half way along the eastward side
  EXPECT_NEAR(s.north_m, 100.0, 1e-9);
  EXPECT_NEAR(s.east_m, 50.0, 1e-9);
  EXPECT_NEAR(s.vel_east_mps, 2.0, 1e-12);
  s = t.at(125.0);  // southward along east = 100
  EXPECT_NEAR(s.north_m, 50.0, 1e-9);
  EXPECT_NEAR(s.east_m, 100.0, 1e-9);
  EXPECT_NEAR(s.vel_north_mps, -2.0, 1e-12);
  s = t.at(175.0);  // the closing leg, westward along north = 0
  EXPECT_NEAR(s.north_m, 0.0, 1e-9);
  EXPECT_NEAR(s.east_m, 50.0, 1e-9);
  EXPECT_NEAR(s.vel_east_mps, -2.0, 1e-12);
  s = t.at(200.0 + 25.0);  // the second loop repeats the first
  EXPECT_NEAR(s.north_m, 50.0, 1e-9);
  EXPECT_NEAR(s.east_m, 0.0, 1e-9);
  s = t.at(-10.0);  // before the start it waits at the first waypoint
  EXPECT_NEAR(s.north_m, 0.0, 1e-9);
}

TEST(ShipTrack, StopsAtTheLastWaypointWithoutLoop) {
  const ShipTrack t(square(false));
  EXPECT_DOUBLE_EQ(t.length(), 300.0);
  const ShipSample s = t.at(1000.0);
  EXPECT_NEAR(s.north_m, 0.0, 1e-9);
  EXPECT_NEAR(s.east_m, 100.0, 1e-9);
  EXPECT_EQ(s.vel_north_mps, 0.0);
  EXPECT_EQ(s.vel_east_mps, 0.0);
}

TEST(ShipTrack, SpeedIsConstantAlongTheTrack) {
  ShipTrackParams p = square(true);
  p.waypoints_ne = {{0, 0}, {30, 40}, {30, 40}, {-20, 40}};  // a repeated waypoint, a 3-4-5 leg
  std::string err;
  ASSERT_TRUE(ShipTrack::validate(p, &err)) << err;
  const ShipTrack t(p);
  const double dt = 0.1;
  for (double s = 0.0; s < 2 * t.length() / p.speed_mps; s += 0.37) {
    const ShipSample a = t.at(s), b = t.at(s + dt);
    const double v = std::hypot(a.vel_north_mps, a.vel_east_mps);
    EXPECT_NEAR(v, 2.0, 1e-9) << s;
    // Away from corners, the position advances by speed * dt.
    const double step = std::hypot(b.north_m - a.north_m, b.east_m - a.east_m);
    EXPECT_LE(step, 2.0 * dt + 1e-9) << s;
  }
}

TEST(ShipTrack, GeodeticPositionMatchesTheMetres) {
  const ShipTrack t(square(true));
  const ShipSample s = t.at(50.0);  // (100 N, 0 E)
  // WGS-84 at 41.5 deg: one degree of latitude is M pi / 180 = 111.064 km (meridian radius of
  // curvature M), one of longitude N cos(lat) pi / 180 = 83.496 km (prime vertical N).
  EXPECT_NEAR(s.lat_deg - 41.5, 100.0 / 111064.0, 1e-8);
  EXPECT_NEAR(s.lon_deg, -70.6, 1e-9);
  // (100 N, 100 E): 5e-8 deg (4 mm) allows for the tangent plane against the ellipsoid.
  const ShipSample e = t.at(100.0);
  EXPECT_NEAR(e.lon_deg + 70.6, 100.0 / 83496.0, 5e-8);
}

TEST(ShipTrack, RejectsUnusableTracks) {
  std::string err;
  ShipTrackParams p = square(true);
  p.waypoints_ne.resize(1);
  EXPECT_FALSE(ShipTrack::validate(p, &err));
  p = square(true);
  p.waypoints_ne = {{5, 5}, {5, 5}};
  EXPECT_FALSE(ShipTrack::validate(p, &err));
  p = square(true);
  p.speed_mps = 0.0;
  EXPECT_FALSE(ShipTrack::validate(p, &err));
  p = square(true);
  p.waypoints_ne[2].first = std::nan("");
  EXPECT_FALSE(ShipTrack::validate(p, &err));
  p = square(true);
  p.origin_lat_deg = 95.0;
  EXPECT_FALSE(ShipTrack::validate(p, &err));
  p = square(true);
  p.transducer_depth_m = -1.0;
  EXPECT_FALSE(ShipTrack::validate(p, &err));
}

TEST(NoisyGps, NoiseHasTheStatedSigmaAndNoBias) {
  const ShipTrack t(square(true));
  NoisyGps gps(1.5, 42);
  const ShipSample truth = t.at(10.0);
  const int n = 20000;
  double sn = 0, se = 0, snn = 0, see = 0, sne = 0;
  for (int i = 0; i < n; ++i) {
    const ShipSample m = gps.measure(truth, t.frame());
    const double dn = m.north_m - truth.north_m, de = m.east_m - truth.east_m;
    sn += dn;
    se += de;
    snn += dn * dn;
    see += de * de;
    sne += dn * de;
    // The geodetic fix is the noisy position, not the true one.
    const Eigen::Vector3d ned = t.frame().toNed(m.lat_deg, m.lon_deg);
    ASSERT_NEAR(ned(0), m.north_m, 1e-6);
    ASSERT_NEAR(ned(1), m.east_m, 1e-6);
  }
  // Standard errors: mean 1.5 / sqrt(n) = 0.011 m; sigma about 1.5 / sqrt(2 n) = 0.0075 m.
  EXPECT_NEAR(sn / n, 0.0, 0.05);
  EXPECT_NEAR(se / n, 0.0, 0.05);
  EXPECT_NEAR(std::sqrt(snn / n), 1.5, 0.04);
  EXPECT_NEAR(std::sqrt(see / n), 1.5, 0.04);
  EXPECT_NEAR(sne / n / (1.5 * 1.5), 0.0, 0.04);  // axes independent
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
