#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "can_nav/core/navigator.h"
#include "can_nav/core/ship_manoeuvre.h"

using namespace can_nav::core;

namespace {

constexpr double kT0 = 1513004400.0;

// A ship at 1 m/s, heading north, that from turn_start turns at turn_rate (rad/s) for
// turn_duration, then runs straight again: its position at t (m, NED).
struct Track {
  double turn_start = 1e300, turn_duration = 0.0, turn_rate = 0.0;
  Eigen::Vector2d at(double t) const {
    const double s = t - kT0;
    const double a = std::min(std::max(s - turn_start, 0.0), turn_duration);  // time turning
    const double straight_before = std::min(s, turn_start);
    Eigen::Vector2d p(straight_before, 0.0);
    if (a > 0.0) {
      // Arc of radius 1 / turn_rate from heading 0 to heading turn_rate * a.
      const double r = 1.0 / turn_rate;
      p += Eigen::Vector2d(r * std::sin(turn_rate * a), r * (1.0 - std::cos(turn_rate * a)));
    }
    const double after = s - turn_start - turn_duration;
    if (after > 0.0) {
      const double h = turn_rate * turn_duration;
      p += after * Eigen::Vector2d(std::cos(h), std::sin(h));
    }
    return p;
  }
};

ShipManoeuvreDetector::Config config() {
  return ShipManoeuvreDetector::Config();
}

// 180 deg at 6 deg/s (0.1 m/s^2) from `start` s: a survey ship turning onto its next line.
Track reversal(double start) {
  Track track;
  track.turn_start = start;
  track.turn_rate = 6.0 * kPi / 180.0;
  track.turn_duration = 30.0;
  return track;
}

// The navigator tests' filter: a still vehicle, the ship with the detector or stiff everywhere.
NavParams shipParams(bool detect) {
  NavParams p;
  p.applyVariant(Variant::kCanKin);
  p.use_range_rate = false;
  p.init_surge = 0.0;
  p.ship_manoeuvre_detection = detect;
  p.q_ship_accel = p.q_ship_accel_straight;  // without detection: stiff everywhere
  return p;
}

// Second k of a still vehicle at the surface (its GPS fix at k = 0).
void feedVehicle(Navigator* nav, int k) {
  const double t = kT0 + k;
  nav->add(Measurement::attitude(t, 0, 0, 0));
  nav->add(Measurement::depth(t, 0.0));
  if (k == 0) nav->add(Measurement::vehicleGps(t, 0.0, 0.0));
}

}  // namespace

TEST(ShipManoeuvre, AStraightRunRaisesFewAlarms) {
  // An hour of 1 Hz fixes with 1.5 m noise on a straight line. Each fix tests a window whose
  // summed NIS is chi-square with 10 dof for a ship that accelerates as the straight-run noise
  // says: 0.1 % above the gate, at most 3.6 alarms an hour (overlapping windows cluster them).
  // A ship exactly on its line stays further below the gate.
  ShipManoeuvreDetector d(config());
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.5);
  const Track straight;
  int alarms = 0;
  for (int k = 0; k < 3600; ++k) {
    const double t = kT0 + k;
    const Eigen::Vector2d p = straight.at(t);
    if (d.addFix(t, p(0) + noise(rng), p(1) + noise(rng))) ++alarms;
  }
  std::printf("straight hour: %d alarms (at most 3.6 expected)\n", alarms);
  EXPECT_LE(alarms, 10);
  EXPECT_EQ(d.intervals().size(), static_cast<size_t>(alarms));
}

TEST(ShipManoeuvre, AReversalIsSeenAndDatedNearItsStart) {
  const Track track = reversal(300.0);
  ShipManoeuvreDetector d(config());
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 1.5);
  double seen_at = -1.0, changed_from = 0.0;
  for (int k = 0; k < 600; ++k) {
    const double t = kT0 + k;
    const Eigen::Vector2d p = track.at(t);
    double from = 0.0;
    if (d.addFix(t, p(0) + noise(rng), p(1) + noise(rng), &from) && k > 250 && seen_at < 0) {
      seen_at = k;
      changed_from = from - kT0;
    }
  }
  ASSERT_GT(seen_at, 0.0) << "the turn was not seen";
  // A 0.1 m/s^2 turn takes the window some seconds to see (13 s here), and the look-back dates
  // it 10 s earlier: the manoeuvre's noise covers the turn from at most 5 s after its start,
  // when the ship is 1.3 m off its line, less than one fix's noise.
  std::printf("turn at 300 s seen at %.0f s, dated from %.0f s\n", seen_at, changed_from);
  EXPECT_GT(seen_at, 300.0);
  EXPECT_LE(seen_at, 300.0 + 20.0);
  EXPECT_LE(changed_from, 305.0);
  EXPECT_TRUE(d.overlaps(kT0 + 305.0, kT0 + 305.0));
  EXPECT_TRUE(d.overlaps(kT0 + 329.0, kT0 + 329.0));
  // Straight again after the turn: the manoeuvre ends, at most a window and a hold later.
  EXPECT_FALSE(d.overlaps(kT0 + 380.0, kT0 + 600.0));
  EXPECT_FALSE(d.overlaps(kT0 + 200.0, kT0 + 280.0));
}

TEST(ShipManoeuvre, OldAndNonFiniteFixesAreIgnoredAndCounted) {
  ShipManoeuvreDetector d(config());
  EXPECT_FALSE(d.addFix(kT0, 0.0, 0.0));  // the first fix: nothing to test yet
  EXPECT_FALSE(d.addFix(kT0 + 1.0, std::nan(""), 0.0));
  EXPECT_FALSE(d.addFix(kT0 + 1.0, 0.0, std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(d.addFix(kT0, 1.0, 0.0));        // not after the last one
  EXPECT_FALSE(d.addFix(kT0 - 5.0, 1.0, 0.0));  // time went backwards
  EXPECT_EQ(d.ignoredFixes(), 4u);
  EXPECT_FALSE(d.inManoeuvre());
  EXPECT_FALSE(d.overlaps(kT0, kT0 + 5.0));
  EXPECT_TRUE(d.overlaps(kT0 + 1e6, kT0 + 2e6));  // no fix for that long: unknown
}

namespace {

// The navigator's ship through the reversal above (from 100 s), with fixes of 1.5 m: the mean
// NEES of its position (2 dof: 2 when its covariance is right) from the turn's start to 20 s
// after its end.
double shipNeesThroughTurn(bool detect, uint64_t* refilters) {
  Navigator nav(shipParams(detect), defaultRemusModel());
  const Track track = reversal(100.0);
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 1.5);
  double nees = 0.0;
  int n = 0;
  for (int k = 0; k <= 150; ++k) {
    const double t = kT0 + k;
    feedVehicle(&nav, k);
    const Eigen::Vector2d s = track.at(t);
    nav.add(Measurement::shipGps(t, s(0) + noise(rng), s(1) + noise(rng)));
    nav.processUntil(t);
    if (k < 100) continue;
    const Estimate e = nav.estimate();
    const Eigen::Vector2d err = e.ship.head<2>() - s;
    nees += err.dot(e.ship_position_cov.inverse() * err);
    ++n;
  }
  *refilters = nav.shipManoeuvreRefilters();
  return nees / n;
}

}  // namespace

TEST(ShipManoeuvre, TheNavigatorReFiltersATurnWithTheManoeuvreNoise) {
  uint64_t with_refilters = 0, without_refilters = 0;
  const double with = shipNeesThroughTurn(true, &with_refilters);
  const double without = shipNeesThroughTurn(false, &without_refilters);
  std::printf("ship position NEES through the turn: %.2f with detection, %.2f without\n", with,
              without);
  EXPECT_EQ(without_refilters, 0u);
  EXPECT_GE(with_refilters, 1u);
  // Stiff through the turn, the ship lags behind its fixes and claims it does not.
  EXPECT_GT(without, 6.0);
  EXPECT_LT(with, 4.0);
}

TEST(ShipManoeuvre, AGapInTheFixesIsAManoeuvre) {
  // A GPS dropout from 100 s to 160 s: while it lasts, beyond the hold the ship is unknown;
  // once the fixes resume, the gap stays on record as a manoeuvre for any re-filter.
  ShipManoeuvreDetector d(config());
  const Track straight;
  for (int k = 0; k <= 100; ++k) d.addFix(kT0 + k, straight.at(kT0 + k)(0), 0.0);
  EXPECT_FALSE(d.overlaps(kT0 + 100.0, kT0 + 105.0));
  EXPECT_TRUE(d.overlaps(kT0 + 115.0, kT0 + 116.0));
  for (int k = 160; k <= 200; ++k) d.addFix(kT0 + k, straight.at(kT0 + k)(0), 0.0);
  EXPECT_FALSE(d.overlaps(kT0 + 100.0, kT0 + 105.0));
  EXPECT_TRUE(d.overlaps(kT0 + 115.0, kT0 + 116.0));
  EXPECT_TRUE(d.overlaps(kT0 + 159.0, kT0 + 159.5));
  EXPECT_FALSE(d.overlaps(kT0 + 180.0, kT0 + 200.0));
}

namespace {

// The navigator's ship across a 60 s dropout of its fixes, during which it turns back onto a
// reciprocal line: how many fixes after the dropout the gate refused.
uint64_t shipFixesGatedAfterDropout(bool detect) {
  Navigator nav(shipParams(detect), defaultRemusModel());
  const Track track = reversal(110.0);
  for (int k = 0; k <= 200; ++k) {
    const double t = kT0 + k;
    feedVehicle(&nav, k);
    const Eigen::Vector2d s = track.at(t);
    if (k <= 100 || k >= 160) nav.add(Measurement::shipGps(t, s(0), s(1)));
    nav.processUntil(t);
    if (k == 159) {
      const Estimate e = nav.estimate();
      std::printf("%s: ship at the end of the dropout %.1f m off, 1-sigma %.1f m\n",
                  detect ? "detector" : "stiff", (e.ship.head<2>() - s).norm(),
                  std::sqrt(e.ship_position_cov.trace()));
    }
  }
  const auto r = nav.rejections();
  const auto it = r.find("gate:ship_gps");
  return it == r.end() ? 0 : it->second;
}

}  // namespace

TEST(ShipManoeuvre, AfterADropoutTheShipFixesAreTakenAtOnce) {
  // Held stiff through the dropout, the ship ends it 71 m off with a 1-sigma of 14 m (measured
  // here); with the manoeuvre noise from the hold on, 111 m, and the first fix after it is in.
  EXPECT_GE(shipFixesGatedAfterDropout(false), 1u);
  EXPECT_EQ(shipFixesGatedAfterDropout(true), 0u);
}
