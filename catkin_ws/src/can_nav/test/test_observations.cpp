#include <gtest/gtest.h>

#include "can_nav/core/geometry.h"
#include "can_nav/core/observations.h"
#include "test_util.h"

using namespace can_nav::core;

namespace {

struct Fixture {
  StateLayout layout;
  Eigen::VectorXd x;
  Fixture(bool current, bool bias, bool model_error = false, bool current_rate = false,
          bool range_scale = false, bool range_bias = false) {
    layout.has_current = current;
    layout.has_bias = bias;
    layout.has_model_error = model_error;
    layout.has_current_rate = current_rate;
    layout.has_range_scale = range_scale;
    layout.has_range_bias = range_bias;
    x = Eigen::VectorXd::Zero(layout.clone(2));  // two clones
    x.head<12>() << 120.0, -40.0, 2.5, 0.03, -0.05, 2.9, 1.3, 0.04, -0.02, 0.0, 0.01, 0.03;
    if (current) x.segment<2>(kCurrentN) << 0.1, -0.12;
    if (bias) x(layout.bias()) = 0.05;
    if (model_error) x.segment<2>(layout.modelError()) << -0.04, 0.02;
    if (current_rate) x.segment<2>(layout.currentRate()) << 1e-4, -2e-4;
    if (range_scale) x(layout.rangeScale()) = 0.012;
    if (range_bias) x(layout.rangeBias()) = 1.3;
    x.segment<4>(layout.ship()) << 300.0, 200.0, 1.0, -0.5;
    x.segment<4>(layout.clone(0)) << 290.0, 205.0, 1.1, -0.4;
    x.segment<4>(layout.clone(1)) << 295.0, 202.0, 1.0, -0.45;
  }
};

void expectJacobian(const std::function<Prediction(const Eigen::VectorXd&)>& pred,
                    const Eigen::VectorXd& x) {
  const Prediction p = pred(x);
  const Eigen::MatrixXd Hn =
      numericalJacobian([&](const Eigen::VectorXd& xi) { return pred(xi).h; }, x);
  EXPECT_LT((p.H - Hn).cwiseAbs().maxCoeff(), 1e-6) << "analytic\n" << p.H << "\nnumeric\n" << Hn;
}

}  // namespace

TEST(Observations, JacobiansMatchNumeric) {
  for (int extra = 0; extra < 7; ++extra) {
    for (bool bias : {false, true}) {
      // 0: nothing, 1: current, 2: current + model error, 3: current + rate + model error,
      // 4: all of those and the range scale, 5: and the range bias, 6: the bias alone.
      Fixture f(extra > 0 && extra < 6, bias, extra >= 2 && extra < 6, extra >= 3 && extra < 6,
                extra == 4 || extra == 5, extra >= 5);
      const StateLayout L = f.layout;
      const int c1 = L.clone(1);
      expectJacobian([&](const Eigen::VectorXd& x) { return predictRange(x, L, c1, 1.0); }, f.x);
      expectJacobian([&](const Eigen::VectorXd& x) { return predictRangeRate(x, L, c1, 1.0); },
                     f.x);
      expectJacobian([&](const Eigen::VectorXd& x) { return predictDepth(x, L); }, f.x);
      expectJacobian([&](const Eigen::VectorXd& x) { return predictAttitude(x, L); }, f.x);
      expectJacobian([&](const Eigen::VectorXd& x) { return predictDvl(x, L); }, f.x);
      expectJacobian([&](const Eigen::VectorXd& x) { return predictVehiclePosition(x, L); }, f.x);
      expectJacobian([&](const Eigen::VectorXd& x) { return predictShipPosition(x, L, L.ship()); },
                     f.x);
      expectJacobian([&](const Eigen::VectorXd& x) { return predictVehicleMotion(x, L); }, f.x);
      expectJacobian(
          [&](const Eigen::VectorXd& x) {
            return predictClonedRangeRate(x, L.clone(0), c1, 1.5, -0.2);
          },
          f.x);
      expectJacobian(
          [&](const Eigen::VectorXd& x) { return predictRangeRate(x, L, c1, 1.0, false); }, f.x);
      expectJacobian(
          [&](const Eigen::VectorXd& x) {
            return predictClonedRangeRate(x, L.clone(0), c1, 1.5, -0.2, L.rangeScale());
          },
          f.x);
    }
  }
}

TEST(Observations, LevelModelErrorJacobiansMatchNumeric) {
  Fixture f(true, true, true, true, true, true);
  f.layout.model_error_level = true;
  const StateLayout L = f.layout;
  const int c1 = L.clone(1);
  expectJacobian([&](const Eigen::VectorXd& x) { return predictRangeRate(x, L, c1, 1.0); }, f.x);
  expectJacobian([&](const Eigen::VectorXd& x) { return predictDvl(x, L); }, f.x);
  expectJacobian([&](const Eigen::VectorXd& x) { return predictVehicleMotion(x, L); }, f.x);
}

TEST(Observations, LevelModelErrorIsHorizontalInTheWorld) {
  // The ground velocity the DVL sees, with and without the error, rotated to the world: the
  // level error adds Rz(yaw) [e_u e_v 0], nothing vertical, whatever the roll and pitch.
  for (bool level : {false, true}) {
    Fixture with(true, true, true), without(true, true, false);
    with.layout.model_error_level = level;
    const Eigen::Vector3d att = with.x.segment<3>(kRoll);
    const Eigen::Matrix3d R = bodyToWorld(att(0), att(1), att(2));
    const Eigen::Vector3d d =
        R * (predictDvl(with.x, with.layout).h - predictDvl(without.x, without.layout).h);
    const Eigen::Vector2d e = with.x.segment<2>(with.layout.modelError());
    const Eigen::Vector3d expected =
        level ? Eigen::Vector3d(bodyToWorld(0.0, 0.0, att(2)).leftCols<2>() * e)
              : Eigen::Vector3d(R.leftCols<2>() * e);
    EXPECT_LT((d - expected).norm(), 1e-12) << "level " << level;
    if (level)
      EXPECT_NEAR(d(2), 0.0, 1e-15);
    else
      EXPECT_GT(std::abs(d(2)), 1e-3);  // the fixture is pitched by -0.05 rad
  }
}

TEST(Observations, TheRangeScaleStretchesRangesAndDopplerRangeRates) {
  // A range reads (1 + s) times the distance; so does a range-rate from a Doppler shift turned
  // into m/s with the same sound speed, and a d(range)/dt that is not one does not.
  Fixture plain(true, true, false, true, false);
  Fixture scaled(true, true, false, true, true);
  const double s = scaled.x(scaled.layout.rangeScale());
  const int cp = plain.layout.clone(0), cs = scaled.layout.clone(0);
  const double r = predictRange(plain.x, plain.layout, cp, 1.0).h(0);
  EXPECT_NEAR(predictRange(scaled.x, scaled.layout, cs, 1.0).h(0), (1.0 + s) * r, 1e-9);
  const double rr = predictRangeRate(plain.x, plain.layout, cp, 1.0).h(0);
  ASSERT_GT(std::abs(rr), 0.1);
  EXPECT_NEAR(predictRangeRate(scaled.x, scaled.layout, cs, 1.0).h(0), (1.0 + s) * rr, 1e-12);
  const Prediction independent = predictRangeRate(scaled.x, scaled.layout, cs, 1.0, false);
  EXPECT_NEAR(independent.h(0), rr, 1e-12);
  EXPECT_EQ(independent.H(0, scaled.layout.rangeScale()), 0.0);
  // d range / d s is the distance itself: a 1 % error of the speed is 1 % of the range.
  EXPECT_NEAR(predictRange(scaled.x, scaled.layout, cs, 1.0).H(0, scaled.layout.rangeScale()), r,
              1e-9);
  // The state sits between the current's rate and the ship, and moves the ship by one.
  EXPECT_EQ(scaled.layout.rangeScale(), plain.layout.ship());
  EXPECT_EQ(scaled.layout.ship(), plain.layout.ship() + 1);
}

TEST(Observations, TheRangeBiasAddsTheSameMetresToEveryRangeAndNothingToItsRate) {
  Fixture plain(true, true, false, true, true, false);
  Fixture biased(true, true, false, true, true, true);
  const double b = biased.x(biased.layout.rangeBias());
  for (int k : {0, 1}) {
    const int cp = plain.layout.clone(k), cb = biased.layout.clone(k);
    const Prediction r = predictRange(biased.x, biased.layout, cb, 1.0);
    EXPECT_NEAR(r.h(0), predictRange(plain.x, plain.layout, cp, 1.0).h(0) + b, 1e-9);
    EXPECT_DOUBLE_EQ(r.H(0, biased.layout.rangeBias()), 1.0);
    const Prediction rr = predictRangeRate(biased.x, biased.layout, cb, 1.0);
    EXPECT_NEAR(rr.h(0), predictRangeRate(plain.x, plain.layout, cp, 1.0).h(0), 1e-12);
    EXPECT_EQ(rr.H(0, biased.layout.rangeBias()), 0.0);
  }
  EXPECT_EQ(biased.layout.rangeBias(), biased.layout.rangeScale() + 1);
  EXPECT_EQ(biased.layout.ship(), plain.layout.ship() + 1);
}

TEST(Observations, RangeIsBetweenVehicleAndTheChosenClone) {
  Fixture f(false, false);
  const double ship_depth = 1.0;
  const Eigen::Vector3d dp(120.0 - 290.0, -40.0 - 205.0, 2.5 - ship_depth);
  EXPECT_NEAR(predictRange(f.x, f.layout, f.layout.clone(0), ship_depth).h(0), dp.norm(), 1e-9);
  // Only the vehicle position and that clone's position enter the Jacobian.
  const Prediction p = predictRange(f.x, f.layout, f.layout.clone(0), ship_depth);
  EXPECT_EQ(p.H.block(0, f.layout.ship(), 1, 4).norm(), 0.0);
  EXPECT_EQ(p.H.block(0, f.layout.clone(1), 1, 4).norm(), 0.0);
  EXPECT_GT(p.H.block(0, f.layout.clone(0), 1, 2).norm(), 0.0);
}

TEST(Observations, RangeWithVehicleOffsetIsTheRangeFromTheMovedVehicle) {
  // A late range's vehicle at TOA: the offset must act exactly like moving the vehicle.
  Fixture f(false, false);
  const Eigen::Vector3d offset(-6.5, 2.0, 0.3);
  Eigen::VectorXd moved = f.x;
  moved.head<3>() += offset;
  const int c = f.layout.clone(0);
  const Prediction a = predictRange(f.x, f.layout, c, 1.0, offset);
  const Prediction b = predictRange(moved, f.layout, c, 1.0);
  EXPECT_NEAR(a.h(0), b.h(0), 1e-9);
  EXPECT_LT((a.H - b.H).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(std::abs(a.h(0) - predictRange(f.x, f.layout, c, 1.0).h(0)), 1.0);
}

TEST(Observations, RangeRateSignOpening) {
  // Vehicle north of a still ship, moving north at 1 m/s: the range opens at 1 m/s.
  Fixture f(false, false);
  f.x.head<12>().setZero();
  f.x(kPosN) = 100.0;
  f.x(kVelU) = 1.0;
  f.x.segment<4>(f.layout.clone(0)) << 0.0, 0.0, 0.0, 0.0;
  EXPECT_NEAR(predictRangeRate(f.x, f.layout, f.layout.clone(0), 0.0).h(0), 1.0, 1e-6);
  f.x(kYaw) = kPi;  // now heading south: closing
  EXPECT_NEAR(predictRangeRate(f.x, f.layout, f.layout.clone(0), 0.0).h(0), -1.0, 1e-6);
}

TEST(Observations, ClonedRangeRateIsTheRangeRateOfTheClonedMotion) {
  // A vehicle clone holding predictVehicleMotion's first rows, with its depth and vertical
  // velocity passed as known, gives the range-rate predictRangeRate gives from the live state.
  for (bool current : {false, true}) {
    Fixture f(current, true, current, current);
    const StateLayout L = f.layout;
    const double ship_depth = 1.0;
    const Prediction motion = predictVehicleMotion(f.x, L);
    Eigen::VectorXd x = f.x;
    x.segment<kShipDim>(L.clone(0)) = motion.h.head<kShipDim>();
    const double cloned =
        predictClonedRangeRate(x, L.clone(0), L.clone(1), motion.h(4) - ship_depth, motion.h(5))
            .h(0);
    EXPECT_NEAR(cloned, predictRangeRate(f.x, L, L.clone(1), ship_depth).h(0), 1e-12);
    // And the motion is the position and the world velocity over ground.
    EXPECT_EQ(motion.h.head<2>(), f.x.head<2>());
    const Eigen::Vector3d v_world =
        bodyToWorld(f.x(kRoll), f.x(kPitch), f.x(kYaw)) * groundVelocityBody(f.x, L);
    EXPECT_LT((Eigen::Vector3d(motion.h(2), motion.h(3), motion.h(5)) - v_world).norm(), 1e-12);
    EXPECT_DOUBLE_EQ(motion.h(4), f.x(kPosD));
  }
}

TEST(Observations, HeadingIncludesBias) {
  Fixture f(false, true);
  EXPECT_NEAR(predictAttitude(f.x, f.layout).h(2), 2.9 + 0.05, 1e-12);
}

TEST(Observations, ModelErrorAddsToTheVelocityThroughTheWater) {
  // Heading east, level: the model says 1.0 m/s surge; the vehicle makes 0.05 less and drifts
  // 0.03 to starboard (south). A DVL sees that, and so does the range-rate.
  Fixture f(true, false, true);
  f.x.segment<3>(kRoll) << 0.0, 0.0, kPi / 2;
  f.x.segment<3>(kVelU) << 1.0, 0.0, 0.0;
  f.x.segment<2>(kCurrentN) << 0.0, 0.0;
  f.x.segment<2>(f.layout.modelError()) << -0.05, 0.03;
  const Eigen::Vector3d v = predictDvl(f.x, f.layout).h;
  EXPECT_NEAR(v(0), 0.95, 1e-12);
  EXPECT_NEAR(v(1), 0.03, 1e-12);
  // The ship due east and still: the range closes at the eastward speed, 0.95 m/s.
  f.x.head<3>() << 0.0, 0.0, 0.0;
  f.x.segment<4>(f.layout.clone(0)) << 0.0, 500.0, 0.0, 0.0;
  EXPECT_NEAR(predictRangeRate(f.x, f.layout, f.layout.clone(0), 0.0).h(0), -0.95, 1e-6);
}

TEST(Observations, DvlMeasuresOverGround) {
  Fixture f(true, false);
  f.x.segment<3>(kRoll).setZero();
  f.x.segment<3>(kVelU) << 1.0, 0.0, 0.0;
  f.x.segment<2>(kCurrentN) << 0.2, 0.1;  // heading north: +0.2 surge, +0.1 sway
  const Eigen::Vector3d v = predictDvl(f.x, f.layout).h;
  EXPECT_NEAR(v(0), 1.2, 1e-12);
  EXPECT_NEAR(v(1), 0.1, 1e-12);
}

TEST(Observations, TwistCovarianceWithCurrent) {
  StateLayout L;
  L.has_current = true;
  const int n = L.base();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  x(kYaw) = 90 * kDegToRad;  // facing east: an eastward current is along surge
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) P(i, i) = 0.01 * (i + 1);
  const Eigen::Matrix<double, 6, 6> t = twistCovariance(x, P, L);
  EXPECT_NEAR(t(0, 0), P(kVelU, kVelU) + P(kCurrentE, kCurrentE), 1e-12);
  // Sway sees the northward current with a minus sign (north is to port); variance adds.
  EXPECT_NEAR(t(1, 1), P(kVelV, kVelV) + P(kCurrentN, kCurrentN), 1e-12);
  EXPECT_NEAR(t(2, 2), P(kVelW, kVelW), 1e-12);
  EXPECT_NEAR(t(5, 5), P(kRateR, kRateR), 1e-12);
}
