#pragma once

/// @file
/// Vehicle process models behind one interface: the constant-velocity kinematic model of
/// eq. (7)-(14) (CAN-KIN) and the second-order dynamic model of eq. (15)-(36) (CAN-DYN).
///
/// The vehicle block of the state is [n e d roll pitch yaw u v w p q r] (m, rad, m/s, rad/s;
/// position NED, velocity body FRD), optionally followed by a 2-D water current [c_n c_e] (m/s,
/// NED). With the current, nu is the velocity relative to the water and position integrates
/// R(phi) nu + current, i.e. velocity over ground.
///
/// Both models are discretized with fixed-step RK4. The Jacobian of the discrete step is by
/// default RK4 applied to the model linearized at each step's midpoint, with the continuous
/// Jacobian written out analytically (fast); optionally the exact derivative of the RK4 map
/// through Ceres Jets. Tests compare both with numerical differences.

#include <memory>

#include <Eigen/Core>

#include "can_nav/core/vehicle_model.h"

namespace can_nav {
namespace core {

/// Indices of the vehicle block.
enum VehicleIndex : int {
  kPosN = 0,
  kPosE,
  kPosD,
  kRoll,
  kPitch,
  kYaw,
  kVelU,
  kVelV,
  kVelW,
  kRateP,
  kRateQ,
  kRateR,
  kVehicleDim,  // 12
  kCurrentN = kVehicleDim,
  kCurrentE,
  kVehicleWithCurrentDim  // 14
};

/// A discrete-time vehicle process model.
class ProcessModel {
 public:
  virtual ~ProcessModel() = default;
  /// 12 without current, 14 with it.
  virtual int dim() const = 0;
  /// Propagates the vehicle block over dt (s) with the inputs held constant, in RK4 steps of at
  /// most maxStep() (a step may exceed it by 1e-4 of itself: time stamps near 1.5e9 s carry
  /// 2.4e-7 s of rounding). Roll and yaw come back wrapped to (-pi, pi].
  /// @param x vehicle block, size dim(), updated in place.
  /// @param jacobian if not null, set to d x(t+dt) / d x(t), dim() x dim(). Nothing in the
  ///        models depends on the position and the current is constant over a step, so its
  ///        position columns and current rows are the identity's; the filter's covariance
  ///        prediction uses that (and checks it, falling back to the general product).
  virtual void propagate(const VehicleInput& in, double dt, Eigen::Ref<Eigen::VectorXd> x,
                         Eigen::MatrixXd* jacobian) const = 0;
  /// Continuous-time derivative, for tests and tools. @param xdot size dim().
  virtual void derivative(const Eigen::VectorXd& x, const VehicleInput& in,
                          Eigen::VectorXd* xdot) const = 0;
  /// Continuous-time Jacobian d xdot / dx (analytic), for the filter's step and for tests.
  /// @param a set to dim() x dim().
  virtual void continuousJacobian(const Eigen::VectorXd& x, const VehicleInput& in,
                                  Eigen::MatrixXd* a) const = 0;
  virtual double maxStep() const = 0;
  /// Exact: the Jacobian of the RK4 map itself (four Jet evaluations per step). Default,
  /// false: RK4 of the linearization at each step's start, one Jet evaluation per step.
  virtual void setExactJacobian(bool exact) = 0;
};

/// Builds the kinematic model, eq. (14). @param max_step internal RK4 step (s).
std::unique_ptr<ProcessModel> makeKinematicModel(bool with_current, double max_step);

/// Builds the dynamic model, eq. (16). @param max_step internal RK4 step (s).
std::unique_ptr<ProcessModel> makeDynamicModel(const VehicleModel& model, bool with_current,
                                               double max_step);

}  // namespace core
}  // namespace can_nav
