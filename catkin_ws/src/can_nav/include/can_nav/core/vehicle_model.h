#pragma once

/// @file
/// The second-order vehicle dynamics of CAN-DYN, eq. (15)-(36) of Harris & Whitcomb (2021):
///   M nu_dot + C(nu) nu + D(nu) nu + g(eta) = tau(nu, xi)
/// Sign convention: everything except tau is on the left-hand side, so the drag coefficients are
/// non-negative and D(nu) nu opposes motion (the paper's "negative definite" D is the other
/// convention). nu is the body-frame (FRD) velocity relative to the water. The body origin is the
/// reference point for CG, CB and fin positions (m, FRD).
///
/// The identifiable numbers live in one flat coefficient array so that the Ceres identification
/// tool can differentiate through the same code the filter runs.

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "can_nav/core/geometry.h"

namespace can_nav {
namespace core {

/// Indices into the flat coefficient array. Units in brackets.
enum Coeff : int {
  kInertia = 0,         ///< 6: diag(M) total rigid+added [kg, kg, kg, kg m^2, kg m^2, kg m^2]
  kQuadDrag = 6,        ///< 6: quadratic drag d_ii >= 0 [kg/m (lin), kg m^2/rad^2 (ang)]
  kLinDrag = 12,        ///< 6: linear drag >= 0 [kg/s (lin), kg m^2/(s rad) (ang)]
  kFinLiftSlope = 18,   ///< fin C_L per rad of angle of attack [1/rad]
  kFinDrag0 = 19,       ///< fin C_D at zero angle of attack [-]
  kFinDragAlpha2 = 20,  ///< fin C_D growth, C_D = C_D0 + k alpha^2 [1/rad^2]
  kThrust = 21,         ///< beta: thrust = beta w|w| [N/(rad/s)^2]
  kThrustAdvance = 22,  ///< thrust loss with surge: - k u |w| [N/((rad/s)(m/s))]; 0 = paper
  kWeight = 23,         ///< W = m g [N]
  kBuoyancy = 24,       ///< B = rho g V [N]
  kCg = 25,             ///< 3: centre of gravity, body FRD [m]
  kCb = 28,             ///< 3: centre of buoyancy, body FRD [m]
  kNumCoeffs = 31
};

/// Human-readable names of the coefficients, in array order (YAML keys and reports).
const std::array<std::string, kNumCoeffs>& coeffNames();

/// One control fin. Its span axis is s = (0, cos(roll_position), sin(roll_position)) in FRD
/// (0 = starboard, +pi/2 = bottom, pi = port, -pi/2 = top). A positive deflection rotates the
/// leading edge toward sign * k0, k0 = (0, -sin, cos)(roll_position), which pushes the fin toward
/// sign * k0. `sign` maps the vehicle's command convention onto this.
struct FinGeometry {
  std::string name;
  Eigen::Vector3d position_b = Eigen::Vector3d::Zero();  ///< centre of pressure, FRD (m)
  double roll_position = 0.0;                            ///< (rad)
  double sign = 1.0;                                     ///< +1 or -1
};

/// Fixed geometry and constants of the model (not identified).
struct ModelGeometry {
  double rho = 1025.0;            ///< water density (kg/m^3)
  double fin_area = 0.00665;      ///< planform area of one fin (m^2)
  double fin_stall_angle = 0.35;  ///< smooth saturation of the angle of attack (rad)
  /// The propeller's advance speed in the thrust-loss term: false (physics) the surge through
  /// the water; true the surge over ground. Some simulators compute the inflow over ground; in
  /// a current that makes the speed through the water depend on the heading.
  bool thrust_inflow_over_ground = false;
  std::vector<FinGeometry> fins;  ///< in the order of VehicleInput::fin
};

/// Complete vehicle model: geometry plus coefficients (double precision).
struct VehicleModel {
  ModelGeometry geometry;
  std::array<double, kNumCoeffs> coeffs{};
  /// Empty when the model is physically usable; otherwise why not.
  std::string validate() const;
};

/// Control inputs held constant over a prediction step.
struct VehicleInput {
  static constexpr int kMaxFins = 4;
  std::array<double, kMaxFins> fin{{0.0, 0.0, 0.0, 0.0}};  ///< commanded deflection (rad)
  double prop_speed = 0.0;                                 ///< propeller speed (rad/s)
};

/// A fin's chord and normal axes (unit, body FRD) at a deflection (rad). The chord rotates
/// toward sign * k0 with a positive deflection (see FinGeometry).
inline void finAxes(const FinGeometry& fin, double deflection, Eigen::Vector3d* chord,
                    Eigen::Vector3d* normal) {
  const double cphi = std::cos(fin.roll_position), sphi = std::sin(fin.roll_position);
  const Eigen::Vector3d k(0.0, -fin.sign * sphi, fin.sign * cphi);
  const double cd = std::cos(deflection), sd = std::sin(deflection);
  *chord = Eigen::Vector3d::UnitX() * cd + k * sd;
  *normal = Eigen::Vector3d::UnitX() * (-sd) + k * cd;
}

/// Every fin's axes for one input, in VehicleInput::fin order. They stay fixed while an input
/// is held, so a prediction computes them once instead of in each of its model evaluations.
struct FinAxes {
  std::array<Eigen::Vector3d, VehicleInput::kMaxFins> chord, normal;
  FinAxes(const ModelGeometry& geo, const VehicleInput& in) {
    const size_t n = std::min<size_t>(geo.fins.size(), VehicleInput::kMaxFins);
    for (size_t i = 0; i < n; ++i) finAxes(geo.fins[i], in.fin[i], &chord[i], &normal[i]);
  }
};

/// Below this squared flow speed (m^2/s^2) a fin makes no force: keeps atan2 differentiable.
constexpr double kMinFinFlow2 = 1e-8;

/// Lift and drag of one fin, eq. (30)-(33), as components along its chord and its normal (N),
/// from the flow through the water along the chord (vx) and the normal (vz) (m/s). The flow
/// must be above kMinFinFlow2. Shared by the model and its analytic Jacobian.
template <typename T, typename C>
void finForce(const T& vx, const T& vz, const C* c, double half_rho_a, double stall, T* a_chord,
              T* a_normal) {
  using std::atan2;
  using std::sqrt;
  using std::tanh;
  const T speed = sqrt(vx * vx + vz * vz);
  const T alpha = atan2(vz, vx);                    // eq. (30)
  const T alpha_eff = stall * tanh(alpha / stall);  // smooth stall instead of a hard clamp
  const T cl = c[kFinLiftSlope] * alpha_eff;
  const T cd = c[kFinDrag0] + c[kFinDragAlpha2] * alpha_eff * alpha_eff;
  // f = -(D w_x + L w_z), w_x along the flow, w_z normal to it (eq. 31-33), with
  // |v| w_x = vx chord + vz normal and |v| w_z = -vz chord + vx normal.
  const T q = half_rho_a * speed;
  *a_chord = -(cd * vx - cl * vz) * q;
  *a_normal = -(cd * vz + cl * vx) * q;
}

/// Body-frame acceleration nu_dot of eq. (15), evaluated in any scalar type.
/// @param geo fixed geometry; @param c coefficients (type C: double or a Jet)
/// @param att roll, pitch, yaw (rad); @param nu body velocity relative to water [u v w p q r]
///        (m/s, rad/s, FRD); @param in control inputs; @param nu_dot output (m/s^2, rad/s^2).
/// @param current_ne water current [c_n c_e] (m/s, NED), or null; used only when
///        geo.thrust_inflow_over_ground.
/// @param axes the fins' axes for `in`, or null to compute them here.
/// @param trig the sines and cosines of att, or null to compute them here (the process model
///        has them already for the kinematics).
template <typename T, typename C>
void bodyAcceleration(const ModelGeometry& geo, const C* c, const T* att, const T* nu,
                      const VehicleInput& in, T* nu_dot, const T* current_ne = nullptr,
                      const FinAxes* axes = nullptr, const EulerTrig<T>* trig = nullptr) {
  using std::abs;
  using V3 = Eigen::Matrix<T, 3, 1>;
  // Coefficients enter the arithmetic as they are (double or Jet): wrapping a double in a Jet
  // would turn every product into a Jet-Jet product, several times slower in the filter.
  const V3 nu1(nu[0], nu[1], nu[2]);
  const V3 nu2(nu[3], nu[4], nu[5]);
  T tau[6];
  for (int i = 0; i < 6; ++i) tau[i] = T(0);

  // Coriolis and centripetal terms from the blocks of the diagonal M, eq. (20).
  const V3 a1(c[kInertia + 0] * nu1(0), c[kInertia + 1] * nu1(1), c[kInertia + 2] * nu1(2));
  const V3 a2(c[kInertia + 3] * nu2(0), c[kInertia + 4] * nu2(1), c[kInertia + 5] * nu2(2));
  const V3 c_lin = -a1.cross(nu2);
  const V3 c_ang = -a1.cross(nu1) - a2.cross(nu2);

  // Restoring forces, eq. (21) in its standard form: g = -[f_g + f_b; r_g x f_g + r_b x f_b].
  // down_b is the world down axis in body coordinates, the last row of R(phi): roll and pitch
  // only (the yaw's sine and cosine only for an inflow over ground, below).
  using std::cos;
  using std::sin;
  const T cr = trig ? trig->cr : cos(att[0]), sr = trig ? trig->sr : sin(att[0]);
  const T cp = trig ? trig->cp : cos(att[1]), sp = trig ? trig->sp : sin(att[1]);
  const V3 down_b(-sp, cp * sr, cp * cr);
  const V3 f_net = down_b * (c[kWeight] - c[kBuoyancy]);
  const V3 r_g = V3(T(c[kCg]), T(c[kCg + 1]), T(c[kCg + 2]));
  const V3 r_b = V3(T(c[kCb]), T(c[kCb + 1]), T(c[kCb + 2]));
  const V3 g_lin = -f_net;
  const V3 g_ang = -(r_g * c[kWeight] - r_b * c[kBuoyancy]).cross(down_b);

  // Fins, eq. (22)-(34): lift and drag from the angle of attack at each centre of pressure.
  const double half_rho_a = 0.5 * geo.rho * geo.fin_area;
  const double stall = geo.fin_stall_angle;
  const size_t n_fins = std::min<size_t>(geo.fins.size(), VehicleInput::kMaxFins);
  for (size_t i = 0; i < n_fins; ++i) {
    const FinGeometry& fin = geo.fins[i];
    const Eigen::Vector3d& p = fin.position_b;
    // eq. (27): fin velocity through the water, nu1 + omega x p.
    const V3 vf(nu1(0) + nu2(1) * p(2) - nu2(2) * p(1), nu1(1) + nu2(2) * p(0) - nu2(0) * p(2),
                nu1(2) + nu2(0) * p(1) - nu2(1) * p(0));
    Eigen::Vector3d chord, normal;
    if (axes) {
      chord = axes->chord[i];
      normal = axes->normal[i];
    } else {
      finAxes(fin, in.fin[i], &chord, &normal);
    }
    // eq. (28)-(29): components along the chord and the fin normal; span-wise flow dropped.
    const T vx = vf(0) * chord(0) + vf(1) * chord(1) + vf(2) * chord(2);
    const T vz = vf(0) * normal(0) + vf(1) * normal(1) + vf(2) * normal(2);
    if (!(vx * vx + vz * vz > T(kMinFinFlow2))) continue;  // no flow, no force
    T a_chord, a_normal;
    finForce(vx, vz, c, half_rho_a, stall, &a_chord, &a_normal);
    const V3 f(a_chord * chord(0) + a_normal * normal(0), a_chord * chord(1) + a_normal * normal(1),
               a_chord * chord(2) + a_normal * normal(2));
    // eq. (34): moment p x f about the body origin.
    tau[0] += f(0);
    tau[1] += f(1);
    tau[2] += f(2);
    tau[3] += p(1) * f(2) - p(2) * f(1);
    tau[4] += p(2) * f(0) - p(0) * f(2);
    tau[5] += p(0) * f(1) - p(1) * f(0);
  }

  // Propeller, eq. (35)-(36), with an optional advance-speed loss.
  const double w_p = in.prop_speed;
  const double abs_w = std::abs(w_p);
  T inflow = nu[0];
  if (geo.thrust_inflow_over_ground && current_ne)  // R(0, 0) c_n + R(1, 0) c_e
    inflow += (trig ? trig->cy : cos(att[2])) * cp * current_ne[0] +
              (trig ? trig->sy : sin(att[2])) * cp * current_ne[1];
  tau[0] += c[kThrust] * (w_p * abs_w) - c[kThrustAdvance] * abs_w * inflow;

  for (int i = 0; i < 3; ++i) {
    const T d_lin = (c[kQuadDrag + i] * abs(nu[i]) + c[kLinDrag + i]) * nu[i];
    const T d_ang = (c[kQuadDrag + 3 + i] * abs(nu[3 + i]) + c[kLinDrag + 3 + i]) * nu[3 + i];
    nu_dot[i] = (tau[i] - c_lin(i) - d_lin - g_lin(i)) / c[kInertia + i];
    nu_dot[3 + i] = (tau[3 + i] - c_ang(i) - d_ang - g_ang(i)) / c[kInertia + 3 + i];
  }
}

/// Partial derivatives of bodyAcceleration's nu_dot (m/s^2, rad/s^2; rows [u v w p q r] dot)
/// with respect to its state arguments.
struct BodyAccelerationJacobian {
  Eigen::Matrix<double, 6, 3> att;      ///< by roll, pitch, yaw (per rad)
  Eigen::Matrix<double, 6, 6> nu;       ///< by [u v w p q r] (per m/s, per rad/s)
  Eigen::Matrix<double, 6, 2> current;  ///< by [c_n c_e] (per m/s); zero unless the inflow is
                                        ///< over ground
};

/// The Jacobian of bodyAcceleration's nu_dot, analytic but for each fin's lift and drag, which go
/// through a two-component Jet of their flow (vx, vz). The filter needs this once per prediction
/// step; a Jet over the whole 14-state model made it the filter's largest cost.
/// Arguments as bodyAcceleration's, with double coefficients and the fins' axes for `in`.
void bodyAccelerationJacobian(const ModelGeometry& geo, const double* c, const double* att,
                              const double* nu, const VehicleInput& in, const double* current_ne,
                              const FinAxes& axes, BodyAccelerationJacobian* jac);

/// Steady surge speed (m/s) for a propeller speed (rad/s) with the fins neutral, found by
/// simulating the model. Used to initialize the surge state without a DVL (paper §5.1.2).
double steadySurgeSpeed(const VehicleModel& model, double prop_speed);

/// A REMUS-100-class model with physically reasoned values, used when no model file is given
/// and as the prior of the identification tool. Geometry follows the benchmark vehicle.
VehicleModel defaultRemusModel();

}  // namespace core
}  // namespace can_nav
