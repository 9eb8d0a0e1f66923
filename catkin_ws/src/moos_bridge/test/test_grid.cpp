#include <gtest/gtest.h>

#include <GeographicLib/LocalCartesian.hpp>

#include <cmath>

#include "moos_bridge/core/moos_grid.h"

using moos_bridge::core::GridKind;
using moos_bridge::core::MoosGrid;

namespace {
// @p g maps (lat, lon) (deg) to grid (x, y) (m) within @p tol_m.
void expectGrid(const MoosGrid& g, double lat, double lon, double x_m, double y_m, double tol_m) {
  double x, y;
  ASSERT_TRUE(g.forward(lat, lon, &x, &y)) << lat << " " << lon;
  EXPECT_NEAR(x, x_m, tol_m) << lat << " " << lon;
  EXPECT_NEAR(y, y_m, tol_m) << lat << " " << lon;
}
}  // namespace

TEST(LocalGrid, HandComputedPoints) {
  // Expected values from the documented formula, evaluated by hand (Python, double precision).
  MoosGrid g(41.5, -70.6, GridKind::kLocalGrid);
  ASSERT_TRUE(g.valid());
  expectGrid(g, 41.51, -70.59, 832.373814, 1111.550861, 1e-5);
  // Southern, eastern hemisphere.
  expectGrid(MoosGrid(-34.0, 151.2, GridKind::kLocalGrid), -33.9, 151.3, 9229.979307, 11120.292401,
             1e-5);
  expectGrid(g, 41.5, -70.6, 0.0, 0.0, 0.0);
}

TEST(LocalGrid, IsEastNorthUpToItsKnownScaleError) {
  // MOOS-IvP's grid uses one radius R(phi) for both axes instead of the prime-vertical and
  // meridional radii, so it is not exact east/north metres: at 41.5 deg x is 0.30 % short and
  // y 0.09 % long (R = 6368.8 km, N = 6387.9 km, M = 6363.2 km). Checked against
  // GeographicLib's exact local east/north.
  MoosGrid g(41.5, -70.6, GridKind::kLocalGrid);
  GeographicLib::LocalCartesian lc(41.5, -70.6, 0.0);
  for (double dlat : {-0.02, 0.0, 0.013}) {
    for (double dlon : {-0.02, 0.007, 0.02}) {
      double x, y, e, n, u;
      ASSERT_TRUE(g.forward(41.5 + dlat, -70.6 + dlon, &x, &y));
      lc.Forward(41.5 + dlat, -70.6 + dlon, 0.0, e, n, u);
      EXPECT_NEAR(x, e, 0.0035 * std::fabs(e) + 1e-6) << dlat << " " << dlon;
      // + 0.3 m: the tangent plane drops away from the parallel (e^2 tan(phi) / 2N).
      EXPECT_NEAR(y, n, 0.0012 * std::fabs(n) + 0.3) << dlat << " " << dlon;
      if (std::fabs(e) > 100) {
        EXPECT_GT(std::fabs(e - x), 0.002 * std::fabs(e));  // and it really is off
      }
    }
  }
}

TEST(UtmGrid, CentralMeridianAndScale) {
  // On zone 19's central meridian (-69 deg) at the equator: E = 500000 m, N = 0 exactly.
  MoosGrid g(0.0, -69.0, GridKind::kUtm);
  ASSERT_TRUE(g.valid());
  expectGrid(g, 0.0, -69.0, 0.0, 0.0, 1e-6);
  // One arc-minute north on the central meridian: meridian arc times k0 = 0.9996; 1 arc-minute
  // of latitude at the equator is 1842.9 m.
  double x, y;
  ASSERT_TRUE(g.forward(1.0 / 60.0, -69.0, &x, &y));
  EXPECT_NEAR(x, 0.0, 1e-6);
  EXPECT_NEAR(y, 1842.9 * 0.9996, 0.5);
  // Off the central meridian, UTM grid north is rotated from true north by the convergence
  // gamma ~ (lon - lon_cm) sin(lat): at (41.5, -70.6), zone 19 (cm -69), about -1.06 deg. The
  // local grid is not rotated, so the two differ by that rotation; lengths agree to UTM's
  // scale (k ~ 0.9996 + a little) and the local grid's 0.3 %.
  MoosGrid u(41.5, -70.6, GridKind::kUtm), l(41.5, -70.6, GridKind::kLocalGrid);
  double xu, yu, xl, yl;
  ASSERT_TRUE(u.forward(41.51, -70.59, &xu, &yu));
  ASSERT_TRUE(l.forward(41.51, -70.59, &xl, &yl));
  const double gamma_deg = (-70.595 + 69.0) * std::sin(41.505 * M_PI / 180.0);
  const double rot_deg = (std::atan2(yu, xu) - std::atan2(yl, xl)) * 180.0 / M_PI;
  EXPECT_NEAR(rot_deg, gamma_deg, 0.15);
  EXPECT_NEAR(std::hypot(xu, yu) / std::hypot(xl, yl), 1.0, 0.004);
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
