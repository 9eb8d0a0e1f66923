#include "can_nav/core/process_model.h"

#include <algorithm>
#include <cmath>

#include <ceres/jet.h>

#include "can_nav/core/geometry.h"

namespace can_nav {
namespace core {
namespace {

// Shared kinematics of eq. (7): position and attitude rates. nu is [u v w p q r].
template <typename T>
void kinematics(const T* x, bool with_current, T* xdot) {
  const Eigen::Matrix<T, 3, 3> r = bodyToWorld(x[kRoll], x[kPitch], x[kYaw]);
  const Eigen::Matrix<T, 3, 3> l = bodyRatesToEulerRates(x[kRoll], x[kPitch]);
  const Eigen::Matrix<T, 3, 1> v(x[kVelU], x[kVelV], x[kVelW]);
  const Eigen::Matrix<T, 3, 1> w(x[kRateP], x[kRateQ], x[kRateR]);
  Eigen::Matrix<T, 3, 1> pos_dot = r * v;
  if (with_current) {
    pos_dot(0) += x[kCurrentN];
    pos_dot(1) += x[kCurrentE];
    xdot[kCurrentN] = T(0);
    xdot[kCurrentE] = T(0);
  }
  const Eigen::Matrix<T, 3, 1> att_dot = l * w;
  for (int i = 0; i < 3; ++i) {
    xdot[kPosN + i] = pos_dot(i);
    xdot[kRoll + i] = att_dot(i);
  }
}

// RK4 over the models below. Derived provides template <T> void eval(const T*, in, T*).
template <typename Derived, int N>
class Rk4Model : public ProcessModel {
 public:
  explicit Rk4Model(double max_step) : max_step_(max_step > 0.0 ? max_step : 0.1) {}
  int dim() const override { return N; }
  double maxStep() const override { return max_step_; }

  void derivative(const Eigen::VectorXd& x, const VehicleInput& in,
                  Eigen::VectorXd* xdot) const override {
    xdot->resize(N);
    static_cast<const Derived*>(this)->eval(x.data(), in, xdot->data());
  }

  void propagate(const VehicleInput& in, double dt, Eigen::Ref<Eigen::VectorXd> x,
                 Eigen::MatrixXd* jacobian) const override {
    if (!(dt > 0.0)) {
      if (jacobian) jacobian->setIdentity(N, N);
      return;
    }
    const int steps = std::max(1, static_cast<int>(std::ceil(dt / max_step_ - 1e-9)));
    const double h = dt / steps;
    if (jacobian && exact_jacobian_) {
      using J = ceres::Jet<double, N>;
      J xj[N];
      for (int i = 0; i < N; ++i) xj[i] = J(x[i], i);
      for (int s = 0; s < steps; ++s) rk4Step(xj, in, h);
      jacobian->resize(N, N);
      for (int i = 0; i < N; ++i) {
        x[i] = xj[i].a;
        jacobian->row(i) = xj[i].v.transpose();
      }
    } else {
      Eigen::Matrix<double, N, N> F = Eigen::Matrix<double, N, N>::Identity();
      double xd[N];
      for (int i = 0; i < N; ++i) xd[i] = x[i];
      for (int s = 0; s < steps; ++s) {
        // RK4 applied to the linearization at the step's midpoint: F = sum (A h)^k / k!,
        // k <= 4. One Jet evaluation instead of four; linearizing at the midpoint keeps the
        // difference to the exact RK4 Jacobian at third order in h.
        if (jacobian) {
          double k1[N], xm[N];
          static_cast<const Derived*>(this)->eval(xd, in, k1);
          for (int i = 0; i < N; ++i) xm[i] = xd[i] + 0.5 * h * k1[i];
          F = s == 0 ? taylorJacobian(xm, in, h) : taylorJacobian(xm, in, h) * F;
        }
        rk4Step(xd, in, h);
      }
      for (int i = 0; i < N; ++i) x[i] = xd[i];
      if (jacobian) *jacobian = F;
    }
    x[kRoll] = wrapAngle(x[kRoll]);
    x[kYaw] = wrapAngle(x[kYaw]);
  }

  void setExactJacobian(bool exact) override { exact_jacobian_ = exact; }

 private:
  template <typename T>
  void rk4Step(T* x, const VehicleInput& in, double h) const {
    const Derived& d = *static_cast<const Derived*>(this);
    T k1[N], k2[N], k3[N], k4[N], tmp[N];
    d.eval(x, in, k1);
    for (int i = 0; i < N; ++i) tmp[i] = x[i] + k1[i] * (0.5 * h);
    d.eval(tmp, in, k2);
    for (int i = 0; i < N; ++i) tmp[i] = x[i] + k2[i] * (0.5 * h);
    d.eval(tmp, in, k3);
    for (int i = 0; i < N; ++i) tmp[i] = x[i] + k3[i] * h;
    d.eval(tmp, in, k4);
    for (int i = 0; i < N; ++i)
      x[i] = x[i] + (k1[i] + k2[i] * 2.0 + k3[i] * 2.0 + k4[i]) * (h / 6.0);
  }

  Eigen::Matrix<double, N, N> taylorJacobian(const double* x, const VehicleInput& in,
                                             double h) const {
    using J = ceres::Jet<double, N>;
    J xj[N], dj[N];
    for (int i = 0; i < N; ++i) xj[i] = J(x[i], i);
    static_cast<const Derived*>(this)->eval(xj, in, dj);
    Eigen::Matrix<double, N, N> ah;
    for (int i = 0; i < N; ++i) ah.row(i) = dj[i].v.transpose() * h;
    // Horner form of I + Ah + (Ah)^2/2 + (Ah)^3/6 + (Ah)^4/24: three products.
    const Eigen::Matrix<double, N, N> eye = Eigen::Matrix<double, N, N>::Identity();
    Eigen::Matrix<double, N, N> f = eye + ah * 0.25;
    f = eye + (ah * f) * (1.0 / 3.0);
    f = eye + (ah * f) * 0.5;
    f = eye + ah * f;
    return f;
  }

  double max_step_;
  bool exact_jacobian_ = false;
};

template <int N>
class KinematicModel : public Rk4Model<KinematicModel<N>, N> {
 public:
  explicit KinematicModel(double max_step) : Rk4Model<KinematicModel<N>, N>(max_step) {}
  template <typename T>
  void eval(const T* x, const VehicleInput&, T* xdot) const {
    kinematics(x, N == kVehicleWithCurrentDim, xdot);
    for (int i = kVelU; i <= kRateR; ++i) xdot[i] = T(0);  // constant velocity, eq. (14)
  }
};

template <int N>
class DynamicModel : public Rk4Model<DynamicModel<N>, N> {
 public:
  DynamicModel(const VehicleModel& model, double max_step)
      : Rk4Model<DynamicModel<N>, N>(max_step), model_(model) {}
  template <typename T>
  void eval(const T* x, const VehicleInput& in, T* xdot) const {
    kinematics(x, N == kVehicleWithCurrentDim, xdot);
    bodyAcceleration(model_.geometry, model_.coeffs.data(), x + kRoll, x + kVelU, in, xdot + kVelU,
                     N == kVehicleWithCurrentDim ? x + kCurrentN : nullptr);
  }

 private:
  VehicleModel model_;
};

}  // namespace

std::unique_ptr<ProcessModel> makeKinematicModel(bool with_current, double max_step) {
  if (with_current) return std::make_unique<KinematicModel<kVehicleWithCurrentDim>>(max_step);
  return std::make_unique<KinematicModel<kVehicleDim>>(max_step);
}

std::unique_ptr<ProcessModel> makeDynamicModel(const VehicleModel& model, bool with_current,
                                               double max_step) {
  if (with_current) return std::make_unique<DynamicModel<kVehicleWithCurrentDim>>(model, max_step);
  return std::make_unique<DynamicModel<kVehicleDim>>(model, max_step);
}

}  // namespace core
}  // namespace can_nav
