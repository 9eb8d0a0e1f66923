#include <memory>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "can_nav/core/geometry.h"
#include "can_nav/core/process_model.h"
#include "test_util.h"

using namespace can_nav::core;

namespace {

Eigen::VectorXd typicalState(int n) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  x << 10.0, -5.0, 2.5, 0.05, -0.1, 0.7, 1.25, 0.05, -0.02, 0.01, -0.02, 0.05,
      Eigen::VectorXd::Zero(n - 12);
  if (n == 14) x.tail<2>() << 0.12, -0.08;
  return x;
}

VehicleInput typicalInput() {
  VehicleInput in;
  in.fin = {{0.08, 0.08, -0.05, -0.04}};
  in.prop_speed = 81.7;
  return in;
}

// exact: the RK4-map Jacobian must match to rounding; otherwise the linearized one must match
// to a tolerance far below what the filter's process noise covers.
void expectJacobianMatchesNumeric(ProcessModel& model, double dt, bool exact = true) {
  model.setExactJacobian(exact);
  const Eigen::VectorXd x0 = typicalState(model.dim());
  const VehicleInput in = typicalInput();
  Eigen::VectorXd x = x0;
  Eigen::MatrixXd F;
  model.propagate(in, dt, x, &F);
  auto f = [&](const Eigen::VectorXd& xi) {
    Eigen::VectorXd y = xi;
    model.propagate(in, dt, y, nullptr);
    return y;
  };
  const Eigen::MatrixXd Fn = numericalJacobian(f, x0);
  EXPECT_LT((F - Fn).cwiseAbs().maxCoeff(), exact ? 1e-6 : 2e-3) << "analytic\n"
                                                                 << F << "\nnumeric\n"
                                                                 << Fn;
  // The value path with and without the Jacobian is the same computation.
  EXPECT_LT((x - f(x0)).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace

TEST(ProcessModel, KinematicJacobianMatchesNumeric) {
  expectJacobianMatchesNumeric(*makeKinematicModel(false, 0.1), 0.25);
  expectJacobianMatchesNumeric(*makeKinematicModel(true, 0.1), 0.25);
}

TEST(ProcessModel, DynamicJacobianMatchesNumeric) {
  expectJacobianMatchesNumeric(*makeDynamicModel(defaultRemusModel(), false, 0.1), 0.25);
  expectJacobianMatchesNumeric(*makeDynamicModel(defaultRemusModel(), true, 0.05), 0.2);
}

TEST(ProcessModel, LinearizedJacobianIsCloseToTheExactOne) {
  expectJacobianMatchesNumeric(*makeKinematicModel(true, 0.1), 0.25, false);
  expectJacobianMatchesNumeric(*makeDynamicModel(defaultRemusModel(), false, 0.1), 0.1, false);
  expectJacobianMatchesNumeric(*makeDynamicModel(defaultRemusModel(), true, 0.1), 0.1, false);
  // With the thrust's inflow over ground the rates depend on the yaw: the series then takes the
  // dense products instead of the ones that skip the yaw column.
  VehicleModel over_ground = defaultRemusModel();
  over_ground.geometry.thrust_inflow_over_ground = true;
  expectJacobianMatchesNumeric(*makeDynamicModel(over_ground, true, 0.1), 0.1, false);
}

// The covariance prediction relies on this (navigator_predict.cpp): the state moves with the
// position and the current only additively, so d x / d position and the current's own rows are
// exactly the identity's, for every model and both Jacobians, over several RK4 steps.
TEST(ProcessModel, JacobianIsTheIdentityInThePositionColumnsAndTheCurrentRows) {
  for (bool with_current : {false, true}) {
    for (bool exact : {false, true}) {
      std::unique_ptr<ProcessModel> models[] = {
          makeKinematicModel(with_current, 0.1),
          makeDynamicModel(defaultRemusModel(), with_current, 0.1)};
      for (auto& model : models) {
        model->setExactJacobian(exact);
        Eigen::VectorXd x = typicalState(model->dim());
        Eigen::MatrixXd F;
        model->propagate(typicalInput(), 0.35, x, &F);
        const int n = model->dim();
        EXPECT_TRUE(F.leftCols(3) == Eigen::MatrixXd::Identity(n, n).leftCols(3))
            << "current " << with_current << ", exact " << exact << "\n"
            << F.leftCols(3);
        if (with_current) {
          EXPECT_TRUE(F.bottomRows(2) == Eigen::MatrixXd::Identity(n, n).bottomRows(2));
        }
        // and the rest is not the identity: the structure is not vacuous
        EXPECT_GT((F - Eigen::MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff(), 1e-3);
      }
    }
  }
}

TEST(ProcessModel, KinematicStraightLineIsExact) {
  auto model = makeKinematicModel(true, 0.1);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(14);
  x(kYaw) = kPi / 2;  // east
  x(kVelU) = 1.0;
  x(kCurrentN) = 0.2;
  model->propagate({}, 10.0, x, nullptr);
  EXPECT_NEAR(x(kPosE), 10.0, 1e-9);
  EXPECT_NEAR(x(kPosN), 2.0, 1e-9);  // the current carries it north, over ground
  EXPECT_NEAR(x(kVelU), 1.0, 1e-12);
}

TEST(ProcessModel, YawWrapsAcrossPi) {
  auto model = makeKinematicModel(false, 0.1);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(12);
  x(kYaw) = kPi - 0.01;
  x(kRateR) = 0.1;
  model->propagate({}, 1.0, x, nullptr);
  EXPECT_NEAR(x(kYaw), -kPi + 0.09, 1e-9);
}

TEST(ProcessModel, DynamicModelReachesSteadySpeed) {
  // Neutral buoyancy, so the full 6-DOF run stays level and matches the surge-only balance.
  VehicleModel vm = defaultRemusModel();
  vm.coeffs[kBuoyancy] = vm.coeffs[kWeight];
  auto model = makeDynamicModel(vm, false, 0.1);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(12);
  x(kVelU) = 0.3;
  VehicleInput in;
  in.prop_speed = 780.0 * 2 * kPi / 60.0;
  model->propagate(in, 200.0, x, nullptr);
  EXPECT_NEAR(x(kVelU), steadySurgeSpeed(vm, in.prop_speed), 0.01);
  EXPECT_NEAR(x(kVelU), 1.3, 0.05);
  EXPECT_TRUE(x.allFinite());
}

TEST(ProcessModel, RudderTurnsToStarboard) {
  auto model = makeDynamicModel(defaultRemusModel(), false, 0.1);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(12);
  x(kVelU) = 1.3;
  VehicleInput in = typicalInput();
  in.fin = {{0.15, 0.15, 0.0, 0.0}};
  model->propagate(in, 5.0, x, nullptr);
  EXPECT_GT(x(kRateR), 0.0);
  EXPECT_GT(x(kYaw), 0.0);
}

// The analytic continuous Jacobian against central differences of the derivative, over states
// that reach every branch of the model: level cruise, a steep sideslipping turn with stalled
// fins, reverse flow over the fins (astern), a pitched dive with the propeller reversed, and no
// flow at all (the fins drop out).
TEST(ProcessModel, ContinuousJacobianMatchesNumeric) {
  VehicleModel over_ground = defaultRemusModel();
  over_ground.geometry.thrust_inflow_over_ground = true;
  std::vector<std::unique_ptr<ProcessModel>> models;
  models.push_back(makeKinematicModel(false, 0.1));
  models.push_back(makeKinematicModel(true, 0.1));
  models.push_back(makeDynamicModel(defaultRemusModel(), false, 0.1));
  models.push_back(makeDynamicModel(defaultRemusModel(), true, 0.1));
  models.push_back(makeDynamicModel(over_ground, true, 0.1));
  std::vector<std::pair<Eigen::VectorXd, VehicleInput>> cases;
  Eigen::VectorXd x = typicalState(14);
  cases.push_back({x, typicalInput()});
  x.segment<6>(kVelU) << 1.1, 0.45, -0.3, 0.2, -0.15, 0.4;
  VehicleInput stalled = typicalInput();
  stalled.fin = {{0.6, 0.6, -0.5, 0.5}};
  cases.push_back({x, stalled});
  x.segment<6>(kVelU) << -0.6, 0.1, 0.05, 0.0, 0.02, -0.03;
  cases.push_back({x, typicalInput()});
  x.segment<3>(kRoll) << -0.3, 0.6, -2.5;
  x.segment<6>(kVelU) << 0.9, -0.05, 0.2, -0.1, 0.3, 0.1;
  VehicleInput astern = typicalInput();
  astern.prop_speed = -60.0;
  cases.push_back({x, astern});
  x.segment<6>(kVelU).setZero();
  cases.push_back({x, typicalInput()});
  for (const auto& model : models) {
    for (const auto& c : cases) {
      const Eigen::VectorXd x0 = c.first.head(model->dim());
      Eigen::MatrixXd a;
      model->continuousJacobian(x0, c.second, &a);
      auto f = [&](const Eigen::VectorXd& xi) {
        Eigen::VectorXd d;
        model->derivative(xi, c.second, &d);
        return d;
      };
      const Eigen::MatrixXd an = numericalJacobian(f, x0);
      ASSERT_EQ(a.rows(), model->dim());
      EXPECT_LT((a - an).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + an.cwiseAbs().maxCoeff()))
          << "dim " << model->dim() << " state " << x0.transpose() << "\nanalytic\n"
          << a << "\nnumeric\n"
          << an;
    }
  }
}
