// Navigator: the prediction step (process model, covariance, the slow states' noise, clones at
// TDMA slots).
#include "can_nav/core/navigator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "can_nav/core/geometry.h"

namespace can_nav {
namespace core {
namespace {

// y = A x for a fixed Rows x Cols matrix A, as Cols column updates of a fixed-size
// accumulator: the compiler vectorizes and unrolls these, where a general matrix-vector product
// per column of P spent most of its time on dispatch.
template <int Rows, int Cols = Rows, typename M>
Eigen::Matrix<double, Rows, 1> timesColumn(const M& a, const double* x) {
  static_assert(M::RowsAtCompileTime == Rows && M::ColsAtCompileTime == Cols, "A is Rows x Cols");
  Eigen::Matrix<double, Rows, 1> y = a.col(0) * x[0];
  for (int k = 1; k < Cols; ++k) y += a.col(k) * x[k];
  return y;
}

// P <- F P F' for F = blockdiag(F_v, I): only the vehicle's NV rows and columns change. With P
// symmetric that is [F P_vv F', F P_vr; P_rv F', P_rr]: F times each column's vehicle part,
// one NV x NV product, and the lower-left block is the transpose of the upper-right.
// fp: work space, NV x n.
template <int NV>
void propagateGeneral(const Eigen::MatrixXd& F, Eigen::MatrixXd* P, Eigen::MatrixXd* fp) {
  const int n = static_cast<int>(P->rows());
  const Eigen::Map<const Eigen::Matrix<double, NV, NV>> f(F.data());
  fp->resize(NV, n);
  for (int j = 0; j < n; ++j) fp->col(j) = timesColumn<NV>(f, P->col(j).data());
  P->topRightCorner(NV, n - NV) = fp->rightCols(n - NV);
  P->bottomLeftCorner(n - NV, NV) = fp->rightCols(n - NV).transpose();
  // (F P_vv) F': column j is (F P_vv) times row j of F.
  const Eigen::Matrix<double, NV, NV> fpv = fp->leftCols(NV);
  const Eigen::Matrix<double, NV, NV> ft = f.transpose();
  for (int j = 0; j < NV; ++j)
    P->col(j).template head<NV>() = timesColumn<NV>(fpv, ft.col(j).data());
}

// The same product for the F every process model gives: nothing depends on the position and
// the current does not move, so F is the identity in the three position columns and in the
// current's rows. So F - I is zero outside its block D of the first NV - C rows and the last
// NV - 3 columns (C: the current's 2 states or none), F x = x + [D x(3:); 0], and D is 12 x 11
// where F is 14 x 14: a third fewer products. The same result up to rounding.
// @return false (P untouched) when F lacks that structure.
template <int NV>
bool propagateStructured(const Eigen::MatrixXd& F, Eigen::MatrixXd* P, Eigen::MatrixXd* fp) {
  constexpr int C = NV - kVehicleDim, R = NV - C, K = NV - 3;
  const Eigen::Map<const Eigen::Matrix<double, NV, NV>> f(F.data());
  using MatV = Eigen::Matrix<double, NV, NV>;
  if (!(f.template leftCols<3>() == MatV::Identity().template leftCols<3>()) ||
      !(f.template bottomRows<C>() == MatV::Identity().template bottomRows<C>()))
    return false;
  Eigen::Matrix<double, R, K> d = f.template topRightCorner<R, K>();
  for (int i = 3; i < R; ++i) d(i, i - 3) -= 1.0;
  const int n = static_cast<int>(P->rows());
  fp->resize(NV, n);
  for (int j = 0; j < n; ++j) {
    const double* col = P->col(j).data();
    fp->col(j) = P->col(j).template head<NV>();
    fp->col(j).template head<R>() += timesColumn<R, K>(d, col + 3);
  }
  P->topRightCorner(NV, n - NV) = fp->rightCols(n - NV);
  P->bottomLeftCorner(n - NV, NV) = fp->rightCols(n - NV).transpose();
  // (F P_vv) F' = G + (G(:, 3:) D') on the first R columns, G on the current's: row j of F is
  // e_j + [0 D(j, :)] for j < R and e_j beyond.
  const MatV g = fp->leftCols(NV);
  const Eigen::Matrix<double, NV, K> g_tail = g.template rightCols<K>();
  const Eigen::Matrix<double, K, R> d_t = d.transpose();
  for (int j = 0; j < R; ++j)
    P->col(j).template head<NV>() = g.col(j) + timesColumn<NV, K>(g_tail, d_t.col(j).data());
  for (int j = R; j < NV; ++j) P->col(j).template head<NV>() = g.col(j);
  return true;
}

template <int NV>
void propagateCovariance(const Eigen::MatrixXd& F, Eigen::MatrixXd* P, Eigen::MatrixXd* fp) {
  if (!propagateStructured<NV>(F, P, fp)) propagateGeneral<NV>(F, P, fp);
}

// Next TDMA launch time strictly after t, or +inf when there are no slots.
double nextSlot(double t, double cycle, const std::vector<double>& slots) {
  double best = std::numeric_limits<double>::infinity();
  const double start = std::floor(t / cycle) * cycle;
  for (int k = 0; k < 2; ++k) {
    for (double s : slots) {
      const double ts = start + k * cycle + s;
      if (ts > t + 1e-9 && ts < best) best = ts;
    }
  }
  return best;
}

}  // namespace

void Navigator::predictTo(double t) {
  if (!initialized_ || !(t > time_)) return;
  const bool clones = params_.use_ranges && !params_.tol_slots.empty();
  while (time_ < t) {
    const double slot = clones ? nextSlot(time_, params_.tdma_cycle, params_.tol_slots)
                               : std::numeric_limits<double>::infinity();
    // RTS recording: a stop at each snapshot time (none when off).
    double snap = std::numeric_limits<double>::infinity();
    if (rts_on_) {
      snap = (std::floor(time_ / rts_period_) + 1.0) * rts_period_;
      if (!(snap > time_)) snap += rts_period_;
    }
    const double stop = std::min({t, slot, snap});
    propagate(stop - time_);
    time_ = stop;
    if (stop == slot) addClone(slot);
    if (stop == snap) rtsSnapshot();
  }
  marginalizeOldClones();
}

void Navigator::propagate(double dt) {
  if (!(dt > 0.0)) return;
  const int nv = layout_.vehicleBlock();
  Eigen::Matrix<double, kVehicleWithCurrentDim, 1> x_before;
  x_before.head(nv) = x_.head(nv);
  process_->propagate(input_, dt, x_.head(nv), &F_);
  if (!x_.head(nv).allFinite() || !F_.allFinite()) {
    // The model left its domain (a wild state after bad data): keep the filter alive with a
    // constant-velocity step from the last good state, zero the body rates and say so.
    x_.head(nv) = x_before.head(nv);
    x_.segment<3>(kRateP).setZero();
    fallback_->propagate(input_, dt, x_.head(nv), &F_);
    reject("numerical", Sensor::kPropagation);
  }
  // P <- F P F' with F = blockdiag(F_v, I, ...): only the vehicle's rows and columns change.
  // With P symmetric, [F P_vv F', F P_vr; P_rv F', P_rr]: one product F P_v. (nv x n) and one
  // nv x nv, and the lower-left block is the transpose of the upper-right.
  if (rtsActive()) {
    // The error's transition, on the recorder's cross-covariance (its rows, as on P's).
    const Eigen::MatrixXd rows = F_.topLeftCorner(nv, nv) * rts_.C.topRows(nv);
    rts_.C.topRows(nv) = rows;
  }
  if (nv == kVehicleWithCurrentDim)
    propagateCovariance<kVehicleWithCurrentDim>(F_, &P_, &FP_);
  else
    propagateCovariance<kVehicleDim>(F_, &P_, &FP_);
  if (layout_.has_model_error) propagateModelError(dt);
  if (layout_.has_current_rate) {
    // c <- c + dt c_rate (an integrated random walk, exact over dt): only the current's rows
    // and columns change, and the rate's noise enters the current as dt^3/3 and dt^2/2.
    const int r = layout_.currentRate();
    x_.segment<2>(kCurrentN) += dt * x_.segment<2>(r);
    P_.middleRows<2>(kCurrentN) += dt * P_.middleRows<2>(r);
    if (rtsActive()) rts_.C.middleRows<2>(kCurrentN) += dt * rts_.C.middleRows<2>(r);
    P_.middleCols<2>(kCurrentN) += dt * P_.middleCols<2>(r);
    const double q = params_.q_current_rate * params_.q_current_rate;
    for (int i = 0; i < 2; ++i) {
      P_(kCurrentN + i, kCurrentN + i) += q * dt * dt * dt / 3.0;
      P_(kCurrentN + i, r + i) += q * dt * dt / 2.0;
      P_(r + i, kCurrentN + i) += q * dt * dt / 2.0;
      P_(r + i, r + i) += q * dt;
    }
  }
  const int s = layout_.ship();
  x_.segment<2>(s) += dt * x_.segment<2>(s + 2);
  P_.middleRows(s, 2) += dt * P_.middleRows(s + 2, 2);
  if (rtsActive()) rts_.C.middleRows(s, 2) += dt * rts_.C.middleRows(s + 2, 2);
  P_.middleCols(s, 2) += dt * P_.middleCols(s + 2, 2);

  auto addQ = [&](int i, double q) { P_(i, i) += q * q * dt; };
  for (int i = kPosN; i <= kPosD; ++i) addQ(i, params_.q_position);
  for (int i = kRoll; i <= kYaw; ++i) addQ(i, params_.q_attitude);
  addQ(kVelU, params_.q_accel_linear);
  const double q_lat =
      params_.q_accel_lateral >= 0.0 ? params_.q_accel_lateral : params_.q_accel_linear;
  addQ(kVelV, q_lat);
  addQ(kVelW, q_lat);
  for (int i = kRateP; i <= kRateR; ++i) addQ(i, params_.q_accel_angular);
  if (layout_.has_current) {
    addQ(kCurrentN, params_.q_current);
    addQ(kCurrentE, params_.q_current);
  }
  if (layout_.has_bias) addQ(layout_.bias(), params_.q_heading_bias);
  if (layout_.has_range_scale) addQ(layout_.rangeScale(), params_.q_range_scale);
  if (layout_.has_range_bias) addQ(layout_.rangeBias(), params_.q_range_bias);
  addQ(s + kShipN, params_.q_ship_position);
  addQ(s + kShipE, params_.q_ship_position);
  const double q_ship = shipAccelNoise(time_, time_ + dt);
  addQ(s + kShipVn, q_ship);
  addQ(s + kShipVe, q_ship);
}

double Navigator::shipAccelNoise(double t0, double t1) const {
  if (!detect_ship_manoeuvres_) return params_.q_ship_accel;
  return ship_manoeuvres_.overlaps(t0, t1) ? params_.q_ship_accel_manoeuvre
                                           : params_.q_ship_accel_straight;
}

void Navigator::propagateModelError(double dt) {
  // The error e decays as a first-order Gauss-Markov process, e' = -e / tau + w with
  // E[w w'] = 2 s^2 / tau, and moves the vehicle by R [e 0] beyond what the model says. Exact
  // discretization over dt (the filter may predict several seconds in one step), with the
  // attitude held: a = exp(-dt / tau), position += tau (1 - a) R e, R the body's rotation or,
  // in the level frame, the heading's alone (no depth row). The transition touches
  // the position rows (through the error and, at first order, the yaw that rotates it) and
  // the error rows only.
  const int m = layout_.modelError();
  const double tau = params_.model_error_tau;
  const double a = std::exp(-dt / tau);
  const double g = tau * (1.0 - a);
  const Eigen::Matrix<double, 3, 2> R2 =
      layout_.model_error_level ? bodyToWorld(0.0, 0.0, x_(kYaw)).leftCols<2>().eval()
                                : bodyToWorld(x_(kRoll), x_(kPitch), x_(kYaw)).leftCols<2>().eval();
  const Eigen::Vector3d moved = g * R2 * x_.segment<2>(m);
  x_.segment<3>(kPosN) += moved;
  x_.segment<2>(m) *= a;
  // The transition touches the states n e d yaw du dv: position += g R2 e + (d(R e)/d yaw =
  // z x (R e)) dyaw, e *= a. P <- phi P phi' as row operations, then the same on the columns
  // (in place: the rows read, yaw and the error, are not the rows written before they are read).
  const Eigen::Matrix<double, 3, 2> gr = g * R2;
  const Eigen::Vector3d by_yaw(-moved(1), moved(0), 0.0);
  static_assert(kErrV == kErrU + 1, "the model error's two states are adjacent");
  // Plain loops over P's columns: the row expressions made a temporary (two allocations) and
  // walked P across its storage.
  const int n = static_cast<int>(P_.rows());
  for (int j = 0; j < n; ++j) {
    double* c = P_.col(j).data();
    for (int i = 0; i < 3; ++i)
      c[kPosN + i] += (gr(i, 0) * c[m + kErrU] + gr(i, 1) * c[m + kErrV]) + by_yaw(i) * c[kYaw];
    c[m + kErrU] *= a;
    c[m + kErrV] *= a;
  }
  const double* e_u = P_.col(m + kErrU).data();
  const double* e_v = P_.col(m + kErrV).data();
  const double* yaw = P_.col(kYaw).data();
  for (int i = 0; i < 3; ++i) {
    double* c = P_.col(kPosN + i).data();
    for (int j = 0; j < n; ++j)
      c[j] += (e_u[j] * gr(i, 0) + e_v[j] * gr(i, 1)) + yaw[j] * by_yaw(i);
  }
  P_.col(m + kErrU) *= a;
  P_.col(m + kErrV) *= a;
  if (rtsActive()) {
    Eigen::MatrixXd& C = rts_.C;
    for (int i = 0; i < 3; ++i)
      C.row(kPosN + i) +=
          gr(i, 0) * C.row(m + kErrU) + gr(i, 1) * C.row(m + kErrV) + by_yaw(i) * C.row(kYaw);
    C.row(m + kErrU) *= a;
    C.row(m + kErrV) *= a;
  }
  // Discrete noise of the pair (position increment, error), per component of variance s^2:
  // Q_ee = s^2 (1 - a^2), Q_pe = (2 s^2 / tau) tau^2 ((1 - a) - (1 - a^2) / 2),
  // Q_pp = (2 s^2 / tau) tau^2 (dt - 2 tau (1 - a) + tau (1 - a^2) / 2).
  const double q_ee = 1.0 - a * a;
  const double q_pe = 2.0 * tau * ((1.0 - a) - 0.5 * (1.0 - a * a));
  const double q_pp = 2.0 * tau * (dt - 2.0 * tau * (1.0 - a) + 0.5 * tau * (1.0 - a * a));
  const Eigen::Vector2d var(params_.model_error_sigma_surge * params_.model_error_sigma_surge,
                            params_.model_error_sigma_sway * params_.model_error_sigma_sway);
  const Eigen::Matrix<double, 3, 2> Qpe = q_pe * R2 * var.asDiagonal();
  P_.block<3, 3>(kPosN, kPosN) += q_pp * R2 * var.asDiagonal() * R2.transpose();
  P_.block<3, 2>(kPosN, m + kErrU) += Qpe;
  P_.block<2, 3>(m + kErrU, kPosN) += Qpe.transpose();
  P_.block<2, 2>(m + kErrU, m + kErrU) += Eigen::Matrix2d(q_ee * var.asDiagonal());
}

}  // namespace core
}  // namespace can_nav
