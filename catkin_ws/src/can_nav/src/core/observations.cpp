#include "can_nav/core/observations.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <ceres/jet.h>

#include "can_nav/core/geometry.h"

namespace can_nav {
namespace core {
namespace {

constexpr int kMaxLocal = 20;
using Jet = ceres::Jet<double, kMaxLocal>;

// Evaluates f over the listed state indices with Jets and scatters the derivatives into H.
// f(const Jet* local, Jet* out) reads local[k] = x[idx[k]].
template <int M, typename F>
Prediction evaluate(const Eigen::VectorXd& x, const std::vector<int>& idx, F f) {
  std::array<Jet, kMaxLocal> local;
  for (size_t k = 0; k < idx.size(); ++k) local[k] = Jet(x[idx[k]], static_cast<int>(k));
  std::array<Jet, M> out;
  f(local.data(), out.data());
  Prediction p;
  p.h.resize(M);
  p.H = Eigen::MatrixXd::Zero(M, x.size());
  for (int r = 0; r < M; ++r) {
    p.h[r] = out[r].a;
    for (size_t k = 0; k < idx.size(); ++k) p.H(r, idx[k]) += out[r].v[k];
  }
  p.cols = idx;
  std::sort(p.cols.begin(), p.cols.end());
  p.cols.erase(std::unique(p.cols.begin(), p.cols.end()), p.cols.end());
  return p;
}

// Local layout shared by the range and range-rate models:
// [n e d roll pitch yaw u v w | ship n e vn ve | c_n c_e (optional) | du dv (optional) |
//  range scale (optional) | range bias (optional)], the last two at the end.
std::vector<int> relativeIndices(const StateLayout& layout, int clone_index) {
  std::vector<int> idx = {kPosN, kPosE, kPosD, kRoll, kPitch, kYaw, kVelU, kVelV, kVelW};
  for (int i = 0; i < kShipDim; ++i) idx.push_back(clone_index + i);
  if (layout.has_current) {
    idx.push_back(kCurrentN);
    idx.push_back(kCurrentE);
  }
  if (layout.has_model_error) {
    idx.push_back(layout.modelError() + kErrU);
    idx.push_back(layout.modelError() + kErrV);
  }
  if (layout.has_range_scale) idx.push_back(layout.rangeScale());
  if (layout.has_range_bias) idx.push_back(layout.rangeBias());
  return idx;
}

// (1 + s) from the relativeIndices layout (`n` locals), or 1 without the scale state.
template <typename T>
T scaleFactor(const T* l, size_t n, const StateLayout& layout) {
  if (!layout.has_range_scale) return T(1.0);
  return T(1.0) + l[n - 1 - (layout.has_range_bias ? 1 : 0)];
}

// b from the relativeIndices layout, or 0 without the bias state.
template <typename T>
T rangeBias(const T* l, size_t n, const StateLayout& layout) {
  return layout.has_range_bias ? l[n - 1] : T(0.0);
}

// Body velocity through the water, the model's plus its error when estimated (in its frame:
// modelErrorBody), from the roll and pitch at rp.
template <typename T>
Eigen::Matrix<T, 3, 1> waterVelocity(const T* rp, const T* uvw, const T* err, bool level) {
  Eigen::Matrix<T, 3, 1> v(uvw[0], uvw[1], uvw[2]);
  if (err) v += modelErrorBody(rp[0], rp[1], err[0], err[1], level);
  return v;
}

// World velocity over ground from the relativeIndices layout.
template <typename T>
Eigen::Matrix<T, 3, 1> worldVelocity(const T* l, const StateLayout& layout) {
  const int err = 13 + (layout.has_current ? 2 : 0);
  Eigen::Matrix<T, 3, 1> v = bodyToWorld(l[3], l[4], l[5]) *
                             waterVelocity(l + 3, l + 6, layout.has_model_error ? l + err : nullptr,
                                           layout.model_error_level);
  if (layout.has_current) {
    v(0) += l[13];
    v(1) += l[14];
  }
  return v;
}

}  // namespace

Prediction predictRange(const Eigen::VectorXd& x, const StateLayout& layout, int clone_index,
                        double ship_depth, const Eigen::Vector3d& vehicle_offset) {
  const std::vector<int> idx = relativeIndices(layout, clone_index);
  return evaluate<1>(x, idx, [&](const Jet* l, Jet* out) {
    const Jet dn = l[0] + vehicle_offset(0) - l[9], de = l[1] + vehicle_offset(1) - l[10],
              dd = l[2] + vehicle_offset(2) - Jet(ship_depth);
    out[0] = scaleFactor(l, idx.size(), layout) * sqrt(dn * dn + de * de + dd * dd) +
             rangeBias(l, idx.size(), layout);
  });
}

Prediction predictRangeRate(const Eigen::VectorXd& x, const StateLayout& layout, int clone_index,
                            double ship_depth, bool scaled) {
  StateLayout local = layout;
  local.has_range_scale = layout.has_range_scale && scaled;
  local.has_range_bias = false;  // a constant offset has no rate
  // The scale's column goes last in relativeIndices and the ship's clone keeps its index.
  const std::vector<int> idx = relativeIndices(local, clone_index);
  return evaluate<1>(x, idx, [&](const Jet* l, Jet* out) {
    const Eigen::Matrix<Jet, 3, 1> dp(l[0] - l[9], l[1] - l[10], l[2] - Jet(ship_depth));
    Eigen::Matrix<Jet, 3, 1> dv = worldVelocity(l, local);
    dv(0) -= l[11];
    dv(1) -= l[12];
    // A tiny floor keeps the model finite when the vehicle sits right under the ship.
    const Jet r = sqrt(dp.squaredNorm() + Jet(1e-6));
    // The modem turns its Doppler shift into m/s with the same sound speed as the range.
    out[0] = scaleFactor(l, idx.size(), local) * dp.dot(dv) / r;
  });
}

Prediction predictVehicleMotion(const Eigen::VectorXd& x, const StateLayout& layout) {
  // relativeIndices with the live ship block in the clone's place: the ship's columns stay zero.
  return evaluate<6>(x, relativeIndices(layout, layout.ship()), [&](const Jet* l, Jet* out) {
    const Eigen::Matrix<Jet, 3, 1> v = worldVelocity(l, layout);
    out[0] = l[0];
    out[1] = l[1];
    out[2] = v(0);
    out[3] = v(1);
    out[4] = l[2];
    out[5] = v(2);
  });
}

Prediction predictClonedRangeRate(const Eigen::VectorXd& x, int vehicle_clone_index,
                                  int ship_clone_index, double vertical_offset,
                                  double vertical_velocity, int scale_index) {
  std::vector<int> idx;
  for (int i = 0; i < kShipDim; ++i) idx.push_back(vehicle_clone_index + i);
  for (int i = 0; i < kShipDim; ++i) idx.push_back(ship_clone_index + i);
  if (scale_index >= 0) idx.push_back(scale_index);
  return evaluate<1>(x, idx, [&](const Jet* l, Jet* out) {
    const Jet* ship = l + kShipDim;
    const Eigen::Matrix<Jet, 3, 1> dp(l[kShipN] - ship[kShipN], l[kShipE] - ship[kShipE],
                                      Jet(vertical_offset));
    const Eigen::Matrix<Jet, 3, 1> dv(l[kShipVn] - ship[kShipVn], l[kShipVe] - ship[kShipVe],
                                      Jet(vertical_velocity));
    const Jet r = sqrt(dp.squaredNorm() + Jet(1e-6));  // as predictRangeRate
    const Jet scale = scale_index >= 0 ? Jet(1.0) + l[2 * kShipDim] : Jet(1.0);
    out[0] = scale * dp.dot(dv) / r;
  });
}

Prediction predictDepth(const Eigen::VectorXd& x, const StateLayout&) {
  return evaluate<1>(x, {kPosD}, [](const Jet* l, Jet* out) { out[0] = l[0]; });
}

Prediction predictAttitude(const Eigen::VectorXd& x, const StateLayout& layout) {
  std::vector<int> idx = {kRoll, kPitch, kYaw};
  if (layout.has_bias) idx.push_back(layout.bias());
  const bool bias = layout.has_bias;
  return evaluate<3>(x, idx, [bias](const Jet* l, Jet* out) {
    out[0] = l[0];
    out[1] = l[1];
    out[2] = bias ? l[2] + l[3] : l[2];
  });
}

Prediction predictDvl(const Eigen::VectorXd& x, const StateLayout& layout) {
  std::vector<int> idx = {kRoll, kPitch, kYaw, kVelU, kVelV, kVelW};
  if (layout.has_current) {
    idx.push_back(kCurrentN);
    idx.push_back(kCurrentE);
  }
  const int err = 6 + (layout.has_current ? 2 : 0);
  if (layout.has_model_error) {
    idx.push_back(layout.modelError() + kErrU);
    idx.push_back(layout.modelError() + kErrV);
  }
  const bool cur = layout.has_current, has_err = layout.has_model_error;
  const bool level = layout.model_error_level;
  return evaluate<3>(x, idx, [cur, has_err, err, level](const Jet* l, Jet* out) {
    Eigen::Matrix<Jet, 3, 1> v = waterVelocity(l, l + 3, has_err ? l + err : nullptr, level);
    if (cur) {
      v += bodyToWorld(l[0], l[1], l[2]).transpose() * Eigen::Matrix<Jet, 3, 1>(l[6], l[7], Jet(0));
    }
    for (int i = 0; i < 3; ++i) out[i] = v(i);
  });
}

Eigen::Matrix<double, 6, 6> twistCovariance(const Prediction& ground_velocity,
                                            const Eigen::MatrixXd& P) {
  // Only the states the velocity reads and the rates: J P J' on those, not on all of P.
  std::vector<int> idx = ground_velocity.cols;
  const int nv = static_cast<int>(idx.size());
  idx.insert(idx.end(), {kRateP, kRateQ, kRateR});
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(6, nv + 3);
  for (int c = 0; c < nv; ++c) j.block<3, 1>(0, c) = ground_velocity.H.col(idx[c]);
  j.block<3, 3>(3, nv).setIdentity();
  return j * P(idx, idx) * j.transpose();
}

Eigen::Matrix<double, 6, 6> twistCovariance(const Eigen::VectorXd& x, const Eigen::MatrixXd& P,
                                            const StateLayout& layout) {
  return twistCovariance(predictDvl(x, layout), P);
}

Prediction predictVehiclePosition(const Eigen::VectorXd& x, const StateLayout&) {
  return evaluate<2>(x, {kPosN, kPosE}, [](const Jet* l, Jet* out) {
    out[0] = l[0];
    out[1] = l[1];
  });
}

Prediction predictShipPosition(const Eigen::VectorXd& x, const StateLayout&, int ship_index) {
  return evaluate<2>(x, {ship_index + kShipN, ship_index + kShipE}, [](const Jet* l, Jet* out) {
    out[0] = l[0];
    out[1] = l[1];
  });
}

Eigen::Vector3d groundVelocityBody(const Eigen::VectorXd& x, const StateLayout& layout) {
  return predictDvl(x, layout).h;
}

}  // namespace core
}  // namespace can_nav
