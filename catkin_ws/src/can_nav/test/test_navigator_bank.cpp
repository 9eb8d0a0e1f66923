#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "can_nav/core/geometry.h"
#include "can_nav/core/navigator.h"
#include "can_nav/core/navigator_bank.h"

using namespace can_nav::core;

namespace {

constexpr double kT0 = 1513004400.0;        // a UTC :00: TDMA launches at kT0 + 5, 10, 15, 35, ...
constexpr double kProp = 81.7;              // rad/s, about 1.3 m/s for the REMUS model
constexpr double kDuration = 600.0;         // s
const Eigen::Vector2d kShip(150.0, 250.0);  // a ship holding station (m, NED)

// Feeds what every filter of these tests sees: the propeller, level attitude heading north,
// depth 0 and one GPS fix at the start.
template <class Filter>
void feedVehicle(Filter* f, double t0, double t1) {
  VehicleInput in;
  in.prop_speed = kProp;
  for (double t = t0; t <= t1 + 1e-9; t += 0.1) {
    f->add(Measurement::actuators(t, in));
    const long k = std::lround((t - kT0) / 0.1);
    if (k % 4 == 0) {
      f->add(Measurement::attitude(t, 0.0, 0.0, 0.0));
      f->add(Measurement::depth(t, 0.0));
    }
    if (k % 10 == 0) f->add(Measurement::shipGps(t, kShip(0), kShip(1)));
    if (k == 0) f->add(Measurement::vehicleGps(t, 0.0, 0.0));
  }
}

// The vehicle's track through the water, flown by the model itself (a filter with no current
// and no ranges), every 0.1 s; over ground it is this plus current * (t - kT0). The propeller
// sees the water, so the current does not change the water track.
std::vector<Eigen::Vector2d> waterTrack() {
  NavParams p;
  p.applyVariant(Variant::kCanDyn);
  p.current_hypotheses.clear();
  p.estimate_current = false;
  p.use_ranges = false;
  Navigator nav(p, defaultRemusModel());
  feedVehicle(&nav, kT0, kT0 + kDuration + 1.0);
  std::vector<Eigen::Vector2d> track;
  for (int k = 0; k <= std::lround((kDuration + 1.0) / 0.1); ++k) {
    nav.processUntil(kT0 + 0.1 * k);
    nav.predictTo(kT0 + 0.1 * k);
    track.push_back(nav.estimate().position.head<2>());
  }
  return track;
}

Eigen::Vector2d truthAt(const std::vector<Eigen::Vector2d>& water, const Eigen::Vector2d& current,
                        double t) {
  const double s = (t - kT0) / 0.1;
  const int k = std::min(static_cast<int>(s), static_cast<int>(water.size()) - 2);
  const double a = s - k;
  return (1.0 - a) * water[k] + a * water[k + 1] + current * (t - kT0);
}

// Ranges and range-rates from the station-keeping ship, noise-free, in every TDMA slot.
template <class Filter>
void feedRanges(Filter* f, const std::vector<Eigen::Vector2d>& water,
                const Eigen::Vector2d& current) {
  for (double cycle = kT0; cycle < kT0 + kDuration - 20.0; cycle += 30.0) {
    for (double slot : {5.0, 10.0, 15.0}) {
      RangeMeasurement m;
      m.tol = cycle + slot;
      m.has_ship_position = false;
      m.ship_depth = 1.0;
      // Iterate the arrival time: the range is to the vehicle where it is at TOA.
      double toa = m.tol;
      Eigen::Vector2d d;
      for (int i = 0; i < 3; ++i) {
        d = truthAt(water, current, toa) - kShip;
        toa = m.tol + std::hypot(d.norm(), 1.0) / 1500.0;
      }
      m.toa = toa;
      m.range = std::hypot(d.norm(), 1.0);
      const Eigen::Vector2d v =
          (truthAt(water, current, toa + 0.05) - truthAt(water, current, toa - 0.05)) / 0.1;
      m.has_range_rate = true;
      m.range_rate = v.dot(d) / m.range;
      f->add(Measurement::owtt(m));
    }
  }
}

NavParams bankParams() {
  NavParams p;
  p.applyVariant(Variant::kCanDyn);  // the three hypotheses
  // These ranges are exact up to their noise: the sound speed is known, not a 1.5 % guess
  // (on one straight leg from a ship holding station a scale error and a current look alike;
  // the scale's own tests are in test_navigator.cpp).
  p.estimate_range_scale = false;
  p.sigma_sound_speed_constant = 1e-9;
  return p;
}

struct BankRun {
  std::vector<double> weights;
  double error = 0.0;  ///< final horizontal error of the mixture (m)
  Estimate estimate;
};

BankRun runBank(const Eigen::Vector2d& current, NavigatorBank* bank) {
  const std::vector<Eigen::Vector2d> water = waterTrack();
  feedVehicle(bank, kT0, kT0 + kDuration);
  feedRanges(bank, water, current);
  bank->processUntil(kT0 + kDuration);
  bank->predictTo(kT0 + kDuration);
  BankRun r;
  r.weights = bank->weights();
  r.estimate = bank->estimate();
  r.error = (r.estimate.position.head<2>() - truthAt(water, current, kT0 + kDuration)).norm();
  return r;
}

int indexOf(const NavigatorBank& b, const std::string& name) {
  for (int i = 0; i < b.size(); ++i)
    if (b.hypothesisName(i) == name) return i;
  return -1;
}

}  // namespace

TEST(NavigatorBank, OneHypothesisIsExactlyOneNavigator) {
  NavParams p = bankParams();
  p.current_hypotheses = {CurrentHypothesis::kChanging};
  NavigatorBank bank(p, defaultRemusModel());
  ASSERT_EQ(bank.size(), 1);
  NavParams single = p;
  single.current_hypotheses.clear();
  Navigator nav(single, defaultRemusModel());
  const std::vector<Eigen::Vector2d> water = waterTrack();
  const Eigen::Vector2d current(0.0, 0.2);
  feedVehicle(&bank, kT0, kT0 + kDuration);
  feedRanges(&bank, water, current);
  feedVehicle(&nav, kT0, kT0 + kDuration);
  feedRanges(&nav, water, current);
  bank.processUntil(kT0 + kDuration);
  nav.processUntil(kT0 + kDuration);
  const Estimate a = bank.estimate(), b = nav.estimate();
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.pose_cov, b.pose_cov);
  EXPECT_EQ(a.current, b.current);
  EXPECT_EQ(bank.rangesUsed(), nav.rangesUsed());
  EXPECT_GT(bank.rangesUsed(), 40u);
  EXPECT_DOUBLE_EQ(bank.weights()[0], 1.0);
}

TEST(NavigatorBank, A0p25MpsCurrentRulesOutStillWater) {
  NavigatorBank bank(bankParams(), defaultRemusModel());
  ASSERT_EQ(bank.configError(), "");
  ASSERT_EQ(bank.size(), 3);
  const BankRun r = runBank(Eigen::Vector2d(0.0, 0.25), &bank);
  const int none = indexOf(bank, "none");
  ASSERT_GE(none, 0);
  EXPECT_LT(r.weights[none], 0.01);
  EXPECT_NEAR(r.weights[0] + r.weights[1] + r.weights[2], 1.0, 1e-12);
  // 150 m of drift over ground in 10 minutes; the mixture knows where the vehicle is.
  EXPECT_LT(r.error, 3.0);
  // On one straight leg an eastward current and a compass bias look alike (the bias is measured
  // minus true heading); together they must make the 0.25 m/s of eastward drift.
  const double drift =
      r.estimate.current(1) - r.estimate.velocity_water(0) * r.estimate.heading_bias;
  EXPECT_NEAR(drift, 0.25, 0.02);
}

TEST(NavigatorBank, StillWaterFavoursTheStillWaterFilter) {
  NavigatorBank bank(bankParams(), defaultRemusModel());
  const BankRun r = runBank(Eigen::Vector2d::Zero(), &bank);
  const int none = indexOf(bank, "none");
  // Every hypothesis explains still water; the one that does not allow a current predicts the
  // ranges with less spread and gains.
  EXPECT_GT(r.weights[none], 1.0 / 3.0);
  EXPECT_EQ(bank.hypothesisName(static_cast<int>(
                std::max_element(r.weights.begin(), r.weights.end()) - r.weights.begin())),
            "none");
  EXPECT_LT(r.error, 2.0);
}

TEST(NavigatorBank, EstimateIsTheMixtureOfTheMembers) {
  NavigatorBank bank(bankParams(), defaultRemusModel());
  runBank(Eigen::Vector2d(0.1, 0.1), &bank);
  const Estimate mix = bank.estimate();
  const std::vector<double> w = bank.weights();
  // The moments of a Gaussian mixture: mean sum w_i m_i, covariance
  // sum w_i (P_i + (m_i - m)(m_i - m)^T).
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Vector2d current = Eigen::Vector2d::Zero();
  for (int i = 0; i < bank.size(); ++i) {
    mean += w[i] * bank.member(i).estimate().position;
    current += w[i] * bank.member(i).estimate().current;
  }
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i = 0; i < bank.size(); ++i) {
    const Estimate e = bank.member(i).estimate();
    const Eigen::Vector3d d = e.position - mean;
    cov += w[i] * (e.position_cov + d * d.transpose());
  }
  EXPECT_LT((mix.position - mean).norm(), 1e-9);
  EXPECT_LT((mix.position_cov - cov).norm(), 1e-9);
  EXPECT_LT((mix.pose_cov.topLeftCorner<3, 3>() - cov).norm(), 1e-9);
  EXPECT_LT((mix.current - current).norm(), 1e-12);
  // The still-water member has no current and no current uncertainty: the mixture's current
  // covariance is still positive definite from the others.
  EXPECT_GT(mix.current_cov.determinant(), 0.0);
  EXPECT_TRUE(mix.pose_cov.allFinite() && mix.twist_cov.allFinite() && mix.ship_cov.allFinite());
}

TEST(NavigatorBank, TwoThreadsGiveTheOneThreadResultExactly) {
  NavParams serial = bankParams();
  serial.parallel_hypotheses = false;
  NavigatorBank a(bankParams(), defaultRemusModel()), b(serial, defaultRemusModel());
  std::vector<double> reported_a, reported_b;
  a.setUpdateCallback([&](const UpdateRecord& r) { reported_a.push_back(r.nis); });
  b.setUpdateCallback([&](const UpdateRecord& r) { reported_b.push_back(r.nis); });
  const BankRun ra = runBank(Eigen::Vector2d(0.05, 0.15), &a);
  const BankRun rb = runBank(Eigen::Vector2d(0.05, 0.15), &b);
  EXPECT_EQ(ra.estimate.position, rb.estimate.position);
  EXPECT_EQ(ra.estimate.pose_cov, rb.estimate.pose_cov);
  EXPECT_EQ(ra.weights, rb.weights);
  EXPECT_EQ(reported_a, reported_b);
  EXPECT_GT(reported_a.size(), 1000u);
}

// advanceTo is processUntil then predictTo in one hand-over to the worker thread: stepping a
// run second by second either way (hundreds of hand-overs) gives the same bits.
TEST(NavigatorBank, AdvanceToIsProcessThenPredict) {
  NavigatorBank a(bankParams(), defaultRemusModel()), b(bankParams(), defaultRemusModel());
  const std::vector<Eigen::Vector2d> water = waterTrack();
  const Eigen::Vector2d current(0.05, 0.15);
  for (NavigatorBank* bank : {&a, &b}) {
    feedVehicle(bank, kT0, kT0 + kDuration);
    feedRanges(bank, water, current);
  }
  for (double t = kT0; t <= kT0 + kDuration; t += 1.0) {
    a.advanceTo(t);
    b.processUntil(t);
    b.predictTo(t);
    ASSERT_EQ(a.time(), b.time());
  }
  EXPECT_TRUE(a.initialized());
  EXPECT_EQ(a.estimate().position, b.estimate().position);
  EXPECT_EQ(a.estimate().pose_cov, b.estimate().pose_cov);
  EXPECT_EQ(a.weights(), b.weights());
}

TEST(NavigatorBank, BadInputIsRejectedOnceAndCounted) {
  NavigatorBank bank(bankParams(), defaultRemusModel());
  EXPECT_FALSE(bank.add(Measurement::depth(kT0, std::nan(""))));
  EXPECT_EQ(bank.rejections().size(), 1u);
  NavParams bad = bankParams();
  bad.sigma_range = -1.0;
  NavigatorBank broken(bad, defaultRemusModel());
  EXPECT_NE(broken.configError().find("sigma_range"), std::string::npos);
}
