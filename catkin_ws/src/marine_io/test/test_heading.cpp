#include "marine_io/heading.h"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using marine_io::headingNedToYawEnu;
using marine_io::wrapPi;
using marine_io::wrapTwoPi;
using marine_io::yawEnuToHeadingNed;

// Hand values, written as literals rather than through the constant under test.
constexpr double kPi = 3.141592653589793;

TEST(Heading, CompassPointsToYaw) {
  EXPECT_NEAR(headingNedToYawEnu(0.0), kPi / 2, 1e-12);              // north
  EXPECT_NEAR(headingNedToYawEnu(kPi / 2), 0.0, 1e-12);              // east
  EXPECT_NEAR(headingNedToYawEnu(kPi), -kPi / 2, 1e-12);             // south
  EXPECT_NEAR(headingNedToYawEnu(3 * kPi / 2), kPi, 1e-12);          // west: +pi, not -pi
  EXPECT_NEAR(headingNedToYawEnu(kPi / 4), kPi / 4, 1e-12);          // north-east
  EXPECT_NEAR(headingNedToYawEnu(7 * kPi / 4), 3 * kPi / 4, 1e-12);  // north-west
}

TEST(Heading, YawToCompassPoints) {
  EXPECT_NEAR(yawEnuToHeadingNed(0.0), kPi / 2, 1e-12);       // facing east
  EXPECT_NEAR(yawEnuToHeadingNed(kPi / 2), 0.0, 1e-12);       // facing north
  EXPECT_NEAR(yawEnuToHeadingNed(kPi), 3 * kPi / 2, 1e-12);   // west
  EXPECT_NEAR(yawEnuToHeadingNed(-kPi), 3 * kPi / 2, 1e-12);  // west, from the other side
  EXPECT_NEAR(yawEnuToHeadingNed(-kPi / 2), kPi, 1e-12);      // south
  EXPECT_NEAR(yawEnuToHeadingNed(3 * kPi / 4), 7 * kPi / 4, 1e-12);
}

TEST(Heading, RoundTripsAndRanges) {
  for (double h = -7.0; h < 14.0; h += 0.05) {
    const double y = headingNedToYawEnu(h);
    EXPECT_GT(y, -kPi);
    EXPECT_LE(y, kPi);
    const double back = yawEnuToHeadingNed(y);
    EXPECT_GE(back, 0.0);
    EXPECT_LT(back, 2 * kPi);
    // Same direction: the sine and cosine agree, whatever the wrap.
    EXPECT_NEAR(std::sin(back), std::sin(h), 1e-9) << h;
    EXPECT_NEAR(std::cos(back), std::cos(h), 1e-9) << h;
  }
}

TEST(Heading, WrapEdges) {
  EXPECT_NEAR(wrapPi(kPi), kPi, 1e-12);
  EXPECT_NEAR(wrapPi(-kPi), kPi, 1e-12);  // the open end maps to the closed one
  EXPECT_NEAR(wrapPi(3 * kPi - 0.5), kPi - 0.5, 1e-12);
  EXPECT_NEAR(wrapPi(2 * kPi + 0.1), 0.1, 1e-12);
  EXPECT_NEAR(wrapPi(-0.1 - 2 * kPi), -0.1, 1e-12);
  EXPECT_NEAR(wrapTwoPi(2 * kPi), 0.0, 1e-12);
  EXPECT_NEAR(wrapTwoPi(-0.25), 2 * kPi - 0.25, 1e-12);
  EXPECT_NEAR(wrapTwoPi(4 * kPi + 1.0), 1.0, 1e-12);
  // A negative number too small to survive + 2 pi must not come out as 2 pi.
  EXPECT_LT(wrapTwoPi(-1e-20), 2 * kPi);
  EXPECT_GE(wrapTwoPi(-1e-20), 0.0);
}

TEST(Heading, NotFiniteGivesNan) {
  EXPECT_TRUE(std::isnan(headingNedToYawEnu(NAN)));
  EXPECT_TRUE(std::isnan(yawEnuToHeadingNed(NAN)));
  EXPECT_TRUE(std::isnan(yawEnuToHeadingNed(INFINITY)));
  EXPECT_TRUE(std::isnan(wrapTwoPi(-INFINITY)));
  EXPECT_TRUE(std::isnan(wrapPi(INFINITY)));
}

}  // namespace
