#include "can_nav/core/process_model.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include <ceres/jet.h>

#include "can_nav/core/geometry.h"

namespace can_nav {
namespace core {
namespace {

// Shared kinematics of eq. (7): position and attitude rates. nu is [u v w p q r].
template <typename T>
void kinematics(const T* x, const EulerTrig<T>& trig, bool with_current, T* xdot) {
  const Eigen::Matrix<T, 3, 3> r = bodyToWorld(trig);
  const Eigen::Matrix<T, 3, 3> l = bodyRatesToEulerRates(trig);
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

// d xdot / dx of the kinematics above into the position and attitude rows of a (zeroed). Both
// are linear in the velocities; their attitude partials come from a Jet of the three angles.
template <int N>
void kinematicsJacobian(const double* x, Eigen::Matrix<double, N, N>* a) {
  using J3 = ceres::Jet<double, 3>;
  const J3 roll(x[kRoll], 0), pitch(x[kPitch], 1), yaw(x[kYaw], 2);
  const EulerTrig<J3> trig(roll, pitch, yaw);
  const Eigen::Matrix<J3, 3, 3> r = bodyToWorld(trig);
  const Eigen::Matrix<J3, 3, 3> l = bodyRatesToEulerRates(trig);
  for (int i = 0; i < 3; ++i) {
    J3 pos_dot(0.0), att_dot(0.0);
    for (int j = 0; j < 3; ++j) {
      pos_dot += r(i, j) * x[kVelU + j];
      att_dot += l(i, j) * x[kRateP + j];
      (*a)(kPosN + i, kVelU + j) = r(i, j).a;
      (*a)(kRoll + i, kRateP + j) = l(i, j).a;
    }
    a->template block<1, 3>(kPosN + i, kRoll) = pos_dot.v.transpose();
    a->template block<1, 3>(kRoll + i, kRoll) = att_dot.v.transpose();
  }
  if constexpr (N == kVehicleWithCurrentDim) {
    (*a)(kPosN, kCurrentN) = 1.0;
    (*a)(kPosE, kCurrentE) = 1.0;
  }
}

// z w for the Taylor series below: z is A h on the attitude and velocity block (rows and columns
// roll pitch yaw u v w p q r), where the models leave two parts structurally zero: nothing
// depends on the yaw (column 2; unless the thrust sees the current over ground) and the Euler
// rates do not depend on u v w (rows 0-2 of columns 3-5). Skipping those terms saves a fifth of
// each product; z without that structure takes the dense product.
template <int C>
Eigen::Matrix<double, 9, C> zTimes(const Eigen::Matrix<double, 9, 9>& z, bool sparse,
                                   const Eigen::Matrix<double, 9, C>& w) {
  if (!sparse) return z.lazyProduct(w);
  // Plain loops: the compiler vectorizes them, where Eigen's products of the fixed 9-row
  // matrices cost over twice the time (perf; docs/can_nav_realtime.md).
  Eigen::Matrix<double, 9, C> t;
  const double* zd = z.data();
  for (int j = 0; j < C; ++j) {
    const double* wj = w.data() + 9 * j;
    double col[9];
    for (int i = 0; i < 9; ++i) col[i] = zd[i] * wj[0] + zd[9 + i] * wj[1];
    for (int k = 6; k < 9; ++k)
      for (int i = 0; i < 9; ++i) col[i] += zd[9 * k + i] * wj[k];
    for (int k = 3; k < 6; ++k)
      for (int i = 3; i < 9; ++i) col[i] += zd[9 * k + i] * wj[k];
    for (int i = 0; i < 9; ++i) t(i, j) = col[i];
  }
  return t;
}

// RK4 over the models below. Derived provides a StepInput made from the VehicleInput once per
// prediction (what stays fixed while the input is held), template <T> void eval(const T*,
// const StepInput&, T*), and void jacobian(const double*, const StepInput&, Matrix<N, N>*), the
// continuous d xdot / dx.
// How far (as a fraction of max_step) a prediction may exceed max_step and still be one step.
constexpr double kStepSlack = 1e-4;

template <typename Derived, int N>
class Rk4Model : public ProcessModel {
 public:
  explicit Rk4Model(double max_step) : max_step_(max_step > 0.0 ? max_step : 0.1) {}
  int dim() const override { return N; }
  double maxStep() const override { return max_step_; }

  void derivative(const Eigen::VectorXd& x, const VehicleInput& in,
                  Eigen::VectorXd* xdot) const override {
    xdot->resize(N);
    derived().eval(x.data(), derived().stepInput(in), xdot->data());
  }

  void continuousJacobian(const Eigen::VectorXd& x, const VehicleInput& in,
                          Eigen::MatrixXd* a) const override {
    Eigen::Matrix<double, N, N> af;
    derived().jacobian(x.data(), derived().stepInput(in), &af);
    *a = af;
  }

  void propagate(const VehicleInput& vin, double dt, Eigen::Ref<Eigen::VectorXd> x,
                 Eigen::MatrixXd* jacobian) const override {
    if (!(dt > 0.0)) {
      if (jacobian) jacobian->setIdentity(N, N);
      return;
    }
    // Stamps near 1.5e9 s (UTC) are good to 2.4e-7 s, so a 0.1 s actuator period arrives as
    // 0.1 s +- 2.4e-7: that is one step of max_step, not two of half (which cost a third more
    // model evaluations on 10 Hz data). A step may exceed max_step by 1e-4 of itself.
    const int steps = std::max(1, static_cast<int>(std::ceil(dt / max_step_ - kStepSlack)));
    const double h = dt / steps;
    const auto in = derived().stepInput(vin);
    if (jacobian && exact_jacobian_) {
      using J = ceres::Jet<double, N>;
      J xj[N];
      for (int i = 0; i < N; ++i) xj[i] = J(x[i], i);
      for (int s = 0; s < steps; ++s) rk4Step(xj, in, h, nullptr);
      jacobian->resize(N, N);
      for (int i = 0; i < N; ++i) {
        x[i] = xj[i].a;
        jacobian->row(i) = xj[i].v.transpose();
      }
    } else {
      Eigen::Matrix<double, N, N> F, f_step;
      double xd[N];
      for (int i = 0; i < N; ++i) xd[i] = x[i];
      for (int s = 0; s < steps; ++s) {
        rk4Step(xd, in, h, jacobian ? &f_step : nullptr);
        if (jacobian) F = s == 0 ? f_step : Eigen::Matrix<double, N, N>(f_step * F);
      }
      for (int i = 0; i < N; ++i) x[i] = xd[i];
      if (jacobian) *jacobian = F;
    }
    x[kRoll] = wrapAngle(x[kRoll]);
    x[kYaw] = wrapAngle(x[kYaw]);
  }

  void setExactJacobian(bool exact) override { exact_jacobian_ = exact; }

 private:
  const Derived& derived() const { return *static_cast<const Derived*>(this); }

  // One RK4 step of x; with f_step (doubles only), also the step's Jacobian: RK4 applied to the
  // linearization at the step's first midpoint, F = sum (A h)^k / k!, k <= 4. One Jacobian
  // instead of four model derivatives; linearizing at the midpoint keeps the difference to the
  // exact RK4 Jacobian at third order in h.
  template <typename T, typename StepInput>
  void rk4Step(T* x, const StepInput& in, double h, Eigen::Matrix<double, N, N>* f_step) const {
    const Derived& d = derived();
    T k1[N], k2[N], k3[N], k4[N], tmp[N];
    d.eval(x, in, k1);
    for (int i = 0; i < N; ++i) tmp[i] = x[i] + k1[i] * (0.5 * h);
    if constexpr (std::is_same<T, double>::value) {
      if (f_step) *f_step = taylorJacobian(tmp, in, h);
    }
    d.eval(tmp, in, k2);
    for (int i = 0; i < N; ++i) tmp[i] = x[i] + k2[i] * (0.5 * h);
    d.eval(tmp, in, k3);
    for (int i = 0; i < N; ++i) tmp[i] = x[i] + k3[i] * h;
    d.eval(tmp, in, k4);
    for (int i = 0; i < N; ++i)
      x[i] = x[i] + (k1[i] + k2[i] * 2.0 + k3[i] * 2.0 + k4[i]) * (h / 6.0);
  }

  template <typename StepInput>
  Eigen::Matrix<double, N, N> taylorJacobian(const double* x, const StepInput& in, double h) const {
    // F = I + Ah + (Ah)^2/2 + (Ah)^3/6 + (Ah)^4/24 = I + Ah W, W = I + Ah/2 (I + Ah/3 (I + Ah/4)).
    // Nothing depends on the position and the current does not move, so with the state split
    // as [p z c] (position; attitude and velocities, 9; current, 2 or none):
    //   A = [0 A_pz A_pc; 0 A_zz A_zc; 0 0 0],
    // and the series needs Horner on the 9 x 9 block Z = A_zz h alone (three 9 x 9 products
    // instead of four 14 x 14 ones):
    //   W_zz = I + Z/2 (I + Z/3 (I + Z/4)),   W_zc = the same recursion on A_zc h,
    //   F = [I, P W_zz, P W_zc + A_pc h; 0, I + Z W_zz, Z W_zc + A_zc h; 0, 0, I].
    constexpr int Z = 9, C = N - kVehicleDim;
    using MatZ = Eigen::Matrix<double, Z, Z>;
    Eigen::Matrix<double, N, N> a;
    derived().jacobian(x, in, &a);
    a *= h;
    const MatZ z = a.template block<Z, Z>(3, 3);
    const Eigen::Matrix<double, 3, Z> p = a.template block<3, Z>(0, 3);
    const MatZ eye = MatZ::Identity();
    const bool sparse = z.col(2).isZero(0.0) && z.template block<3, 3>(0, 3).isZero(0.0);
    MatZ w = eye + z * 0.25;
    MatZ t = zTimes<Z>(z, sparse, w);
    w = eye + t * (1.0 / 3.0);
    t = zTimes<Z>(z, sparse, w);
    w = eye + t * 0.5;
    Eigen::Matrix<double, N, N> f = Eigen::Matrix<double, N, N>::Identity();
    f.template block<3, Z>(0, 3) = p.lazyProduct(w);
    f.template block<Z, Z>(3, 3) = eye + zTimes<Z>(z, sparse, w);
    if constexpr (C > 0) {
      // W_zc: W_zc <- (Z W_zc + A_zc h) / k for k = 4, 3, 2 from W_zc = 0, i.e. the recursion
      // the block column follows under Horner's steps.
      const Eigen::Matrix<double, Z, C> zc = a.template block<Z, C>(3, kVehicleDim);
      Eigen::Matrix<double, Z, C> wc = zc * 0.25;
      Eigen::Matrix<double, Z, C> tc = zTimes<C>(z, sparse, wc) + zc;
      wc = tc * (1.0 / 3.0);
      tc = zTimes<C>(z, sparse, wc) + zc;
      wc = tc * 0.5;
      f.template block<3, C>(0, kVehicleDim) =
          p.lazyProduct(wc) + a.template block<3, C>(0, kVehicleDim);
      f.template block<Z, C>(3, kVehicleDim) = zTimes<C>(z, sparse, wc) + zc;
    }
    return f;
  }

  double max_step_;
  bool exact_jacobian_ = false;
};

template <int N>
class KinematicModel : public Rk4Model<KinematicModel<N>, N> {
 public:
  explicit KinematicModel(double max_step) : Rk4Model<KinematicModel<N>, N>(max_step) {}
  struct StepInput {};
  StepInput stepInput(const VehicleInput&) const { return {}; }
  template <typename T>
  void eval(const T* x, const StepInput&, T* xdot) const {
    kinematics(x, EulerTrig<T>(x[kRoll], x[kPitch], x[kYaw]), N == kVehicleWithCurrentDim, xdot);
    for (int i = kVelU; i <= kRateR; ++i) xdot[i] = T(0);  // constant velocity, eq. (14)
  }
  void jacobian(const double* x, const StepInput&, Eigen::Matrix<double, N, N>* a) const {
    a->setZero();
    kinematicsJacobian(x, a);
  }
};

template <int N>
class DynamicModel : public Rk4Model<DynamicModel<N>, N> {
 public:
  DynamicModel(const VehicleModel& model, double max_step)
      : Rk4Model<DynamicModel<N>, N>(max_step), model_(model) {}
  struct StepInput {
    VehicleInput in;
    FinAxes axes;
  };
  StepInput stepInput(const VehicleInput& in) const { return {in, FinAxes(model_.geometry, in)}; }
  template <typename T>
  void eval(const T* x, const StepInput& s, T* xdot) const {
    const EulerTrig<T> trig(x[kRoll], x[kPitch], x[kYaw]);
    kinematics(x, trig, N == kVehicleWithCurrentDim, xdot);
    bodyAcceleration(model_.geometry, model_.coeffs.data(), x + kRoll, x + kVelU, s.in,
                     xdot + kVelU, N == kVehicleWithCurrentDim ? x + kCurrentN : nullptr, &s.axes,
                     &trig);
  }
  void jacobian(const double* x, const StepInput& s, Eigen::Matrix<double, N, N>* a) const {
    a->setZero();
    kinematicsJacobian(x, a);
    BodyAccelerationJacobian j;
    bodyAccelerationJacobian(model_.geometry, model_.coeffs.data(), x + kRoll, x + kVelU, s.in,
                             N == kVehicleWithCurrentDim ? x + kCurrentN : nullptr, s.axes, &j);
    a->template block<6, 3>(kVelU, kRoll) = j.att;
    a->template block<6, 6>(kVelU, kVelU) = j.nu;
    if constexpr (N == kVehicleWithCurrentDim)
      a->template block<6, 2>(kVelU, kCurrentN) = j.current;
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
