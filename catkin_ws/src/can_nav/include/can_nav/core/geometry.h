#pragma once

/// @file
/// Rotations and angle helpers shared by the process and observation models.
/// World frame: local NED. Body frame: FRD (x forward, y starboard, z down).
/// Euler angles are ZYX: yaw psi, pitch theta, roll phi (radians). All functions are templated
/// so that Ceres Jets flow through them for automatic differentiation.

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace can_nav {
namespace core {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kRadToDeg = 180.0 / kPi;

/// Wrap an angle to (-pi, pi]. @param a angle (rad).
inline double wrapAngle(double a) {
  if (!std::isfinite(a)) return a;
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

/// Skew-symmetric matrix S(a) with S(a) b = a x b.
template <typename T>
Eigen::Matrix<T, 3, 3> skew(const Eigen::Matrix<T, 3, 1>& a) {
  Eigen::Matrix<T, 3, 3> s;
  s << T(0), -a(2), a(1), a(2), T(0), -a(0), -a(1), a(0), T(0);
  return s;
}

/// Sines and cosines of the Euler angles, for the functions below that share them (a model
/// evaluation needs R(phi) and L(phi) from the same angles).
template <typename T>
struct EulerTrig {
  EulerTrig(const T& roll, const T& pitch, const T& yaw) {
    using std::cos;
    using std::sin;
    cr = cos(roll);
    sr = sin(roll);
    cp = cos(pitch);
    sp = sin(pitch);
    cy = cos(yaw);
    sy = sin(yaw);
  }
  T cr, sr, cp, sp, cy, sy;
};

/// Body (FRD) to world (NED) rotation R(phi) = Rz(psi)^T Ry(theta)^T Rx(phi)^T, eq. (9)-(10)
/// with the paper's passive elementary matrices. World velocity = R * body velocity.
template <typename T>
Eigen::Matrix<T, 3, 3> bodyToWorld(const EulerTrig<T>& a) {
  const T &cr = a.cr, &sr = a.sr, &cp = a.cp, &sp = a.sp, &cy = a.cy, &sy = a.sy;
  Eigen::Matrix<T, 3, 3> r;
  r << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,  //
      sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,   //
      -sp, cp * sr, cp * cr;
  return r;
}

/// The same from the angles. @param roll, pitch, yaw Euler angles (rad).
template <typename T>
Eigen::Matrix<T, 3, 3> bodyToWorld(const T& roll, const T& pitch, const T& yaw) {
  return bodyToWorld(EulerTrig<T>(roll, pitch, yaw));
}

/// The dynamic model's velocity error in the body frame (m/s, FRD), from its two estimated
/// components e_u, e_v (m/s). Body frame: [e_u e_v 0]. Level frame (along the heading and
/// across it, horizontal): R' Rz(yaw) [e_u e_v 0] = (Rz Ry Rx)' Rz [..] = (Ry Rx)' [..], so
/// only roll and pitch (rad) enter.
template <typename T>
Eigen::Matrix<T, 3, 1> modelErrorBody(const T& roll, const T& pitch, const T& e_u, const T& e_v,
                                      bool level) {
  const Eigen::Matrix<T, 3, 1> e(e_u, e_v, T(0.0));
  if (!level) return e;
  return bodyToWorld(roll, pitch, T(0.0)).transpose() * e;
}

/// Minimum |cos(pitch)| used in L(phi): eq. (13) is singular at pitch = +-90 deg.
constexpr double kMinCosPitch = 1e-3;

/// Body rates [p q r] to Euler-angle rates, L(phi) of eq. (13), guarded near pitch = +-90 deg.
template <typename T>
Eigen::Matrix<T, 3, 3> bodyRatesToEulerRates(const EulerTrig<T>& a) {
  const T &cr = a.cr, &sr = a.sr, &sp = a.sp;
  T cp = a.cp;
  if (cp < T(kMinCosPitch) && cp > T(-kMinCosPitch))
    cp = cp < T(0) ? T(-kMinCosPitch) : T(kMinCosPitch);
  const T tp = sp / cp;
  Eigen::Matrix<T, 3, 3> l;
  l << T(1), sr * tp, cr * tp,  //
      T(0), cr, -sr,            //
      T(0), sr / cp, cr / cp;
  return l;
}

/// The same from the angles. @param roll, pitch Euler angles (rad).
template <typename T>
Eigen::Matrix<T, 3, 3> bodyRatesToEulerRates(const T& roll, const T& pitch) {
  return bodyRatesToEulerRates(EulerTrig<T>(roll, pitch, T(0)));
}

}  // namespace core
}  // namespace can_nav
