#ifndef CAN_NAV_CORE_VEHICLE_MODEL_H
#define CAN_NAV_CORE_VEHICLE_MODEL_H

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

/// Body-frame acceleration nu_dot of eq. (15), evaluated in any scalar type.
/// @param geo fixed geometry; @param c coefficients (type C: double or a Jet)
/// @param att roll, pitch, yaw (rad); @param nu body velocity relative to water [u v w p q r]
///        (m/s, rad/s, FRD); @param in control inputs; @param nu_dot output (m/s^2, rad/s^2).
template <typename T, typename C>
void bodyAcceleration(const ModelGeometry& geo, const C* c, const T* att, const T* nu,
                      const VehicleInput& in, T* nu_dot) {
  using std::abs;
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::sqrt;
  using std::tanh;
  using V3 = Eigen::Matrix<T, 3, 1>;
  const V3 nu1(nu[0], nu[1], nu[2]);
  const V3 nu2(nu[3], nu[4], nu[5]);
  T m[6], tau[6], rhs[6];
  for (int i = 0; i < 6; ++i) {
    m[i] = T(c[kInertia + i]);
    tau[i] = T(0);
  }

  // Coriolis and centripetal terms from the blocks of the diagonal M, eq. (20).
  const V3 a1(m[0] * nu1(0), m[1] * nu1(1), m[2] * nu1(2));
  const V3 a2(m[3] * nu2(0), m[4] * nu2(1), m[5] * nu2(2));
  const V3 c_lin = -a1.cross(nu2);
  const V3 c_ang = -a1.cross(nu1) - a2.cross(nu2);

  // Restoring forces, eq. (21) in its standard form: g = -[f_g + f_b; r_g x f_g + r_b x f_b].
  const Eigen::Matrix<T, 3, 3> r_wb = bodyToWorld(att[0], att[1], att[2]);
  const V3 down_b = r_wb.transpose() * V3(T(0), T(0), T(1));
  const V3 f_g = down_b * T(c[kWeight]);
  const V3 f_b = -down_b * T(c[kBuoyancy]);
  const V3 r_g = V3(T(c[kCg]), T(c[kCg + 1]), T(c[kCg + 2]));
  const V3 r_b = V3(T(c[kCb]), T(c[kCb + 1]), T(c[kCb + 2]));
  const V3 g_lin = -(f_g + f_b);
  const V3 g_ang = -(r_g.cross(f_g) + r_b.cross(f_b));

  // Fins, eq. (22)-(34): lift and drag from the angle of attack at each centre of pressure.
  const T half_rho_a = T(0.5 * geo.rho * geo.fin_area);
  const T stall = T(geo.fin_stall_angle);
  const size_t n_fins = std::min<size_t>(geo.fins.size(), VehicleInput::kMaxFins);
  for (size_t i = 0; i < n_fins; ++i) {
    const FinGeometry& fin = geo.fins[i];
    const V3 p = fin.position_b.cast<T>();
    const V3 vf = nu1 + nu2.cross(p);  // eq. (27): fin velocity through the water
    const double cphi = std::cos(fin.roll_position), sphi = std::sin(fin.roll_position);
    const V3 k(T(0), T(-fin.sign * sphi), T(fin.sign * cphi));
    const T delta = T(in.fin[i]);
    const V3 chord = V3(T(1), T(0), T(0)) * cos(delta) + k * sin(delta);
    const V3 normal = V3(T(1), T(0), T(0)) * (-sin(delta)) + k * cos(delta);
    // eq. (28)-(29): components along the chord and the fin normal; span-wise flow dropped.
    const T vx = vf.dot(chord);
    const T vz = vf.dot(normal);
    const T speed2 = vx * vx + vz * vz;
    if (!(speed2 > T(1e-8))) continue;  // no flow, no force; keeps atan2 differentiable
    const T speed = sqrt(speed2);
    const T alpha = atan2(vz, vx);                    // eq. (30)
    const T alpha_eff = stall * tanh(alpha / stall);  // smooth stall instead of a hard clamp
    const T cl = T(c[kFinLiftSlope]) * alpha_eff;
    const T cd = T(c[kFinDrag0]) + T(c[kFinDragAlpha2]) * alpha_eff * alpha_eff;
    // f = -(D w_x + L w_z), w_x along the flow, w_z normal to it (eq. 31-33); |v| w_x = vx c + vz
    // n.
    const V3 along = chord * vx + normal * vz;
    const V3 across = chord * (-vz) + normal * vx;
    const V3 f = -(along * cd + across * cl) * (half_rho_a * speed);
    const V3 mom = p.cross(f);  // eq. (34), about the body origin
    for (int j = 0; j < 3; ++j) {
      tau[j] += f(j);
      tau[3 + j] += mom(j);
    }
  }

  // Propeller, eq. (35)-(36), with an optional advance-speed loss.
  const T w_p = T(in.prop_speed);
  const T abs_w = abs(w_p);
  tau[0] += T(c[kThrust]) * w_p * abs_w - T(c[kThrustAdvance]) * nu[0] * abs_w;

  for (int i = 0; i < 3; ++i) {
    const T d_lin = (T(c[kQuadDrag + i]) * abs(nu[i]) + T(c[kLinDrag + i])) * nu[i];
    const T d_ang = (T(c[kQuadDrag + 3 + i]) * abs(nu[3 + i]) + T(c[kLinDrag + 3 + i])) * nu[3 + i];
    rhs[i] = tau[i] - c_lin(i) - d_lin - g_lin(i);
    rhs[3 + i] = tau[3 + i] - c_ang(i) - d_ang - g_ang(i);
  }
  for (int i = 0; i < 6; ++i) nu_dot[i] = rhs[i] / m[i];
}

/// Steady surge speed (m/s) for a propeller speed (rad/s) with the fins neutral, found by
/// simulating the model. Used to initialize the surge state without a DVL (paper §5.1.2).
double steadySurgeSpeed(const VehicleModel& model, double prop_speed);

/// A REMUS-100-class model with physically reasoned values, used when no model file is given
/// and as the prior of the identification tool. Geometry follows the benchmark vehicle.
VehicleModel defaultRemusModel();

}  // namespace core
}  // namespace can_nav

#endif  // CAN_NAV_CORE_VEHICLE_MODEL_H
