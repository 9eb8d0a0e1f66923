#include <gtest/gtest.h>

#include <GeographicLib/LocalCartesian.hpp>

#include <cmath>

#include "moos_bridge/core/moos_grid.h"

using moos_bridge::core::GridKind;
using moos_bridge::core::MoosGrid;

TEST(LocalGrid, HandComputedPoints) {
  // Expected values from the documented formula, evaluated by hand (Python, double precision).
  MoosGrid g(41.5, -70.6, GridKind::kLocalGrid);
  ASSERT_TRUE(g.valid());
  double x, y;
  ASSERT_TRUE(g.forward(41.51, -70.59, &x, &y));
  EXPECT_NEAR(x, 832.373814, 1e-5);
  EXPECT_NEAR(y, 1111.550861, 1e-5);
  MoosGrid s(-34.0, 151.2, GridKind::kLocalGrid);  // southern, eastern hemisphere
  ASSERT_TRUE(s.forward(-33.9, 151.3, &x, &y));
  EXPECT_NEAR(x, 9229.979307, 1e-5);
  EXPECT_NEAR(y, 11120.292401, 1e-5);
  ASSERT_TRUE(g.forward(41.5, -70.6, &x, &y));
  EXPECT_EQ(x, 0.0);
  EXPECT_EQ(y, 0.0);
}

TEST(LocalGrid, AgreesWithGeodesicEastNorthNearTheOrigin) {
  // Within a few km the MOOS grid is east/north metres to well under a metre.
  MoosGrid g(41.5, -70.6, GridKind::kLocalGrid);
  GeographicLib::LocalCartesian lc(41.5, -70.6, 0.0);
  for (double dlat : {-0.02, 0.0, 0.013}) {
    for (double dlon : {-0.02, 0.007, 0.02}) {
      double x, y, e, n, u;
      ASSERT_TRUE(g.forward(41.5 + dlat, -70.6 + dlon, &x, &y));
      lc.Forward(41.5 + dlat, -70.6 + dlon, 0.0, e, n, u);
      EXPECT_NEAR(x, e, 0.5) << dlat << " " << dlon;
      EXPECT_NEAR(y, n, 0.5) << dlat << " " << dlon;
    }
  }
}

TEST(UtmGrid, CentralMeridianAndScale) {
  // On zone 19's central meridian (-69 deg) at the equator: E = 500000 m, N = 0 exactly.
  MoosGrid g(0.0, -69.0, GridKind::kUtm);
  ASSERT_TRUE(g.valid());
  double x, y;
  ASSERT_TRUE(g.forward(0.0, -69.0, &x, &y));
  EXPECT_NEAR(x, 0.0, 1e-6);
  EXPECT_NEAR(y, 0.0, 1e-6);
  // One arc-minute north on the central meridian: meridian arc times k0 = 0.9996.
  ASSERT_TRUE(g.forward(1.0 / 60.0, -69.0, &x, &y));
  EXPECT_NEAR(x, 0.0, 1e-6);
  EXPECT_NEAR(y, 1842.9 * 0.9996, 0.5);  // 1 arc-minute of latitude at the equator: 1842.9 m
  // Near the sim origin UTM and the local grid differ by UTM's scale (< 0.1 %) only.
  MoosGrid u(41.5, -70.6, GridKind::kUtm), l(41.5, -70.6, GridKind::kLocalGrid);
  double xu, yu, xl, yl;
  ASSERT_TRUE(u.forward(41.51, -70.59, &xu, &yu));
  ASSERT_TRUE(l.forward(41.51, -70.59, &xl, &yl));
  EXPECT_NEAR(xu, xl, 2.0);
  EXPECT_NEAR(yu, yl, 2.0);
}

TEST(Grid, BadInputIsRefused) {
  EXPECT_FALSE(MoosGrid(NAN, 0.0, GridKind::kLocalGrid).valid());
  EXPECT_FALSE(MoosGrid(91.0, 0.0, GridKind::kLocalGrid).valid());
  EXPECT_FALSE(MoosGrid(85.0, 0.0, GridKind::kUtm).valid());
  MoosGrid g(41.5, -70.6, GridKind::kLocalGrid);
  double x = 7, y = 7;
  EXPECT_FALSE(g.forward(NAN, -70.6, &x, &y));
  EXPECT_FALSE(g.forward(41.5, INFINITY, &x, &y));
  EXPECT_FALSE(g.forward(95.0, 0.0, &x, &y));
  EXPECT_EQ(x, 7);
  EXPECT_EQ(y, 7);
}
