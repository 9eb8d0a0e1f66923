#include <gtest/gtest.h>

#include "can_nav/core/vehicle_model.h"

using namespace can_nav::core;

namespace {

VehicleModel bareModel() {
  // All forces off except what a test switches on.
  VehicleModel m = defaultRemusModel();
  for (auto& c : m.coeffs) c = 0.0;
  for (int i = 0; i < 6; ++i) m.coeffs[kInertia + i] = 10.0 + i;
  m.coeffs[kWeight] = 300.0;
  m.coeffs[kBuoyancy] = 300.0;
  return m;
}

Eigen::Matrix<double, 6, 1> accel(const VehicleModel& m, const Eigen::Vector3d& att,
                                  const Eigen::Matrix<double, 6, 1>& nu, const VehicleInput& in) {
  Eigen::Matrix<double, 6, 1> out;
  bodyAcceleration(m.geometry, m.coeffs.data(), att.data(), nu.data(), in, out.data());
  return out;
}

}  // namespace

TEST(VehicleModel, DefaultModelIsValid) {
  EXPECT_EQ(defaultRemusModel().validate(), "");
}

TEST(VehicleModel, RestoringMomentAtKnownPitch) {
  // CG 2 cm below CB, W = B: at pitch theta the righting moment is -W z_g sin(theta) (nose-down
  // for nose-up pitch) and no net force.
  VehicleModel m = bareModel();
  m.coeffs[kCg + 2] = 0.02;
  const double theta = 0.3;
  const auto a = accel(m, Eigen::Vector3d(0, theta, 0), Eigen::Matrix<double, 6, 1>::Zero(), {});
  const double expected_moment = -300.0 * 0.02 * std::sin(theta);
  EXPECT_NEAR(a(4) * m.coeffs[kInertia + 4], expected_moment, 1e-9);
  EXPECT_NEAR(a.head<3>().norm(), 0.0, 1e-9);
  // Same for roll: righting moment -W z_g sin(phi) cos(theta).
  const auto b = accel(m, Eigen::Vector3d(0.2, 0, 0), Eigen::Matrix<double, 6, 1>::Zero(), {});
  EXPECT_NEAR(b(3) * m.coeffs[kInertia + 3], -300.0 * 0.02 * std::sin(0.2), 1e-9);
}

TEST(VehicleModel, NetBuoyancyPushesUpWhenLevel) {
  VehicleModel m = bareModel();
  m.coeffs[kBuoyancy] = 305.0;  // 5 N light
  const auto a = accel(m, Eigen::Vector3d::Zero(), Eigen::Matrix<double, 6, 1>::Zero(), {});
  EXPECT_NEAR(a(2) * m.coeffs[kInertia + 2], -5.0, 1e-9);  // z down: negative = up
}

TEST(VehicleModel, QuadraticAndLinearDragOpposeMotion) {
  VehicleModel m = bareModel();
  m.coeffs[kQuadDrag] = 2.0;
  m.coeffs[kLinDrag] = 1.5;
  Eigen::Matrix<double, 6, 1> nu = Eigen::Matrix<double, 6, 1>::Zero();
  nu(0) = 1.3;
  const auto a = accel(m, Eigen::Vector3d::Zero(), nu, {});
  EXPECT_NEAR(a(0) * m.coeffs[kInertia], -(2.0 * 1.3 * 1.3 + 1.5 * 1.3), 1e-9);
  nu(0) = -1.3;
  EXPECT_NEAR(accel(m, Eigen::Vector3d::Zero(), nu, {})(0) * m.coeffs[kInertia],
              2.0 * 1.3 * 1.3 + 1.5 * 1.3, 1e-9);
}

TEST(VehicleModel, PropellerThrustIsBetaOmegaSquared) {
  VehicleModel m = bareModel();
  m.coeffs[kThrust] = 5e-4;
  VehicleInput in;
  in.prop_speed = 80.0;
  const auto a = accel(m, Eigen::Vector3d::Zero(), Eigen::Matrix<double, 6, 1>::Zero(), in);
  EXPECT_NEAR(a(0) * m.coeffs[kInertia], 5e-4 * 80.0 * 80.0, 1e-12);
  EXPECT_NEAR(a.tail<5>().norm(), 0.0, 1e-12);
}

TEST(VehicleModel, MunkMomentFromCoriolisBlocks) {
  // With diagonal M the Coriolis term of eq. (20) gives the destabilizing Munk pitch moment
  // (m_33 - m_11) u w = (X_udot - Z_wdot) u w, +34.6 u w for REMUS (Prestero's M_uwa).
  VehicleModel m = bareModel();
  Eigen::Matrix<double, 6, 1> nu = Eigen::Matrix<double, 6, 1>::Zero();
  nu(0) = 1.2;
  nu(2) = 0.1;
  const auto a = accel(m, Eigen::Vector3d::Zero(), nu, {});
  const double expected = (m.coeffs[kInertia + 2] - m.coeffs[kInertia]) * 1.2 * 0.1;
  EXPECT_NEAR(a(4) * m.coeffs[kInertia + 4], expected, 1e-9);
}

TEST(VehicleModel, FinSignConventions) {
  // FORMAT.md: +rudder turns to starboard (r > 0), +elevator pitches the nose down (q < 0).
  VehicleModel m = defaultRemusModel();
  Eigen::Matrix<double, 6, 1> nu = Eigen::Matrix<double, 6, 1>::Zero();
  nu(0) = 1.3;
  VehicleInput straight;
  const auto a0 = accel(m, Eigen::Vector3d::Zero(), nu, straight);
  VehicleInput rudder;
  rudder.fin = {{0.1, 0.1, 0.0, 0.0}};
  const auto ar = accel(m, Eigen::Vector3d::Zero(), nu, rudder);
  EXPECT_GT(ar(5) - a0(5), 0.0);
  EXPECT_LT(ar(1) - a0(1), 0.0);          // the tail is pushed to port
  EXPECT_NEAR(ar(3) - a0(3), 0.0, 1e-9);  // top and bottom cancel in roll
  VehicleInput elevator;
  elevator.fin = {{0.0, 0.0, 0.1, 0.1}};
  const auto ae = accel(m, Eigen::Vector3d::Zero(), nu, elevator);
  EXPECT_LT(ae(4) - a0(4), 0.0);
  EXPECT_LT(ae(2) - a0(2), 0.0);  // the tail is pushed up
}

TEST(VehicleModel, FinLiftMatchesHandComputation) {
  // One starboard fin at small deflection: lift = 1/2 rho A C_La alpha u^2 with alpha = -delta
  // measured from the chord, normal to the flow; drag = 1/2 rho A C_D0 u^2 along -x.
  VehicleModel m = bareModel();
  m.geometry.fins = {{"starboard", Eigen::Vector3d(-0.8, 0.135, 0.0), 0.0, -1.0}};
  m.geometry.fin_stall_angle = 10.0;  // effectively linear here
  m.coeffs[kFinLiftSlope] = 3.0;
  m.coeffs[kFinDrag0] = 0.02;
  Eigen::Matrix<double, 6, 1> nu = Eigen::Matrix<double, 6, 1>::Zero();
  nu(0) = 1.5;
  VehicleInput in;
  in.fin[0] = 0.05;
  const auto a = accel(m, Eigen::Vector3d::Zero(), nu, in);
  const double q = 0.5 * m.geometry.rho * m.geometry.fin_area * 1.5 * 1.5;
  const double alpha_eff = 10.0 * std::tanh(0.05 / 10.0);
  const double lift = q * 3.0 * alpha_eff;
  const double drag = q * (0.02);
  // Flow along x: lift is along -z for this fin (upward), drag along -x.
  EXPECT_NEAR(a(2) * m.coeffs[kInertia + 2], -lift, 1e-9);
  EXPECT_NEAR(a(0) * m.coeffs[kInertia], -drag, 1e-9);
  // Moment p x f about the origin: pitch moment = z f_x - x f_z.
  EXPECT_NEAR(a(4) * m.coeffs[kInertia + 4], 0.0 * (-drag) - (-0.8) * (-lift), 1e-9);
}

TEST(VehicleModel, SteadySurgeSpeedBalancesThrustAndDrag) {
  VehicleModel m = bareModel();
  m.geometry.fins.clear();
  m.coeffs[kQuadDrag] = 2.0;
  m.coeffs[kThrust] = 5e-4;
  const double w = 80.0;
  EXPECT_NEAR(steadySurgeSpeed(m, w), std::sqrt(5e-4 / 2.0) * w, 1e-6);
  EXPECT_NEAR(steadySurgeSpeed(m, 0.0), 0.0, 1e-12);
}

TEST(VehicleModel, ValidateRejectsBadModels) {
  VehicleModel m = defaultRemusModel();
  m.coeffs[kInertia] = 0.0;
  EXPECT_NE(m.validate(), "");
  m = defaultRemusModel();
  m.coeffs[kQuadDrag + 1] = std::nan("");
  EXPECT_NE(m.validate(), "");
}

TEST(VehicleModel, ThrustInflowOverGroundUsesTheCurrent) {
  // Heading east, current 0.2 m/s east: the inflow over ground is u + 0.2.
  VehicleModel m = bareModel();
  m.geometry.fins.clear();
  m.coeffs[kThrust] = 5e-4;
  m.coeffs[kThrustAdvance] = 0.15;
  VehicleInput in;
  in.prop_speed = 80.0;
  Eigen::Matrix<double, 6, 1> nu = Eigen::Matrix<double, 6, 1>::Zero();
  nu(0) = 1.0;
  const Eigen::Vector3d att(0.0, 0.0, kPi / 2);
  const double current[2] = {0.0, 0.2};
  Eigen::Matrix<double, 6, 1> a;
  bodyAcceleration(m.geometry, m.coeffs.data(), att.data(), nu.data(), in, a.data(), current);
  EXPECT_NEAR(a(0) * m.coeffs[kInertia], 5e-4 * 6400.0 - 0.15 * 80.0 * 1.0, 1e-9);  // water
  m.geometry.thrust_inflow_over_ground = true;
  bodyAcceleration(m.geometry, m.coeffs.data(), att.data(), nu.data(), in, a.data(), current);
  EXPECT_NEAR(a(0) * m.coeffs[kInertia], 5e-4 * 6400.0 - 0.15 * 80.0 * 1.2, 1e-9);  // ground
}
