#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include <Eigen/Cholesky>

#include "can_nav/core/geometry.h"
#include "can_nav/core/navigator.h"

using namespace can_nav::core;

namespace {

constexpr double kT0 = 1513004400.0;  // a UTC :00, so TDMA slots fall at kT0 + 5, 10, 15

NavParams kinParams() {
  NavParams p;
  p.applyVariant(Variant::kCanKin);
  p.init_surge = 0.0;
  p.use_range_rate = false;
  // The ranges of these tests are exact up to their noise: the sound speed is known. The
  // scale's own tests use scaleParams().
  p.estimate_range_scale = false;
  p.sigma_sound_speed_constant = 1e-9;
  return p;
}

// kinParams with the range-scale state and its default prior (a speed from one constant).
NavParams scaleParams() {
  NavParams p = kinParams();
  const NavParams defaults;
  p.estimate_range_scale = defaults.estimate_range_scale;
  p.sigma_sound_speed_constant = defaults.sigma_sound_speed_constant;
  return p;
}

// Initializes a still vehicle at the origin, 10 m deep, heading north.
void initStill(Navigator* nav, double t) {
  nav->add(Measurement::attitude(t, 0.0, 0.0, 0.0));
  nav->add(Measurement::depth(t, 0.0));
  nav->add(Measurement::vehicleGps(t, 0.0, 0.0));
  nav->processUntil(t);
}

// One second of a still, level vehicle heading north at the surface, and a ship fix at (n, e).
void feedStill(Navigator* nav, double t, double ship_n, double ship_e) {
  nav->add(Measurement::shipGps(t, ship_n, ship_e));
  nav->add(Measurement::attitude(t, 0, 0, 0));
  nav->add(Measurement::depth(t, 0.0));
}

// A range of `range` metres launched at tol, arriving after its travel at 1500 m/s.
bool addRangeFrom(Navigator* nav, double tol, double range) {
  RangeMeasurement m;
  m.tol = tol;
  m.range = range;
  m.toa = tol + range / 1500.0;
  return nav->add(Measurement::owtt(m));
}

bool isSymmetricPositiveDefinite(const Eigen::MatrixXd& P) {
  if ((P - P.transpose()).cwiseAbs().maxCoeff() > 1e-9) return false;
  Eigen::LLT<Eigen::MatrixXd> llt(P);
  return llt.info() == Eigen::Success;
}

}  // namespace

TEST(Navigator, InitializesFromGpsAttitudeDepth) {
  Navigator nav(kinParams(), defaultRemusModel());
  EXPECT_FALSE(nav.initialized());
  initStill(&nav, kT0);
  ASSERT_TRUE(nav.initialized());
  EXPECT_NEAR(nav.estimate().position.norm(), 0.0, 1e-12);
  EXPECT_TRUE(isSymmetricPositiveDefinite(nav.covariance()));
}

TEST(Navigator, ClonesAtTolSlotsAndMarginalizes) {
  NavParams p = kinParams();
  p.clone_max_age = 12.0;
  Navigator nav(p, defaultRemusModel());
  initStill(&nav, kT0);
  const int base = nav.layout().base();
  nav.predictTo(kT0 + 5.5);
  EXPECT_EQ(nav.numClones(), 1);
  nav.predictTo(kT0 + 15.5);
  EXPECT_EQ(nav.numClones(), 3);
  EXPECT_EQ(nav.state().size(), base + 3 * kShipDim);
  nav.predictTo(kT0 + 25.0);  // the 5 s and 10 s clones are older than 12 s now
  EXPECT_EQ(nav.numClones(), 1);
  nav.predictTo(kT0 + 600.0);
  EXPECT_LE(nav.numClones(), 3);  // bounded over a long run
  EXPECT_TRUE(isSymmetricPositiveDefinite(nav.covariance()));
}

TEST(Navigator, RangeUsesShipAtTolNotAtToa) {
  // A ship 3 km east steaming away at 5 m/s; a 2 s travel time means the ship moves 10 m
  // between launch and arrival. The range must be modelled from the ship at TOL.
  NavParams p = kinParams();
  p.q_position = 1e-4;
  p.init_sigma_position = 0.5;
  Navigator nav(p, defaultRemusModel());
  std::vector<UpdateRecord> ranges;
  nav.setUpdateCallback([&](const UpdateRecord& r) {
    if (r.sensor == Sensor::kRange) ranges.push_back(r);
  });
  auto ship_at = [](double t) { return Eigen::Vector2d(200.0, 3000.0 + 5.0 * (t - kT0)); };
  initStill(&nav, kT0);
  for (double t = kT0 + 1; t <= kT0 + 8; t += 1.0) feedStill(&nav, t, ship_at(t)(0), ship_at(t)(1));
  const double tol = kT0 + 5.0, ship_depth = 1.0;
  const Eigen::Vector2d s_tol = ship_at(tol);
  const double range = std::hypot(std::hypot(s_tol(0), s_tol(1)), ship_depth);
  const double travel = range / 1500.0;
  RangeMeasurement m;
  m.tol = tol;
  m.toa = tol + travel;
  m.range = range;
  m.ship_depth = ship_depth;
  nav.add(Measurement::owtt(m));
  nav.processUntil(kT0 + 8);
  ASSERT_EQ(ranges.size(), 1u);
  EXPECT_TRUE(ranges[0].accepted);
  EXPECT_LT(std::abs(ranges[0].innovation(0)), 1.0);
  // The shortcut "ship where it is at TOA" would be off by metres here.
  const Eigen::Vector2d s_toa = ship_at(m.toa);
  const double wrong = std::hypot(std::hypot(s_toa(0), s_toa(1)), ship_depth);
  EXPECT_GT(std::abs(wrong - range), 1.0);
  EXPECT_EQ(nav.rejections().count("no_clone:range"), 0u);
}

TEST(Navigator, AFusedRangeMarginalizesItsCloneAndADuplicateExtrapolates) {
  Navigator nav(kinParams(), defaultRemusModel());
  initStill(&nav, kT0);
  for (double t = kT0 + 1; t <= kT0 + 4; t += 1.0) nav.add(Measurement::shipGps(t, 500.0, 0.0));
  nav.processUntil(kT0 + 4.0);
  const int base = nav.layout().base();
  RangeMeasurement m;
  m.tol = kT0 + 5.0;  // the first TDMA slot: a clone is taken there
  m.toa = m.tol + 0.33;
  m.range = std::hypot(500.0, 1.0);
  nav.predictTo(kT0 + 5.2);
  ASSERT_EQ(nav.numClones(), 1);
  nav.add(Measurement::owtt(m));
  nav.processUntil(kT0 + 5.4);
  EXPECT_EQ(nav.rangesUsed(), 1u);
  // Used once, then gone (long before clone_max_age): P is back to the base state's size.
  EXPECT_EQ(nav.numClones(), 0);
  EXPECT_EQ(nav.covariance().rows(), base);
  EXPECT_EQ(nav.rejections().count("no_clone:range"), 0u);
  // The same launch again (a duplicate packet): no clone is left for it, so it is fused
  // against the ship extrapolated back to its launch, and counted.
  RangeMeasurement dup = m;
  dup.toa = m.toa + 0.5;
  nav.add(Measurement::owtt(dup));
  nav.processUntil(kT0 + 6.0);
  EXPECT_EQ(nav.rejections().at("no_clone:range"), 1u);
  EXPECT_EQ(nav.numClones(), 0);
  EXPECT_TRUE(isSymmetricPositiveDefinite(nav.covariance()));
}

namespace {

// A still vehicle at the origin and a ship 400 m east steaming north at 1 m/s with exact 1 Hz
// fixes; ranges and range-rates from each TDMA launch of the first two cycles, exact too.
// Returns the filter at kT0 + 60 s and the range-rate update records.
struct RangeRateRun {
  Eigen::VectorXd x;
  Eigen::MatrixXd P;
  std::vector<UpdateRecord> range_rates;
  std::vector<double> reported_after;  ///< the filter's time when each record came
  std::vector<UpdateRecord> at_toa;    ///< the shares fused at TOA (range_rate_split)
  std::vector<double> at_toa_after;
  std::vector<int> clones_after_range;  ///< numClones() right after each range
};

RangeRateRun runRangeRates(double lag, double split = 0.0) {
  NavParams p = kinParams();
  p.use_range_rate = true;
  p.range_rate_lag = lag;
  p.range_rate_split = split;
  // The ship's one noise level of the paper (0.1): what the lag is for. The manoeuvre detector
  // would hold this straight ship stiffer and leave the lag less to do.
  p.ship_manoeuvre_detection = false;
  Navigator nav(p, defaultRemusModel());
  RangeRateRun out;
  nav.setUpdateCallback([&](const UpdateRecord& r) {
    if (r.sensor == Sensor::kRangeRateAtToa) {
      out.at_toa.push_back(r);
      out.at_toa_after.push_back(nav.time());
    }
    if (r.sensor != Sensor::kRangeRate) return;
    out.range_rates.push_back(r);
    out.reported_after.push_back(nav.time());
  });
  auto ship_at = [](double t) { return Eigen::Vector3d(100.0 + (t - kT0), 400.0, 1.0); };
  const Eigen::Vector3d ship_velocity(1.0, 0.0, 0.0);
  initStill(&nav, kT0);
  for (double t = kT0 + 1; t <= kT0 + 60; t += 1.0) {
    feedStill(&nav, t, ship_at(t)(0), ship_at(t)(1));
    for (double slot : {5.0, 10.0, 15.0, 35.0, 40.0, 45.0}) {
      if (t != kT0 + slot + 1.0) continue;
      RangeMeasurement m;
      m.tol = kT0 + slot;
      const Eigen::Vector3d dp = -ship_at(m.tol);  // vehicle at the origin, depth 0
      m.range = dp.norm();
      m.toa = m.tol + m.range / 1500.0;
      m.has_range_rate = true;
      m.range_rate = dp.dot(-ship_velocity) / m.range;
      nav.add(Measurement::owtt(m));
      nav.processUntil(m.toa);
      out.clones_after_range.push_back(nav.numClones());
    }
  }
  nav.processUntil(kT0 + 60.0);
  nav.predictTo(kT0 + 60.0);
  out.x = nav.state();
  out.P = nav.covariance();
  return out;
}

}  // namespace

TEST(Navigator, ARangeRateFusedLaterSeesTheShipVelocityTheLaterFixesTeach) {
  const RangeRateRun now = runRangeRates(0.0);
  const RangeRateRun later = runRangeRates(10.0);
  ASSERT_EQ(now.range_rates.size(), 6u);
  ASSERT_EQ(later.range_rates.size(), 6u);
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_TRUE(now.range_rates[i].accepted);
    EXPECT_TRUE(later.range_rates[i].accepted);
    // Reported under its TOA, fused once the filter has passed TOA + lag.
    EXPECT_DOUBLE_EQ(later.range_rates[i].time, now.range_rates[i].time);
    EXPECT_GE(later.reported_after[i], later.range_rates[i].time + 10.0);
    EXPECT_LT(now.reported_after[i], now.range_rates[i].time + 1e-6);
    // Ten more ship fixes pin the ship's velocity at TOL down: the range-rate's predicted
    // spread shrinks toward its own 0.1 m/s.
    EXPECT_LT(later.range_rates[i].innovation_variance(0),
              0.8 * now.range_rates[i].innovation_variance(0));
  }
  // While a range-rate waits, its ship clone and the vehicle clone stay (the slot clones of
  // later launches come on top); at once they are gone.
  for (int n : now.clones_after_range) EXPECT_EQ(n, 0);
  EXPECT_EQ(later.clones_after_range[0], 2);
  // Bayesian updates commute: with the geometry this linear, fusing the range-rates later ends
  // where fusing them at once does (to a small fraction of sigma), with every clone gone.
  ASSERT_EQ(later.x.size(), now.x.size());
  for (int i = 0; i < now.x.size(); ++i) {
    const double sigma = std::sqrt(now.P(i, i));
    EXPECT_LT(std::abs(later.x(i) - now.x(i)), 0.05 * sigma + 1e-9) << "state " << i;
    EXPECT_NEAR(std::sqrt(later.P(i, i)), sigma, 0.05 * sigma + 1e-9) << "state " << i;
  }
  EXPECT_TRUE(isSymmetricPositiveDefinite(later.P));
}

TEST(Navigator, ASplitRangeRateFusesItsShareAtToaAndEndsWhereTheWholeOneDoes) {
  // range_rate_split f: the range-rate fused at TOA with variance R / f, and again after the lag
  // with R / (1 - f). Information adds (f / R + (1 - f) / R = 1 / R), so in a linear filter the
  // two halves end where the whole one does, at TOA or later.
  const double f = 0.25, R = 0.1 * 0.1;
  const RangeRateRun now = runRangeRates(0.0);
  const RangeRateRun split = runRangeRates(10.0, f);
  ASSERT_EQ(split.at_toa.size(), 6u);
  ASSERT_EQ(split.range_rates.size(), 6u);
  EXPECT_TRUE(now.at_toa.empty());
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_TRUE(split.at_toa[i].accepted);
    EXPECT_TRUE(split.range_rates[i].accepted);
    EXPECT_DOUBLE_EQ(split.at_toa[i].time, now.range_rates[i].time);
    EXPECT_LT(split.at_toa_after[i], split.at_toa[i].time + 1e-6);
    EXPECT_GE(split.reported_after[i], split.range_rates[i].time + 10.0);
    EXPECT_GT(split.range_rates[i].innovation_variance(0), R / (1.0 - f));
  }
  // The first share sees the filter the whole one saw at TOA: the same prediction, the noise
  // R / f instead of R.
  EXPECT_NEAR(split.at_toa[0].innovation_variance(0) - R / f,
              now.range_rates[0].innovation_variance(0) - R, 1e-9);
  EXPECT_NEAR(split.at_toa[0].innovation(0), now.range_rates[0].innovation(0), 1e-9);
  for (int i = 0; i < now.x.size(); ++i) {
    const double sigma = std::sqrt(now.P(i, i));
    EXPECT_LT(std::abs(split.x(i) - now.x(i)), 0.05 * sigma + 1e-9) << "state " << i;
    EXPECT_NEAR(std::sqrt(split.P(i, i)), sigma, 0.05 * sigma + 1e-9) << "state " << i;
  }
  EXPECT_TRUE(isSymmetricPositiveDefinite(split.P));
  NavParams bad = kinParams();
  bad.range_rate_split = 1.0;
  EXPECT_NE(Navigator(bad, defaultRemusModel()).configError().find("range_rate_split"),
            std::string::npos);
}

TEST(Navigator, ARangeRateWhoseClonesAreGoneIsCountedNotFused) {
  // A lag not below clone_max_age is refused as a configuration; below it, the travel time can
  // still age the ship clone out first.
  NavParams bad = kinParams();
  bad.range_rate_lag = bad.clone_max_age;
  EXPECT_NE(Navigator(bad, defaultRemusModel()).configError().find("range_rate_lag_s"),
            std::string::npos);
  NavParams p = kinParams();
  p.use_range_rate = true;
  p.clone_max_age = 12.0;
  p.range_rate_lag = 11.5;
  Navigator nav(p, defaultRemusModel());
  initStill(&nav, kT0);
  for (double t = kT0 + 1; t <= kT0 + 30; t += 1.0) nav.add(Measurement::shipGps(t, 100.0, 400.0));
  RangeMeasurement m;
  m.tol = kT0 + 5.0;
  m.toa = m.tol + 0.8;  // the ship clone is 12.3 s old when the range-rate is due
  m.range = std::hypot(std::hypot(100.0, 400.0), 1.0);
  m.has_range_rate = true;
  m.range_rate = 0.0;
  nav.add(Measurement::owtt(m));
  nav.processUntil(kT0 + 30.0);
  EXPECT_EQ(nav.rangesUsed(), 1u);
  EXPECT_EQ(nav.rejections().at("no_clone:range_rate"), 1u);
  EXPECT_TRUE(isSymmetricPositiveDefinite(nav.covariance()));
}

TEST(Navigator, OffScheduleLaunchUsesExtrapolatedClone) {
  Navigator nav(kinParams(), defaultRemusModel());
  initStill(&nav, kT0);
  for (double t = kT0 + 1; t <= kT0 + 4; t += 1.0) nav.add(Measurement::shipGps(t, 500.0, 0.0));
  RangeMeasurement m;
  m.tol = kT0 + 3.2;  // no slot there
  m.toa = m.tol + 0.33;
  m.range = std::hypot(500.0, 1.0);
  nav.add(Measurement::owtt(m));
  nav.processUntil(kT0 + 4.0);
  EXPECT_EQ(nav.rejections().at("no_clone:range"), 1u);
  EXPECT_EQ(nav.rangesUsed(), 1u);
}

TEST(Navigator, GateRejectsMultipathOutlierAndCountsIt) {
  NavParams p = kinParams();
  p.init_sigma_position = 1.0;
  Navigator nav(p, defaultRemusModel());
  initStill(&nav, kT0);
  for (double t = kT0 + 1; t <= kT0 + 6; t += 1.0) nav.add(Measurement::shipGps(t, 400.0, 300.0));
  addRangeFrom(&nav, kT0 + 5.0, std::hypot(500.0, 1.0) + 60.0);  // off a reflector
  nav.processUntil(kT0 + 6.0);
  const Eigen::Vector3d before = nav.estimate().position;
  EXPECT_EQ(nav.rangesRejected(), 1u);
  EXPECT_EQ(nav.rejections().at("gate:range"), 1u);
  EXPECT_LT(before.head<2>().norm(), 3.0);
}

namespace {

// A still vehicle at the origin ranged from a ship at (400, 300) with a range `miss` metres
// longer than the geometry's; returns the range's update record and leaves the filter after it.
UpdateRecord rangeBeyondTheGate(Navigator* nav, double miss) {
  UpdateRecord last;
  nav->setUpdateCallback([&last](const UpdateRecord& r) {
    if (r.sensor == Sensor::kRange) last = r;
  });
  initStill(nav, kT0);
  for (double t = kT0 + 1; t <= kT0 + 6; t += 1.0) nav->add(Measurement::shipGps(t, 400.0, 300.0));
  addRangeFrom(nav, kT0 + 5.0, std::hypot(500.0, 10.0 - 1.0) + miss);
  nav->processUntil(kT0 + 6.0);
  nav->setUpdateCallback(nullptr);  // `last` does not outlive this call
  return last;
}

}  // namespace

TEST(Navigator, ARangeJustBeyondTheGateIsFusedAsAGateSizedSurprise) {
  // Between gate_range and gate_soft a range is more likely a filter a little too sure of
  // itself than a reflection (tens of metres long): it is fused with its innovation variance
  // scaled by NIS / gate. The expectation is a plain update with that larger range variance.
  NavParams p = kinParams();
  p.init_sigma_position = 1.0;
  p.gate_soft = 25.0;
  Navigator soft(p, defaultRemusModel());
  const UpdateRecord r = rangeBeyondTheGate(&soft, 15.0);
  ASSERT_GT(r.nis, p.gate_range);
  ASSERT_LT(r.nis, p.gate_soft);
  EXPECT_TRUE(r.accepted);
  EXPECT_EQ(soft.rangesUsed(), 1u);
  EXPECT_EQ(soft.rejections().at("gate_soft:range"), 1u);

  NavParams plain = p;
  plain.gate_soft = 0.0;
  plain.gate_range = 1e6;
  const double S = r.innovation_variance(0);
  plain.sigma_range = std::sqrt(p.sigma_range * p.sigma_range + (r.nis / p.gate_range - 1.0) * S);
  Navigator reference(plain, defaultRemusModel());
  rangeBeyondTheGate(&reference, 15.0);
  EXPECT_LT((soft.state() - reference.state()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((soft.covariance() - reference.covariance()).cwiseAbs().maxCoeff(), 1e-9);
  // It moved the vehicle toward the ship's far side by less than the full update would.
  NavParams full = plain;
  full.sigma_range = p.sigma_range;
  Navigator trusting(full, defaultRemusModel());
  rangeBeyondTheGate(&trusting, 15.0);
  const double moved = soft.estimate().position.head<2>().norm();
  EXPECT_GT(moved, 0.5);
  EXPECT_LT(moved, 0.8 * trusting.estimate().position.head<2>().norm());

  // A hard gate (gate_soft <= gate) rejects the same range; a reflection beyond gate_soft is
  // rejected either way.
  p.gate_soft = 0.0;
  Navigator hard(p, defaultRemusModel());
  EXPECT_FALSE(rangeBeyondTheGate(&hard, 15.0).accepted);
  EXPECT_EQ(hard.rejections().at("gate:range"), 1u);
  p.gate_soft = 25.0;
  Navigator reflected(p, defaultRemusModel());
  const UpdateRecord far = rangeBeyondTheGate(&reflected, 40.0);
  EXPECT_GT(far.nis, p.gate_soft);
  EXPECT_FALSE(far.accepted);
  EXPECT_EQ(reflected.rangesRejected(), 1u);
}

TEST(Navigator, GateReopensAfterConsecutiveRejections) {
  // The filter, not the ranges, is wrong: after range_reject_reopen rejections it recovers.
  NavParams p = kinParams();
  p.init_sigma_position = 0.5;
  p.q_position = 1e-4;
  p.range_reject_reopen = 3;
  p.gate_soft = 0.0;  // the hard gate alone: some of these ranges would fall in the soft band
  Navigator nav(p, defaultRemusModel());
  initStill(&nav, kT0);  // believes it is at the origin; it is really 40 m north
  for (int k = 0; k < 6; ++k) {
    const double tol = kT0 + 5.0 + 30.0 * (k / 3) + 5.0 * (k % 3);
    for (double t = tol - 4; t <= tol + 1; t += 1.0)
      feedStill(&nav, t, -300.0, (k % 2) ? 300.0 : -300.0);
    addRangeFrom(&nav, tol, std::hypot(std::hypot(340.0, 300.0), 1.0));
    nav.processUntil(tol + 1.0);
  }
  EXPECT_GE(nav.rejections().at("gate_reopen:range"), 1u);
  EXPECT_GT(nav.rangesUsed(), 0u);
}

TEST(Navigator, HeadingNear360DoesNotAverageTo180) {
  NavParams p = kinParams();
  Navigator nav(p, defaultRemusModel());
  nav.add(Measurement::attitude(kT0, 0, 0, 359.5 * kDegToRad));
  nav.add(Measurement::depth(kT0, 0.0));
  nav.add(Measurement::vehicleGps(kT0, 0, 0));
  for (int k = 1; k < 40; ++k) {
    const double h = (k % 2 ? 0.5 : 359.5) * kDegToRad;
    nav.add(Measurement::attitude(kT0 + 0.25 * k, 0, 0, h));
  }
  nav.processUntil(kT0 + 10);
  const double yaw = nav.estimate().attitude(2);
  const double bias = nav.estimate().heading_bias;
  EXPECT_LT(std::abs(wrapAngle(yaw + bias)), 1.0 * kDegToRad);
}

TEST(Navigator, BadInputIsRejectedAndCounted) {
  NavParams p = kinParams();
  p.max_input_delay = 0.25;  // so that 0.5 s back is too late to re-filter
  Navigator nav(p, defaultRemusModel());
  initStill(&nav, kT0);
  EXPECT_FALSE(nav.add(Measurement::attitude(kT0 + 1, std::nan(""), 0, 0)));
  EXPECT_FALSE(nav.add(Measurement::depth(kT0 + 1, std::numeric_limits<double>::infinity())));
  EXPECT_FALSE(nav.add(Measurement::shipGps(std::nan(""), 1, 1)));
  RangeMeasurement bad;
  bad.tol = kT0 + 5;
  bad.toa = kT0 + 4;  // arrives before it left
  bad.range = 10;
  EXPECT_FALSE(nav.add(Measurement::owtt(bad)));
  nav.add(Measurement::depth(kT0 + 2, 0.0));
  nav.processUntil(kT0 + 2);
  EXPECT_FALSE(nav.add(Measurement::depth(kT0 + 1.5, 0.0)));  // time went backwards
  EXPECT_EQ(nav.rejections().at("nan:attitude"), 1u);
  EXPECT_EQ(nav.rejections().at("nan:depth"), 1u);
  EXPECT_EQ(nav.rejections().at("nan:ship_gps"), 1u);
  EXPECT_EQ(nav.rejections().at("out_of_range:range"), 1u);
  EXPECT_EQ(nav.rejections().at("out_of_order:depth"), 1u);
  EXPECT_TRUE(nav.state().allFinite());
  EXPECT_TRUE(isSymmetricPositiveDefinite(nav.covariance()));
}

TEST(Navigator, HugeFiniteInputsNeverPoisonTheState) {
  // Finite but absurd depths (a sensor's garbage that passed its parser): the gate refuses
  // them, and its reopening after a run of refusals must not widen P by an innovation whose
  // square is infinite. Nothing is fused, everything is counted, and the next good depth is
  // fused again.
  for (const double huge : {1e200, 1e300, -1e308}) {
    SCOPED_TRACE(huge);
    NavParams p = kinParams();
    p.gate_reopen = 2;
    Navigator nav(p, defaultRemusModel());
    initStill(&nav, kT0);
    const Eigen::VectorXd x0 = nav.state();
    for (int k = 1; k <= 6; ++k) EXPECT_TRUE(nav.add(Measurement::depth(kT0 + 0.25 * k, huge)));
    nav.processUntil(kT0 + 2.0);
    ASSERT_TRUE(nav.state().allFinite());
    ASSERT_TRUE(nav.covariance().allFinite());
    EXPECT_TRUE(isSymmetricPositiveDefinite(nav.covariance()));
    EXPECT_LT((nav.state() - x0).norm(), 1e-6) << "nothing was fused";
    const auto count = [&](const std::string& key) {
      const auto r = nav.rejections();
      return r.count(key) ? r.at(key) : 0u;
    };
    EXPECT_EQ(count("gate:depth") + count("numerical:depth"), 6u);
    nav.add(Measurement::depth(kT0 + 2.25, 0.1));
    nav.processUntil(kT0 + 2.25);
    EXPECT_EQ(count("gate:depth") + count("numerical:depth"), 6u) << "a good depth is fused";
    EXPECT_GT(nav.state()(kPosD), 1e-3);
  }
}

TEST(Navigator, ReorderBufferGivesTheInOrderResult) {
  auto run = [](bool shuffled) {
    NavParams p = kinParams();
    Navigator nav(p, defaultRemusModel());
    initStill(&nav, kT0);
    std::vector<std::pair<double, double>> depths;
    for (int k = 1; k <= 20; ++k) depths.push_back({kT0 + 0.25 * k, 0.1 * std::sin(k)});
    if (shuffled) {
      for (size_t i = 0; i + 1 < depths.size(); i += 2) std::swap(depths[i], depths[i + 1]);
    }
    for (const auto& d : depths) nav.add(Measurement::depth(d.first, d.second));
    nav.processUntil(kT0 + 10);
    return nav.estimate().position(2);
  };
  EXPECT_DOUBLE_EQ(run(false), run(true));
}

TEST(Navigator, ConfigErrorRejectsEverything) {
  NavParams p = kinParams();
  p.sigma_range = -1.0;
  Navigator nav(p, defaultRemusModel());
  EXPECT_NE(nav.configError(), "");
  EXPECT_FALSE(nav.add(Measurement::depth(kT0, 1.0)));
  EXPECT_EQ(nav.rejections().at("config:depth"), 1u);
}

TEST(Navigator, DynamicVariantStaysFiniteWithoutAnyRanges) {
  NavParams p;
  p.applyVariant(Variant::kCanDyn);
  Navigator nav(p, defaultRemusModel());
  VehicleInput in;
  in.prop_speed = 81.7;
  nav.add(Measurement::actuators(kT0, in));
  initStill(&nav, kT0);
  for (int k = 1; k <= 600; ++k) {
    const double t = kT0 + 0.1 * k;
    nav.add(Measurement::actuators(t, in));
    if (k % 4 == 0) {
      nav.add(Measurement::attitude(t, 0, 0, 0));
      nav.add(Measurement::depth(t, 0.0));
    }
  }
  nav.processUntil(kT0 + 60.0);
  const Estimate e = nav.estimate();
  EXPECT_TRUE(nav.state().allFinite());
  EXPECT_NEAR(e.velocity_water(0), steadySurgeSpeed(defaultRemusModel(), 81.7), 0.1);
  EXPECT_GT(e.position(0), 50.0);  // it drove north
  EXPECT_TRUE(isSymmetricPositiveDefinite(nav.covariance()));
}

// With the propeller's inflow over ground the current enters the thrust, so a depth error
// during a dive is "explained" by a current unless depth is a Schmidt (consider) update for it.
TEST(Navigator, DepthAndAttitudeUpdatesLeaveTheCurrentAlone) {
  VehicleModel model = defaultRemusModel();
  model.geometry.thrust_inflow_over_ground = true;
  NavParams schmidt;
  schmidt.applyVariant(Variant::kCanDyn);
  schmidt.use_range_rate = false;
  NavParams optimal = schmidt;
  optimal.current_from_depth_attitude = true;
  Navigator a(schmidt, model), b(optimal, model);
  VehicleInput dive;
  dive.prop_speed = 780.0 * 2.0 * kPi / 60.0;
  dive.fin[2] = dive.fin[3] = 0.1;  // elevators: nose down
  for (Navigator* nav : {&a, &b}) {
    initStill(nav, kT0);
    for (double t = kT0; t <= kT0 + 8.0; t += 0.1) nav->add(Measurement::actuators(t, dive));
    nav->processUntil(kT0 + 8.0);
    nav->predictTo(kT0 + 8.0);
  }
  const StateLayout L = a.layout();
  ASSERT_TRUE(L.has_current);
  ASSERT_TRUE(L.has_current_rate);
  const int c = L.current();
  const int cr = L.currentRate();
  ASSERT_TRUE(a.state().isApprox(b.state()));
  const Eigen::VectorXd x_before = a.state();
  const Eigen::MatrixXd P_before = a.covariance();
  // A depth 1 m off what the model predicts.
  const double z = a.state()(2) + 1.0;
  for (Navigator* nav : {&a, &b}) {
    nav->add(Measurement::depth(kT0 + 8.0, z));
    nav->processUntil(kT0 + 8.0);
  }
  ASSERT_EQ(a.state().size(), x_before.size());
  // Schmidt: the current, its rate and their own covariance are untouched...
  const std::vector<int> slow = {c, c + 1, cr, cr + 1};
  EXPECT_EQ(a.state()(slow), x_before(slow));
  EXPECT_LT((a.covariance()(slow, slow) - P_before(slow, slow)).cwiseAbs().maxCoeff(), 1e-15);
  // ...while the optimal update does move the current (so the path the test guards exists).
  EXPECT_GT((b.state().segment<2>(c) - x_before.segment<2>(c)).norm(), 1e-4);
  // The states that are corrected get the optimal gain: same estimate and covariance.
  std::vector<int> rest;
  for (int i = 0; i < a.state().size(); ++i)
    if (std::find(slow.begin(), slow.end(), i) == slow.end()) rest.push_back(i);
  EXPECT_LT((a.state()(rest) - b.state()(rest)).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((a.covariance()(rest, rest) - b.covariance()(rest, rest)).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GT((a.state()(2) - x_before(2)), 0.05);  // depth itself was corrected
  EXPECT_TRUE(isSymmetricPositiveDefinite(a.covariance()));
  // All of it against the textbook Schmidt update, written out densely: K = P H' S^-1 with the
  // considered rows zeroed, x+ = x + K y, P+ = P - K H P - P H' K' + K S K'.
  std::vector<int> considered = slow;
  if (!a.params().depth_corrects_horizontal)
    considered.insert(considered.end(), {kPosN, kPosE, kVelU, kVelV});
  const Prediction pred = predictDepth(x_before, L);
  const Eigen::MatrixXd& H = pred.H;
  const double s =
      (H * P_before * H.transpose())(0, 0) + a.params().sigma_depth * a.params().sigma_depth;
  Eigen::VectorXd K = P_before * H.transpose() / s;
  for (int i : considered) K(i) = 0.0;
  const Eigen::VectorXd x_expected = x_before + K * (z - pred.h(0));
  const Eigen::MatrixXd PHt = P_before * H.transpose();
  const Eigen::MatrixXd P_expected =
      P_before - K * PHt.transpose() - PHt * K.transpose() + s * K * K.transpose();
  EXPECT_LT((a.state() - x_expected).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((a.covariance() - P_expected).cwiseAbs().maxCoeff(),
            1e-12 * P_before.cwiseAbs().maxCoeff());
}

// Pitched, the depth rate is -u sin(pitch) + w cos(pitch): depth would correct the surge through
// a heave model that may be wrong. By default depth is a Schmidt update for the horizontal states.
TEST(Navigator, DepthLeavesHorizontalPositionAndVelocityAlone) {
  NavParams schmidt;
  schmidt.applyVariant(Variant::kCanDyn);
  schmidt.use_range_rate = false;
  NavParams optimal = schmidt;
  optimal.depth_corrects_horizontal = true;
  Navigator a(schmidt, defaultRemusModel()), b(optimal, defaultRemusModel());
  VehicleInput dive;
  dive.prop_speed = 780.0 * 2.0 * kPi / 60.0;
  dive.fin[2] = dive.fin[3] = 0.15;  // elevators: nose down, so surge feeds the depth rate
  for (Navigator* nav : {&a, &b}) {
    initStill(nav, kT0);
    for (double t = kT0; t <= kT0 + 8.0; t += 0.1) nav->add(Measurement::actuators(t, dive));
    nav->processUntil(kT0 + 8.0);
    nav->predictTo(kT0 + 8.0);
  }
  ASSERT_LT(a.state()(kPitch), -0.05);  // it is diving
  const Eigen::VectorXd x_before = a.state();
  const Eigen::MatrixXd P_before = a.covariance();
  for (Navigator* nav : {&a, &b}) {
    nav->add(Measurement::depth(kT0 + 8.0, x_before(kPosD) + 1.0));
    nav->processUntil(kT0 + 8.0);
  }
  const std::vector<int> horizontal = {kPosN, kPosE, kVelU, kVelV};
  EXPECT_EQ(a.state()(horizontal), x_before(horizontal));
  EXPECT_LT((a.covariance()(horizontal, horizontal) - P_before(horizontal, horizontal))
                .cwiseAbs()
                .maxCoeff(),
            1e-15);
  // The optimal update does move the surge (the coupling the default guards against exists),
  // and both correct the depth itself by the same optimal gain.
  EXPECT_GT(std::abs(b.state()(kVelU) - x_before(kVelU)), 1e-4);
  EXPECT_NEAR(a.state()(kPosD), b.state()(kPosD), 1e-9);
  EXPECT_GT(a.state()(kPosD) - x_before(kPosD), 0.05);
  EXPECT_TRUE(isSymmetricPositiveDefinite(a.covariance()));
}

// The current's rate is an integrated random walk: with nothing measured, the current's variance
// grows as s_c^2 + q_c^2 T + s_r^2 T^2 + q_r^2 T^3 / 3 (both start uncorrelated).
TEST(Navigator, CurrentRateIntegratesIntoTheCurrent) {
  NavParams p;
  p.applyVariant(Variant::kCanDyn);
  p.q_current = 3e-4;
  p.q_current_rate = 4e-6;
  p.init_sigma_current = 0.05;
  p.init_sigma_current_rate = 1e-4;
  Navigator nav(p, defaultRemusModel());
  initStill(&nav, kT0);
  ASSERT_TRUE(nav.layout().has_current_rate);
  const double T = 600.0;
  nav.predictTo(kT0 + T);
  const double expected = p.init_sigma_current * p.init_sigma_current +
                          p.q_current * p.q_current * T +
                          p.init_sigma_current_rate * p.init_sigma_current_rate * T * T +
                          p.q_current_rate * p.q_current_rate * T * T * T / 3.0;
  const int c = nav.layout().current();
  const int r = nav.layout().currentRate();
  EXPECT_NEAR(nav.covariance()(c, c), expected, 1e-6 * expected);
  EXPECT_NEAR(nav.covariance()(c + 1, c + 1), expected, 1e-6 * expected);
  // Cov(c(T), rate(T)) = s_r^2 T + q_r^2 T^2 / 2.
  const double cross = p.init_sigma_current_rate * p.init_sigma_current_rate * T +
                       p.q_current_rate * p.q_current_rate * T * T / 2.0;
  EXPECT_NEAR(nav.covariance()(c, r), cross, 1e-6 * cross);
}

// Turning the current off (an overlay of one key) also drops its rate, without a config error.
TEST(Navigator, NoCurrentMeansNoCurrentRate) {
  NavParams p;
  p.applyVariant(Variant::kCanDyn);
  ASSERT_TRUE(p.estimate_current_rate);
  p.estimate_current = false;
  EXPECT_EQ(p.validate(), "");
  Navigator nav(p, defaultRemusModel());
  EXPECT_EQ(nav.configError(), "");
  EXPECT_FALSE(nav.layout().has_current);
  EXPECT_FALSE(nav.layout().has_current_rate);
  EXPECT_EQ(nav.layout().currentRate(), -1);
  initStill(&nav, kT0);
  EXPECT_TRUE(nav.initialized());
}

// At the surface the model does not describe the vehicle: without a DVL, fixes correct its
// position and motion but not the compass bias, the current or its rate.
TEST(Navigator, SurfaceFixesLeaveTheSlowStatesAlone) {
  NavParams schmidt;
  schmidt.applyVariant(Variant::kCanDyn);
  ASSERT_FALSE(schmidt.gps_corrects_slow_states);
  ASSERT_FALSE(schmidt.surface_reinit);
  NavParams optimal = schmidt;
  optimal.gps_corrects_slow_states = true;
  Navigator a(schmidt, defaultRemusModel()), b(optimal, defaultRemusModel());
  VehicleInput run;
  run.prop_speed = 780.0 * 2.0 * kPi / 60.0;
  for (Navigator* nav : {&a, &b}) {
    initStill(nav, kT0);
    for (double t = kT0; t <= kT0 + 20.0; t += 0.1) nav->add(Measurement::actuators(t, run));
    nav->processUntil(kT0 + 20.0);
    nav->predictTo(kT0 + 20.0);
  }
  const StateLayout L = a.layout();
  const std::vector<int> slow = {L.bias(), L.current(), L.current() + 1, L.currentRate(),
                                 L.currentRate() + 1};
  const Eigen::VectorXd x_before = a.state();
  const Eigen::MatrixXd P_before = a.covariance();
  for (Navigator* nav : {&a, &b}) {
    nav->add(Measurement::vehicleGps(kT0 + 20.0, x_before(kPosN) - 4.0, x_before(kPosE) + 3.0));
    nav->processUntil(kT0 + 20.0);
  }
  EXPECT_EQ(a.state()(slow), x_before(slow));
  EXPECT_LT((a.covariance()(slow, slow) - P_before(slow, slow)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_GT((b.state()(slow) - x_before(slow)).norm(), 1e-4);
  // The position itself takes the fix with the optimal gain in both.
  EXPECT_NEAR(a.state()(kPosN), b.state()(kPosN), 1e-9);
  EXPECT_LT(a.state()(kPosN), x_before(kPosN) - 1.0);
}

// The model's velocity error is a first-order Gauss-Markov process that moves the vehicle: it
// stays stationary (variance s^2) and, heading north, correlates with the north position as
// Cov(integral of du, du(T)) = s^2 tau (1 - exp(-T / tau)).
TEST(Navigator, ModelErrorIsGaussMarkovAndMovesTheVehicle) {
  NavParams p;
  p.applyVariant(Variant::kCanDyn);
  p.estimate_model_error = true;
  p.model_error_sigma_surge = 0.04;
  p.model_error_sigma_sway = 0.02;
  p.model_error_tau = 100.0;
  Navigator nav(p, defaultRemusModel());
  initStill(&nav, kT0);
  const int m = nav.layout().modelError();
  ASSERT_GE(m, 0);
  const double T = 150.0;
  nav.predictTo(kT0 + T);
  const Eigen::MatrixXd& P = nav.covariance();
  EXPECT_NEAR(P(m + kErrU, m + kErrU), 0.04 * 0.04, 1e-9);
  EXPECT_NEAR(P(m + kErrV, m + kErrV), 0.02 * 0.02, 1e-9);
  const double cross = 0.04 * 0.04 * 100.0 * (1.0 - std::exp(-T / 100.0));
  EXPECT_NEAR(P(kPosN, m + kErrU), cross, 0.01 * cross);
  // Heading north, sway error moves east.
  const double cross_v = 0.02 * 0.02 * 100.0 * (1.0 - std::exp(-T / 100.0));
  EXPECT_NEAR(P(kPosE, m + kErrV), cross_v, 0.01 * cross_v);
  EXPECT_TRUE(isSymmetricPositiveDefinite(P));
}

// The level frame puts the error along and across the heading in the horizontal plane: on a
// pitched vehicle the body frame's surge error climbs with it (depth sees sin(pitch) of it),
// the level one never reaches the depth, and moves the horizontal position by all of it.
TEST(Navigator, LevelModelErrorNeverMovesTheDepth) {
  const double pitch = 0.25, T = 60.0, tau = 100.0, s = 0.04;
  auto covariance = [&](bool level) {
    NavParams p;
    p.applyVariant(Variant::kCanDyn);
    p.estimate_model_error = true;
    p.model_error_level = level;
    p.model_error_sigma_surge = s;
    p.model_error_tau = tau;
    Navigator nav(p, defaultRemusModel());
    nav.add(Measurement::attitude(kT0, 0.0, pitch, 0.0));
    nav.add(Measurement::depth(kT0, 0.0));
    nav.add(Measurement::vehicleGps(kT0, 0.0, 0.0));
    nav.processUntil(kT0);
    // The compass holds the pitch against the model's righting moment.
    for (int k = 1; k <= static_cast<int>(T); ++k) {
      nav.add(Measurement::attitude(kT0 + k, 0.0, pitch, 0.0));
      nav.processUntil(kT0 + k);
    }
    return std::make_pair(Eigen::MatrixXd(nav.covariance()), nav.layout().modelError());
  };
  const auto body = covariance(false), level = covariance(true);
  const int mb = body.second, ml = level.second;
  ASSERT_GE(mb, 0);
  ASSERT_EQ(mb, ml);
  // cov(position, e) = R [s^2 tau (1 - exp(-T / tau)), 0] for a north-heading vehicle.
  const double cross = s * s * tau * (1.0 - std::exp(-T / tau));
  // The body frame's depth share: of the sign and size of -sin(pitch) (the pitch sags between
  // the compass's updates, so not all of it).
  EXPECT_LT(body.first(kPosD, mb + kErrU), -0.4 * std::sin(pitch) * cross);
  EXPECT_EQ(level.first(kPosD, ml + kErrU), 0.0);
  EXPECT_NEAR(level.first(kPosN, ml + kErrU), cross, 0.02 * cross);
  EXPECT_TRUE(isSymmetricPositiveDefinite(level.first));
}

// A modem reports a range once the packet is decoded, seconds after its TOA. Fused late, the
// vehicle is moved back along its velocity: the result must match the range fused on time.
TEST(Navigator, RangeDecodedSecondsLateIsFusedAsIfOnTime) {
  // A vehicle steaming north at 1 m/s, 10 m deep; the ship still, 400 m east.
  NavParams p = kinParams();
  p.init_surge = 1.0;
  p.init_sigma_surge = 0.02;
  p.init_sigma_position = 5.0;
  auto run = [&](double delay, Navigator* nav) {
    nav->add(Measurement::attitude(kT0, 0, 0, 0));
    nav->add(Measurement::depth(kT0, 10.0));
    nav->add(Measurement::vehicleGps(kT0, 0.0, 0.0));
    nav->processUntil(kT0);
    RangeMeasurement m;
    m.tol = kT0 + 5.0;
    m.ship_depth = 1.0;
    m.toa = m.tol + 0.27;
    const double north_at_toa = m.toa - kT0;  // 1 m/s north since kT0
    m.range = std::sqrt(north_at_toa * north_at_toa + 400.0 * 400.0 + 81.0);
    for (double t = kT0 + 0.25; t <= kT0 + 12.0 + 1e-9; t += 0.25) {
      nav->add(Measurement::attitude(t, 0, 0, 0));
      nav->add(Measurement::depth(t, 10.0));
      if (std::fmod(t - kT0, 1.0) < 1e-9) nav->add(Measurement::shipGps(t, 0.0, 400.0));
      if (std::abs(t - (m.toa + delay)) < 0.125) nav->add(Measurement::owtt(m));
      nav->processUntil(t);
    }
  };
  NavParams q = p;
  q.max_input_delay = 2.0;
  Navigator on_time(p, defaultRemusModel()), late(p, defaultRemusModel()),
      too_late(q, defaultRemusModel());
  run(0.0, &on_time);
  run(4.0, &late);
  run(4.0, &too_late);
  EXPECT_EQ(on_time.rangesUsed(), 1u);
  EXPECT_EQ(on_time.lateRanges(), 0u);
  EXPECT_EQ(late.rangesUsed(), 1u);
  EXPECT_EQ(late.lateRanges(), 1u);
  EXPECT_EQ(too_late.rangesUsed(), 0u);
  EXPECT_EQ(too_late.rejections().count("out_of_order:range"), 1u);
  // Without the range the east position keeps its 5 m prior; with it, on time or late, it is
  // known several times better, at the same place.
  const Estimate a = on_time.estimate(), b = late.estimate(), c = too_late.estimate();
  EXPECT_GT(c.position_cov(1, 1), 20.0);
  EXPECT_LT(a.position_cov(1, 1), 0.25 * c.position_cov(1, 1));
  // Late, it is re-filtered from the checkpoint before its TOA: the very same estimate.
  EXPECT_EQ(b.position, a.position);
  EXPECT_EQ(b.pose_cov, a.pose_cov);
  EXPECT_EQ(late.refiltered(), 1u);
}

TEST(Navigator, InputsSecondsOutOfOrderGiveTheInOrderResultExactly) {
  // Every sensor delivered late by up to 3 s, in a scrambled order, with no reorder window: the
  // filter rewinds and re-filters, and every measurement is reported to the callback once.
  auto run = [](bool scrambled, std::vector<std::string>* reported) {
    NavParams p = kinParams();
    p.reorder_window = 0.0;
    p.init_surge = 1.0;
    Navigator nav(p, defaultRemusModel());
    nav.setUpdateCallback([reported](const UpdateRecord& r) {
      reported->push_back(std::string(sensorName(r.sensor)) + "@" + std::to_string(r.time));
    });
    initStill(&nav, kT0);
    struct In {
      double arrival, t;
      int kind;
    };
    std::vector<In> inputs;
    for (int k = 1; k <= 240; ++k) {
      const double t = kT0 + 0.25 * k;
      // A fixed scramble: delays of 0-3 s that repeat every 7 inputs.
      const double delay = scrambled ? 0.5 * (k % 7) : 0.0;
      inputs.push_back({t + delay, t, k % 3});
    }
    std::stable_sort(inputs.begin(), inputs.end(),
                     [](const In& a, const In& b) { return a.arrival < b.arrival; });
    for (const In& in : inputs) {
      if (in.kind == 0) nav.add(Measurement::attitude(in.t, 0.0, 0.0, 0.01 * std::sin(in.t - kT0)));
      if (in.kind == 1) nav.add(Measurement::depth(in.t, 0.05 * std::cos(in.t - kT0)));
      if (in.kind == 2) nav.add(Measurement::shipGps(in.t, 300.0, 100.0));
      nav.processReady();
    }
    nav.processUntil(kT0 + 70.0);
    EXPECT_EQ(nav.rejections().count("out_of_order:attitude"), 0u);
    EXPECT_EQ(nav.refiltered() > 0, scrambled);
    return nav.estimate();
  };
  std::vector<std::string> in_order, scrambled;
  const Estimate a = run(false, &in_order), b = run(true, &scrambled);
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.pose_cov, b.pose_cov);
  EXPECT_EQ(a.ship, b.ship);
  std::sort(in_order.begin(), in_order.end());
  std::sort(scrambled.begin(), scrambled.end());
  EXPECT_EQ(in_order, scrambled);
  EXPECT_GT(in_order.size(), 200u);
}

TEST(Navigator, CheckpointsStayBoundedOverALongRun) {
  NavParams p = kinParams();
  p.max_input_delay = 5.0;
  p.checkpoint_period = 1.0;
  Navigator nav(p, defaultRemusModel());
  initStill(&nav, kT0);
  for (int k = 1; k <= 4000; ++k) {
    nav.add(Measurement::depth(kT0 + 0.25 * k, 0.0));
    nav.processReady();
  }
  EXPECT_LE(nav.numCheckpoints(), 7);
  // An input older than max_input_delay is refused, not re-filtered.
  EXPECT_FALSE(nav.add(Measurement::depth(kT0 + 0.25 * 4000 - 6.0, 0.0)));
  EXPECT_EQ(nav.rejections().at("out_of_order:depth"), 1u);
  EXPECT_TRUE(nav.add(Measurement::depth(kT0 + 0.25 * 4000 - 4.0, 0.0)));
}

TEST(Navigator, TheCompassAloneTeachesNothingAboutItsBias) {
  // The yaw starts from the compass (yaw = heading - bias), so its error carries the bias's and
  // is anti-correlated with it. Compass readings alone, however many, then leave the bias's
  // variance at its prior: they measure yaw + bias, which the start already knew.
  NavParams p;
  p.applyVariant(Variant::kCanDyn);
  p.current_hypotheses.clear();
  Navigator nav(p, defaultRemusModel());
  initStill(&nav, kT0);
  ASSERT_TRUE(nav.initialized());
  const int b = nav.layout().bias();
  const double prior = p.init_sigma_heading_bias * p.init_sigma_heading_bias;
  EXPECT_NEAR(nav.covariance()(b, b), prior, 1e-12);
  EXPECT_NEAR(nav.covariance()(kYaw, b), -prior, 1e-12);
  EXPECT_NEAR(nav.covariance()(kYaw, kYaw), p.init_sigma_attitude * p.init_sigma_attitude + prior,
              1e-12);
  for (int k = 1; k <= 20; ++k) nav.add(Measurement::attitude(kT0 + 0.1 * k, 0.0, 0.0, 0.0));
  nav.processUntil(kT0 + 2.0);
  EXPECT_NEAR(nav.covariance()(b, b), prior, 1e-3 * prior);
  EXPECT_TRUE(isSymmetricPositiveDefinite(nav.covariance()));
}

namespace {

// A still vehicle at the origin, ship fixes every second, and ranges from a ship that circles
// 200 m around a point 250 m north of it (one turn in `turn_s`: its bearing swings +-53 deg),
// read with a sound speed (1 + scale) times the water's. `edit` may change each range before
// it is added. Runs `cycles` TDMA cycles.
struct RangedStill {
  double scale = 0.0;
  double turn_s = 600.0;
  int cycles = 20;
  std::function<void(int, RangeMeasurement*)> edit;
  Eigen::Vector2d ship(double t) const {
    const double a = 2.0 * kPi * (t - kT0) / turn_s;
    return Eigen::Vector2d(250.0 + 200.0 * std::cos(a), 200.0 * std::sin(a));
  }
  void run(Navigator* nav) const {
    initStill(nav, kT0);
    const double c = 1500.0, ship_depth = 1.0;
    int k = 0;
    for (int cycle = 0; cycle < cycles; ++cycle) {
      for (double slot : {5.0, 10.0, 15.0}) {
        const double tol = kT0 + 30.0 * cycle + slot;
        const double distance = std::hypot(ship(tol).norm(), ship_depth);
        RangeMeasurement m;
        m.tol = tol;
        m.toa = tol + distance / (c / (1.0 + scale));  // the water's speed
        m.range = (m.toa - tol) * c;                   // the speed the range was told
        m.sound_speed = c;
        m.ship_depth = ship_depth;
        if (edit) edit(k, &m);
        Measurement in = Measurement::owtt(m);
        in.received_s = k++;  // which range a record is of, without looking at its stamps
        nav->add(in);
      }
      for (double t = kT0 + 30.0 * cycle + 1.0; t <= kT0 + 30.0 * (cycle + 1); t += 1.0) {
        const Eigen::Vector2d s = ship(t);
        feedStill(nav, t, s(0), s(1));
        nav->processUntil(t);
      }
    }
  }
};

double nees2(const Estimate& e) {
  const Eigen::Vector2d d = e.position.head<2>();  // the truth is the origin
  return d.dot(e.position_cov.topLeftCorner<2, 2>().inverse() * d);
}

}  // namespace

TEST(Navigator, TheRangeScaleStateLearnsASoundSpeedOnePercentOff) {
  // Told 1 % too fast a speed, every range reads 1 % long: 0.5-4.5 m here. A ship whose bearing
  // swings tells that from a position error (a scale moves the vehicle away from every bearing
  // at once); the filter must find the scale and stay honest about the position.
  RangedStill dive;
  dive.scale = 0.01;
  dive.cycles = 40;
  NavParams p = scaleParams();
  // A vehicle that holds still and knows it: what is left to learn is the ranges' scale.
  p.q_accel_linear = 0.002;
  p.q_position = 1e-3;
  Navigator nav(p, defaultRemusModel());
  dive.run(&nav);
  const Estimate e = nav.estimate();
  EXPECT_NEAR(e.range_scale, 0.01, 3.0 * e.range_scale_sigma);
  EXPECT_LT(e.range_scale_sigma, 0.003);  // from 0.015: the circling ship teaches it
  EXPECT_LT(nees2(e), 11.83);             // truth inside the 3-sigma ellipse
  EXPECT_EQ(nav.rangesUsed(), 120u);

  // Told the speed is exact (the filter before the state), it is confidently wrong: the ranges
  // pull the vehicle 3 m south, away from the ship, with a sigma of a metre.
  NavParams exact = p;
  exact.estimate_range_scale = false;
  exact.sigma_sound_speed_constant = 1e-9;
  Navigator trusting(exact, defaultRemusModel());
  dive.run(&trusting);
  EXPECT_GT(nees2(trusting.estimate()), 11.83);
  EXPECT_GT(nees2(trusting.estimate()), 4.0 * nees2(e));
}

TEST(Navigator, TheRangeBiasStateLearnsAConstantClockOffset) {
  // A 1 ms offset between the clocks: every range 1.5 m long, whatever its length. With the
  // bias state the filter finds it (and not a scale), and stays honest about the position.
  RangedStill dive;
  dive.cycles = 40;
  dive.edit = [](int, RangeMeasurement* m) {
    m->toa += 1e-3;
    m->range += 1e-3 * 1500.0;
  };
  NavParams p = scaleParams();
  p.q_accel_linear = 0.002;
  p.q_position = 1e-3;
  p.estimate_range_bias = true;
  Navigator nav(p, defaultRemusModel());
  dive.run(&nav);
  const Estimate e = nav.estimate();
  EXPECT_NEAR(e.range_bias, 1.5, 3.0 * e.range_bias_sigma);
  // From its 1.5 m prior; it trades with the scale and the position, which ranges of 50-450 m
  // from bearings +-53 deg apart only partly tell apart (measured 0.98 m).
  EXPECT_LT(e.range_bias_sigma, 1.1);
  EXPECT_LT(std::abs(e.range_scale), 3.0 * e.range_scale_sigma);
  EXPECT_LT(nees2(e), 11.83);
  EXPECT_EQ(nav.rangesUsed(), 120u);
}

TEST(Navigator, WithoutTheScaleStateARangeCarriesTheSpeedsUncertainty) {
  // The first range's innovation variance grows by (r sigma_c / c)^2 and by nothing else.
  auto first_range_variance = [](double sigma) {
    NavParams p = scaleParams();
    p.estimate_range_scale = false;
    p.sigma_sound_speed_constant = sigma;
    Navigator nav(p, defaultRemusModel());
    double s = 0.0, r = 0.0;
    nav.setUpdateCallback([&](const UpdateRecord& rec) {
      if (rec.sensor == Sensor::kRange && s == 0.0) s = rec.innovation_variance(0);
    });
    RangedStill dive;
    dive.cycles = 1;
    dive.edit = [&](int k, RangeMeasurement* m) {
      if (k == 0) r = m->range;
    };
    dive.run(&nav);
    nav.setUpdateCallback(nullptr);
    return std::make_pair(s, r);
  };
  const auto tight = first_range_variance(1e-9);
  const auto wide = first_range_variance(0.015);
  // The filter's own prediction of the range differs from the measured one by its innovation
  // only, far below a metre here, so r is the measured range to 1e-3.
  EXPECT_NEAR(wide.first - tight.first, std::pow(wide.second * 0.015, 2),
              1e-2 * std::pow(wide.second * 0.015, 2));
}

TEST(Navigator, ARangeWhoseToaSecondIsWrongIsRepairedAndCounted) {
  // The TOA's whole second comes from a host clock; one second off, the range is 1500 m
  // long. The filter must move it back to its real TOA and fuse it as the right range.
  RangedStill clean, faulty;
  faulty.edit = [](int k, RangeMeasurement* m) {
    if (k == 7 || k == 20 || k == 31) {
      m->toa += 1.0;
      m->range += 1500.0;
    }
  };
  Navigator a(scaleParams(), defaultRemusModel()), b(scaleParams(), defaultRemusModel());
  clean.run(&a);
  faulty.run(&b);
  EXPECT_EQ(b.clockSecondRepairs(), 3u);
  EXPECT_EQ(b.rejections().at("clock_second_repaired:range"), 3u);
  EXPECT_EQ(b.rangesUsed(), a.rangesUsed());
  // A still vehicle is where it was a second earlier: the repaired ranges are the clean ones.
  EXPECT_LT((b.estimate().position - a.estimate().position).norm(), 0.05);
  EXPECT_EQ(a.clockSecondRepairs(), 0u);
}

TEST(Navigator, ARangesUpdateCarriesTheRangeAsFused) {
  // A caller finds the range it gave in the update record by what it carried along
  // (received_s), with the TOA and the range the filter fused: a repaired one moved by its
  // whole second, where a lookup by the given TOA would miss it.
  RangedStill faulty;
  std::map<int, RangeMeasurement> given, fused;
  faulty.edit = [&](int k, RangeMeasurement* m) {
    if (k == 7 || k == 20) {
      m->toa += 1.0;
      m->range += 1500.0;
    }
    given[k] = *m;
  };
  Navigator nav(scaleParams(), defaultRemusModel());
  int records = 0;
  nav.setUpdateCallback([&](const UpdateRecord& rec) {
    if (rec.sensor != Sensor::kRange) return;
    ++records;
    EXPECT_EQ(rec.measurement.sensor, Sensor::kRange);
    EXPECT_EQ(rec.measurement.t, rec.time);
    EXPECT_EQ(rec.measurement.range.toa, rec.time);
    fused[static_cast<int>(rec.measurement.received_s)] = rec.measurement.range;
  });
  faulty.run(&nav);
  nav.setUpdateCallback(nullptr);
  EXPECT_EQ(nav.clockSecondRepairs(), 2u);
  ASSERT_EQ(fused.size(), given.size());
  EXPECT_EQ(records, static_cast<int>(given.size()));  // each reported once
  for (int k : {7, 20}) {
    EXPECT_NEAR(fused[k].toa, given[k].toa - 1.0, 1e-6);
    EXPECT_NEAR(fused[k].range, given[k].range - 1500.0, 1e-6);
    EXPECT_EQ(fused[k].tol, given[k].tol);
  }
  EXPECT_EQ(fused[3].toa, given[3].toa);
  EXPECT_EQ(fused[3].range, given[3].range);
}

TEST(Navigator, AWrongSecondThePriorCannotPlaceIsRefused) {
  // With the vehicle known only to 280 m, a range 1500 m long could be a second off or the
  // vehicle could be far away: neither is certain, so the range is refused and counted.
  NavParams p = scaleParams();
  p.init_sigma_position = 400.0;
  p.sigma_vehicle_gps = 400.0;  // the one fix that starts it is as vague
  Navigator nav(p, defaultRemusModel());
  RangedStill dive;
  dive.cycles = 1;
  dive.edit = [](int k, RangeMeasurement* m) {
    if (k == 0) {
      m->toa += 1.0;
      m->range += 1500.0;
    }
  };
  dive.run(&nav);
  EXPECT_EQ(nav.rejections().count("clock_second_ambiguous:range"), 1u);
  EXPECT_EQ(nav.clockSecondRepairs(), 0u);
  EXPECT_EQ(nav.rangesUsed(), 2u);
}

TEST(Navigator, AProfileRescalesEachRangeToItsSpeed) {
  // Ranges told 1500 m/s in 1482 m/s water, with a profile of that water, give the filter
  // what ranges told 1482 m/s give it (and the profile's narrower prior in both).
  marine_io::SoundSpeedProfile water;
  water.depth_m = {0.0, 100.0};
  water.sound_speed_mps = {1482.0, 1482.0};
  RangedStill told_1500, told_right;
  told_1500.scale = 1500.0 / 1482.0 - 1.0;
  told_right.scale = told_1500.scale;  // the same water
  told_right.edit = [](int, RangeMeasurement* m) {
    m->range = (m->toa - m->tol) * 1482.0;
    m->sound_speed = 1482.0;
  };
  Navigator a(scaleParams(), defaultRemusModel()), b(scaleParams(), defaultRemusModel());
  ASSERT_TRUE(a.setSoundSpeedProfile(water));
  ASSERT_TRUE(b.setSoundSpeedProfile(water));
  told_1500.run(&a);
  told_right.run(&b);
  EXPECT_LT((a.estimate().position - b.estimate().position).norm(), 1e-6);
  EXPECT_NEAR(a.estimate().range_scale_sigma, b.estimate().range_scale_sigma, 1e-9);
  EXPECT_LT(std::abs(a.estimate().range_scale), 3.0 * a.estimate().range_scale_sigma);
  // A profile that is not one is refused, counted, and changes nothing.
  marine_io::SoundSpeedProfile bad;
  bad.depth_m = {10.0, 5.0};
  bad.sound_speed_mps = {1482.0, 1482.0};
  EXPECT_FALSE(a.setSoundSpeedProfile(bad));
  EXPECT_EQ(a.rejections().at("bad_profile:range"), 1u);
  EXPECT_TRUE(a.hasSoundSpeedProfile());
}

TEST(Navigator, AProfileArrivingMidDiveRestartsTheScaleFromItsPrior) {
  RangedStill dive;
  dive.cycles = 4;
  Navigator nav(scaleParams(), defaultRemusModel());
  dive.run(&nav);
  ASSERT_LT(nav.estimate().range_scale_sigma, 0.015);
  marine_io::SoundSpeedProfile water;
  water.depth_m = {0.0};
  water.sound_speed_mps = {1500.0};
  ASSERT_TRUE(nav.setSoundSpeedProfile(water));
  const int k = nav.layout().rangeScale();
  EXPECT_DOUBLE_EQ(nav.state()(k), 0.0);
  EXPECT_DOUBLE_EQ(nav.covariance()(k, k), std::pow(scaleParams().sigma_sound_speed_profile, 2));
  EXPECT_DOUBLE_EQ(nav.covariance().row(k).norm(), scaleParams().sigma_sound_speed_profile *
                                                       scaleParams().sigma_sound_speed_profile);
}
