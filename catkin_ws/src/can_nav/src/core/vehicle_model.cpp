#include "can_nav/core/vehicle_model.h"

#include <sstream>

#include <ceres/jet.h>

namespace can_nav {
namespace core {

const std::array<std::string, kNumCoeffs>& coeffNames() {
  static const std::array<std::string, kNumCoeffs> names = {"m_11",
                                                            "m_22",
                                                            "m_33",
                                                            "m_44",
                                                            "m_55",
                                                            "m_66",  //
                                                            "d_11",
                                                            "d_22",
                                                            "d_33",
                                                            "d_44",
                                                            "d_55",
                                                            "d_66",  //
                                                            "dl_11",
                                                            "dl_22",
                                                            "dl_33",
                                                            "dl_44",
                                                            "dl_55",
                                                            "dl_66",  //
                                                            "fin_lift_slope",
                                                            "fin_drag0",
                                                            "fin_drag_alpha2",  //
                                                            "thrust_coeff",
                                                            "thrust_advance_coeff",
                                                            "weight",
                                                            "buoyancy",  //
                                                            "cg_x",
                                                            "cg_y",
                                                            "cg_z",
                                                            "cb_x",
                                                            "cb_y",
                                                            "cb_z"};
  return names;
}

std::string VehicleModel::validate() const {
  std::ostringstream why;
  const auto& names = coeffNames();
  for (int i = 0; i < kNumCoeffs; ++i) {
    if (!std::isfinite(coeffs[i])) why << names[i] << " is not finite; ";
  }
  for (int i = 0; i < 6; ++i) {
    if (!(coeffs[kInertia + i] > 0.0)) why << names[kInertia + i] << " must be > 0; ";
    if (coeffs[kQuadDrag + i] < 0.0) why << names[kQuadDrag + i] << " must be >= 0; ";
    if (coeffs[kLinDrag + i] < 0.0) why << names[kLinDrag + i] << " must be >= 0; ";
  }
  if (!(coeffs[kWeight] > 0.0)) why << "weight must be > 0; ";
  if (!(coeffs[kBuoyancy] > 0.0)) why << "buoyancy must be > 0; ";
  if (geometry.fins.size() > static_cast<size_t>(VehicleInput::kMaxFins))
    why << "at most " << VehicleInput::kMaxFins << " fins are supported; ";
  if (!(geometry.rho > 0.0)) why << "rho must be > 0; ";
  if (!(geometry.fin_area >= 0.0)) why << "fin_area must be >= 0; ";
  if (!(geometry.fin_stall_angle > 0.0)) why << "fin_stall_angle must be > 0; ";
  for (const auto& f : geometry.fins) {
    if (!f.position_b.allFinite()) why << "fin " << f.name << " position is not finite; ";
    if (f.sign != 1.0 && f.sign != -1.0) why << "fin " << f.name << " sign must be +1 or -1; ";
  }
  return why.str();
}

void bodyAccelerationJacobian(const ModelGeometry& geo, const double* c, const double* att,
                              const double* nu, const VehicleInput& in, const double* current_ne,
                              const FinAxes& axes, BodyAccelerationJacobian* jac) {
  using M3 = Eigen::Matrix3d;
  using V3 = Eigen::Vector3d;
  // Partials of the generalized force on the right of eq. (15), tau - C nu - D nu - g, by
  // attitude, velocity and current; nu_dot's follow by dividing each row by its inertia.
  Eigen::Matrix<double, 6, 3> f_att = Eigen::Matrix<double, 6, 3>::Zero();
  Eigen::Matrix<double, 6, 6> f_nu = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 2> f_cur = Eigen::Matrix<double, 6, 2>::Zero();
  const V3 nu1(nu[0], nu[1], nu[2]), nu2(nu[3], nu[4], nu[5]);
  const V3 m1(c[kInertia], c[kInertia + 1], c[kInertia + 2]);
  const V3 m2(c[kInertia + 3], c[kInertia + 4], c[kInertia + 5]);
  const V3 a1 = m1.cwiseProduct(nu1), a2 = m2.cwiseProduct(nu2);

  // Coriolis, c_lin = -a1 x nu2 and c_ang = -a1 x nu1 - a2 x nu2 (a = M nu), enter with a minus.
  f_nu.block<3, 3>(0, 0) -= skew(nu2) * m1.asDiagonal();
  f_nu.block<3, 3>(0, 3) += skew(a1);
  f_nu.block<3, 3>(3, 0) += skew(a1) - skew(nu1) * m1.asDiagonal();
  f_nu.block<3, 3>(3, 3) += skew(a2) - skew(nu2) * m2.asDiagonal();

  // Restoring forces through the world's down axis in body coordinates (the last row of R).
  const double cr = std::cos(att[0]), sr = std::sin(att[0]);
  const double cp = std::cos(att[1]), sp = std::sin(att[1]);
  M3 d_down;                   // columns: by roll, pitch, yaw
  d_down << 0.0, -cp, 0.0,     //
      cp * cr, -sp * sr, 0.0,  //
      -cp * sr, -sp * cr, 0.0;
  const V3 moment_arm = V3(c[kCg], c[kCg + 1], c[kCg + 2]) * c[kWeight] -
                        V3(c[kCb], c[kCb + 1], c[kCb + 2]) * c[kBuoyancy];
  f_att.topRows<3>() += d_down * (c[kWeight] - c[kBuoyancy]);
  f_att.bottomRows<3>() += skew(moment_arm) * d_down;

  // Fins: the flow at each fin is linear in nu, v_f = [I, -S(p)] nu, and its force is linear in
  // (a_chord, a_normal); only those two depend nonlinearly on (vx, vz), through a Jet of two.
  using J2 = ceres::Jet<double, 2>;
  const double half_rho_a = 0.5 * geo.rho * geo.fin_area;
  const size_t n_fins = std::min<size_t>(geo.fins.size(), VehicleInput::kMaxFins);
  for (size_t i = 0; i < n_fins; ++i) {
    const FinGeometry& fin = geo.fins[i];
    const V3& p = fin.position_b;
    Eigen::Matrix<double, 3, 6> flow_by_nu;
    flow_by_nu << M3::Identity(), -skew(p);
    const V3 vf = flow_by_nu * Eigen::Map<const Eigen::Matrix<double, 6, 1>>(nu);
    const V3& chord = axes.chord[i];
    const V3& normal = axes.normal[i];
    const double vx = vf.dot(chord), vz = vf.dot(normal);
    if (!(vx * vx + vz * vz > kMinFinFlow2)) continue;
    J2 a_chord, a_normal;
    finForce(J2(vx, 0), J2(vz, 1), c, half_rho_a, geo.fin_stall_angle, &a_chord, &a_normal);
    const Eigen::Matrix<double, 1, 6> vx_by_nu = chord.transpose() * flow_by_nu;
    const Eigen::Matrix<double, 1, 6> vz_by_nu = normal.transpose() * flow_by_nu;
    const Eigen::Matrix<double, 3, 6> force_by_nu =
        chord * (a_chord.v(0) * vx_by_nu + a_chord.v(1) * vz_by_nu) +
        normal * (a_normal.v(0) * vx_by_nu + a_normal.v(1) * vz_by_nu);
    f_nu.topRows<3>() += force_by_nu;
    f_nu.bottomRows<3>() += skew(p) * force_by_nu;
  }

  // Propeller: the advance-speed loss is linear in the inflow.
  const double loss = c[kThrustAdvance] * std::abs(in.prop_speed);
  f_nu(0, 0) -= loss;
  if (geo.thrust_inflow_over_ground && current_ne) {
    // inflow += R(0,0) c_n + R(1,0) c_e, R(0,0) = cos(yaw) cos(pitch), R(1,0) = sin(yaw)
    // cos(pitch).
    const double cy = std::cos(att[2]), sy = std::sin(att[2]);
    f_att(0, 1) -= loss * (-cy * sp * current_ne[0] - sy * sp * current_ne[1]);
    f_att(0, 2) -= loss * (-sy * cp * current_ne[0] + cy * cp * current_ne[1]);
    f_cur(0, 0) -= loss * cy * cp;
    f_cur(0, 1) -= loss * sy * cp;
  }

  // Drag, (d_q |nu| + d_l) nu, whose derivative is 2 d_q |nu| + d_l.
  for (int i = 0; i < 6; ++i)
    f_nu(i, i) -= 2.0 * c[kQuadDrag + i] * std::abs(nu[i]) + c[kLinDrag + i];

  for (int i = 0; i < 6; ++i) {
    const double inv_m = 1.0 / c[kInertia + i];
    jac->att.row(i) = f_att.row(i) * inv_m;
    jac->nu.row(i) = f_nu.row(i) * inv_m;
    jac->current.row(i) = f_cur.row(i) * inv_m;
  }
}

double steadySurgeSpeed(const VehicleModel& model, double prop_speed) {
  // Surge acceleration falls monotonically with speed for non-negative drag, so bisect on it.
  const VehicleInput in{{{0.0, 0.0, 0.0, 0.0}}, prop_speed};
  const double att[3] = {0.0, 0.0, 0.0};
  auto accel = [&](double u) {
    const double nu[6] = {u, 0.0, 0.0, 0.0, 0.0, 0.0};
    double nu_dot[6];
    bodyAcceleration(model.geometry, model.coeffs.data(), att, nu, in, nu_dot);
    return nu_dot[0];
  };
  double lo = 0.0, hi = 5.0;
  if (accel(lo) <= 0.0) return 0.0;
  if (accel(hi) >= 0.0) return hi;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (accel(mid) > 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

VehicleModel defaultRemusModel() {
  // Prestero (2001) REMUS 100 values scaled to the 1.6 m, 0.19 m benchmark hull
  // (reference/modeling_notes.md §1.1); the thrust balances the axial drag at 1.3 m/s and
  // 780 rpm. A prior from physics, not an identification.
  VehicleModel m;
  auto& c = m.coeffs;
  const double mass = 37.0, g = 9.81;
  const double inertia[6] = {38.1, 80.0, 80.0, 0.28, 14.5, 14.5};
  const double quad[6] = {2.0, 160.0, 160.0, 0.13, 20.0, 20.0};
  const double lin[6] = {0.0, 30.0, 30.0, 0.5, 5.0, 5.0};
  for (int i = 0; i < 6; ++i) {
    c[kInertia + i] = inertia[i];
    c[kQuadDrag + i] = quad[i];
    c[kLinDrag + i] = lin[i];
  }
  c[kFinLiftSlope] = 3.0;
  c[kFinDrag0] = 0.03;
  c[kFinDragAlpha2] = 0.5;
  // Thrust = beta w|w| - k u |w|: a propeller near its zero-thrust advance ratio
  // (J = u/(nD) ~ 0.7 of J0 ~ 0.9 for a 0.14 m prop at 780 rpm, 1.3 m/s) loses thrust quickly
  // with speed, about 12 N per m/s at cruise. That is what keeps the speed up in turns.
  // Identification moves the operating point towards its own prior (IdentifyOptions).
  const double w_cruise = 780.0 * 2.0 * kPi / 60.0, u_cruise = 1.3;
  c[kThrustAdvance] = 12.0 / w_cruise;
  const double drag_cruise =
      quad[0] * u_cruise * u_cruise + 4 * 0.5 * 1025.0 * 0.00665 * 0.03 * u_cruise * u_cruise;
  c[kThrust] = (drag_cruise + c[kThrustAdvance] * u_cruise * w_cruise) / (w_cruise * w_cruise);
  c[kWeight] = mass * g;
  // Neutral: trimmed vehicles fly level with the elevators near zero; identification refines it.
  c[kBuoyancy] = mass * g;
  c[kCg] = 0.0;
  c[kCg + 1] = 0.0;
  c[kCg + 2] = 0.02;
  c[kCb] = c[kCb + 1] = c[kCb + 2] = 0.0;
  m.geometry.rho = 1025.0;
  m.geometry.fin_area = 0.00665;
  m.geometry.fin_stall_angle = 20.0 * kDegToRad;
  const double x_fin = -0.8, r_fin = 0.135;
  m.geometry.fins = {
      {"top", Eigen::Vector3d(x_fin, 0.0, -r_fin), -kPi / 2.0, -1.0},
      {"bottom", Eigen::Vector3d(x_fin, 0.0, r_fin), kPi / 2.0, 1.0},
      {"port", Eigen::Vector3d(x_fin, -r_fin, 0.0), kPi, 1.0},
      {"starboard", Eigen::Vector3d(x_fin, r_fin, 0.0), 0.0, -1.0},
  };
  return m;
}

}  // namespace core
}  // namespace can_nav
