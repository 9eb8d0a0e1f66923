// Navigator: the range model and the one gated measurement update, with its Schmidt option and
// covariance repair.
#include "can_nav/core/navigator.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "can_nav/core/geometry.h"
#include "marine_io/sound_speed.h"

namespace can_nav {
namespace core {
namespace {

// A range whose TOA the filter has passed by more than this (s) is modelled from the vehicle
// moved back along its velocity; below it the delay is rounding.
constexpr double kLateRangeMin = 1e-3;
// The range's line of sight is normalized by at least this distance (m).
constexpr double kMinRangeForDirection = 1.0;
// A range-rate's Jacobian points along the bearing, trusted only with the ship farther than
// kBearingSigmas times the horizontal position sigma plus kBearingMargin (m).
constexpr double kBearingSigmas = 3.0;
constexpr double kBearingMargin = 5.0;

using WorkMatrix = Eigen::Map<Eigen::MatrixXd>;

// out = a b for a tall a (n x m) and a small b (m x p, m and p at most a few): column updates.
// Eigen's general product, blocked for large inner dimensions, spent its time on that blocking.
template <typename Small>
void timesSmall(const WorkMatrix& a, const Small& b, WorkMatrix* out) {
  const int n = static_cast<int>(a.rows());
  for (int j = 0; j < b.cols(); ++j) {
    double* o = out->col(j).data();
    const double* a0 = a.col(0).data();
    const double b0 = b(0, j);
    for (int i = 0; i < n; ++i) o[i] = a0[i] * b0;
    for (int q = 1; q < b.rows(); ++q) {
      const double* aq = a.col(q).data();
      const double bq = b(q, j);
      for (int i = 0; i < n; ++i) o[i] += aq[i] * bq;
    }
  }
}

// P -= W W' (W: n x M, column-major) on the upper triangle, then mirrored: one pass over P.
// Plain loops with M fixed: P's columns are short (n ~ 25), where an expression per column and
// rank spent more on setting up than on arithmetic. The subtractions run in rank order.
template <int M>
void symmetricDowndate(const double* w, Eigen::MatrixXd* P) {
  const int n = static_cast<int>(P->rows());
  double* p = P->data();
  for (int j = 0; j < n; ++j) {
    double wj[M];
    for (int r = 0; r < M; ++r) wj[r] = w[r * n + j];
    double* pj = p + static_cast<size_t>(j) * n;
    for (int i = 0; i <= j; ++i) {
      double v = pj[i];
      for (int r = 0; r < M; ++r) v -= w[r * n + i] * wj[r];
      pj[i] = v;
    }
  }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < j; ++i)
      p[static_cast<size_t>(i) * n + j] = p[static_cast<size_t>(j) * n + i];
}

void symmetricDowndate(const WorkMatrix& W, Eigen::MatrixXd* P) {
  switch (W.cols()) {
    case 1:
      return symmetricDowndate<1>(W.data(), P);
    case 2:
      return symmetricDowndate<2>(W.data(), P);
    case 3:
      return symmetricDowndate<3>(W.data(), P);
    default:  // 4: update() refuses larger measurements before any product
      return symmetricDowndate<4>(W.data(), P);
  }
}

}  // namespace

bool Navigator::checkTravelSecond(RangeMeasurement* m, int clone) {
  // A Micromodem's TOA carries only the fraction of its second (protocols.md, $CATOA): the
  // whole second comes from a host clock, and one that is a second off makes the range
  // longer or shorter by a whole sound speed, about 1.5 km. Such a range misses its prediction
  // by k c, k a non-zero integer, far beyond any other error; a multipath arrival is tens of
  // metres late. So it is recognized against the prior and, when one k alone explains it,
  // moved to its real TOA.
  if (!(m->sound_speed > 0.0)) return true;  // not a travel time: nothing to repair with
  const Eigen::Vector3d d(x_(kPosN) - x_(clone + kShipN), x_(kPosE) - x_(clone + kShipE),
                          x_(kPosD) - shipDepth(*m));
  const double scale = layout_.has_range_scale ? 1.0 + x_(layout_.rangeScale()) : 1.0;
  const double bias = layout_.has_range_bias ? x_(layout_.rangeBias()) : 0.0;
  const double y = m->range - scale * d.norm() - bias;
  // The prior's spread along the line of sight, generously: the vehicle and the ship clone, the
  // scale and the bias, the range's own noise, and 2 m for the vehicle's motion over the
  // second in doubt.
  const Eigen::Vector3d u = d / std::max(d.norm(), kMinRangeForDirection);
  const Eigen::Vector2d uh = u.head<2>();
  const double var_vehicle = uh.dot(P_.block<2, 2>(kPosN, kPosN) * uh);
  const double var_ship = uh.dot(P_.block<2, 2>(clone + kShipN, clone + kShipN) * uh);
  const double var_scale = layout_.has_range_scale
                               ? P_(layout_.rangeScale(), layout_.rangeScale()) * d.squaredNorm()
                               : std::pow(soundSpeedSigma() * d.norm(), 2);
  const double var_bias =
      layout_.has_range_bias ? P_(layout_.rangeBias(), layout_.rangeBias()) : 0.0;
  const double sigma = std::sqrt(var_vehicle + var_ship + var_scale + var_bias +
                                 params_.sigma_range * params_.sigma_range + 4.0);
  const double c = m->sound_speed;
  const double k = std::round(y / c);
  if (k == 0.0) return true;
  // Unambiguous only when the prior places the range within a small part of a second of sound.
  const double miss = std::abs(y - k * c);
  if (miss > params_.clock_second_sigmas * sigma || sigma > 0.1 * c ||
      std::abs(k) > params_.clock_second_max) {
    reject("clock_second_ambiguous", Sensor::kRange);
    return false;
  }
  m->toa -= k;
  m->range -= k * c;
  if (m->toa < m->tol) {
    reject("clock_second_ambiguous", Sensor::kRange);
    return false;
  }
  reject("clock_second_repaired", Sensor::kRange);  // counted; the range is used
  return true;
}

void Navigator::processRange(const RangeMeasurement& measured) {
  RangeMeasurement m = measured;
  if (!ship_initialized_ &&
      !(m.has_ship_position && params_.ship_position_source == ShipPositionSource::kPacket)) {
    reject("no_ship", Sensor::kRange);
    ++ranges_rejected_;
    return;
  }
  int ci = findClone(m.tol);
  if (ci < 0) {
    reject("no_clone", Sensor::kRange);  // counted, but the range is still used
    addExtrapolatedClone(m.tol);
    ci = static_cast<int>(clones_.size()) - 1;
  }
  const int c = layout_.clone(ci);
  const double ship_depth = shipDepth(m);
  if (profile_ && m.sound_speed > 0.0) {
    // Straight-ray travel: the mean of 1/c over the depths between the two transducers.
    const double c_path =
        marine_io::harmonicMeanSoundSpeed(*profile_, ship_depth, std::max(0.0, x_(kPosD)));
    if (std::isfinite(c_path) && c_path > 0.0) {
      const double f = c_path / m.sound_speed;
      m.range *= f;
      if (m.range_rate_scaled) m.range_rate *= f;
      m.sound_speed = c_path;
    }
  }
  if (params_.clock_second_check && ship_initialized_ && !checkTravelSecond(&m, c)) {
    ++ranges_rejected_;
    releaseClone(clones_[static_cast<size_t>(ci)].id);
    return;
  }
  // The updates below report the range as fused, so that a caller finds what it gave in them
  // however the TOA moved.
  Measurement fused = current_ ? *current_ : Measurement::owtt(m);
  fused.range = m;
  fused.t = m.toa;
  const Measurement* const given = current_;
  current_ = &fused;

  if (params_.ship_position_source == ShipPositionSource::kPacket && m.has_ship_position) {
    if (!ship_initialized_) {
      x_.segment<2>(layout_.ship()) = Eigen::Vector2d(m.ship_n, m.ship_e);
      x_.segment<2>(c) = Eigen::Vector2d(m.ship_n, m.ship_e);
      ship_initialized_ = true;
    }
    const double s = params_.sigma_ship_gps;
    const Eigen::Matrix2d R = Eigen::Vector2d::Constant(s * s).asDiagonal();
    update(Sensor::kShipPacket, m.toa, predictShipPosition(x_, layout_, c),
           Eigen::Vector2d(m.ship_n, m.ship_e), R, {params_.gate_gps, {}, 0, {}});
  }

  double r_var =
      m.range_variance > 0.0 ? m.range_variance : params_.sigma_range * params_.sigma_range;
  // Inputs are fused in time order (a late one re-filters), so the filter is at TOA unless a
  // caller's predictTo() took it past, or checkTravelSecond moved the TOA by whole seconds:
  // then the vehicle at TOA was where it is now less its estimated velocity times the delay
  // (ahead of it, for a TOA moved later than the stamp), whose uncertainty goes into the
  // variance, not into the Jacobian.
  const double delay = time_ - m.toa;
  Eigen::Vector3d back = Eigen::Vector3d::Zero();
  Eigen::Matrix3d P_back = Eigen::Matrix3d::Zero();  // covariance of `back` (m^2)
  if (std::abs(delay) > kLateRangeMin) {
    // The velocity over ground and its covariance, as a DVL would measure it (body frame).
    const Prediction vg = predictDvl(x_, layout_);
    const Eigen::MatrixXd H = vg.H(Eigen::all, vg.cols);
    const Eigen::Matrix3d Rwb = bodyToWorld(x_(kRoll), x_(kPitch), x_(kYaw));
    back = -delay * (Rwb * vg.h);
    P_back = delay * delay * Rwb * (H * P_(vg.cols, vg.cols) * H.transpose()) * Rwb.transpose();
  }
  // Covariance of the relative position vehicle - ship clone (m^2).
  const std::vector<int> rel = {kPosN, kPosE, kPosD, c + kShipN, c + kShipE};
  Eigen::Matrix<double, 3, 5> D = Eigen::Matrix<double, 3, 5>::Zero();
  D.leftCols<3>().setIdentity();
  D(0, 3) = D(1, 4) = -1.0;
  const Eigen::Matrix3d P_rel = D * P_(rel, rel) * D.transpose();
  const Eigen::Vector3d d_rel(x_(kPosN) + back(0) - x_(c + kShipN),
                              x_(kPosE) + back(1) - x_(c + kShipE),
                              x_(kPosD) + back(2) - ship_depth);
  const double r_pred = std::max(d_rel.norm(), kMinRangeForDirection);
  // Second-order term of the range's expectation: with Hessian (I - u u')/r, the linearization
  // misses 1/2 tr((Hess P)^2) of variance. It matters only when the ship is close compared with
  // the position uncertainty, where a plain EKF would trust a range's bearing it does not have.
  const Eigen::Vector3d u = d_rel / r_pred;
  r_var += u.dot(P_back * u);
  const Eigen::Matrix3d hess = (Eigen::Matrix3d::Identity() - u * u.transpose()) / r_pred;
  const Eigen::Matrix3d hp = hess * P_rel;
  const double r_lin = 0.5 * (hp * hp).trace();
  // Without the scale state, each range carries the sound speed's uncertainty on its own.
  if (!layout_.has_range_scale) r_var += std::pow(r_pred * soundSpeedSigma(), 2);
  const Eigen::Matrix<double, 1, 1> R(r_var + r_lin);
  const Eigen::Matrix<double, 1, 1> z(m.range);
  const Prediction pred = predictRange(x_, layout_, c, ship_depth, back);
  const bool ok =
      update(Sensor::kRange, m.toa, pred, z, R,
             {params_.gate_range, {}, params_.range_reject_reopen, {}, params_.gate_soft});
  if (ok) {
    ++ranges_used_;
  } else {
    ++ranges_rejected_;
  }

  // Range-rate is the velocity along the line of sight; when the ship is so close that the
  // bearing is unknown within the position uncertainty, its Jacobian points anywhere.
  const double sigma_xy = std::sqrt(P_(kPosN, kPosN) + P_(kPosE, kPosE));
  const bool bearing_known = d_rel.head<2>().norm() > kBearingSigmas * sigma_xy + kBearingMargin;
  if (ok && params_.use_range_rate && m.has_range_rate && std::isfinite(m.range_rate) &&
      !bearing_known) {
    reject("geometry", Sensor::kRangeRate);
  } else if (ok && params_.use_range_rate && m.has_range_rate && std::isfinite(m.range_rate)) {
    double rr_var = m.range_rate_variance > 0.0
                        ? m.range_rate_variance
                        : params_.sigma_range_rate * params_.sigma_range_rate;
    if (!layout_.has_range_scale && m.range_rate_scaled)
      rr_var += std::pow(m.range_rate * soundSpeedSigma(), 2);
    if (params_.range_rate_lag > 0.0) {
      const double f = params_.range_rate_split;
      if (f > 0.0 && f < 1.0) {
        update(Sensor::kRangeRateAtToa, m.toa,
               predictRangeRate(x_, layout_, c, ship_depth, m.range_rate_scaled),
               Eigen::Matrix<double, 1, 1>(m.range_rate), Eigen::Matrix<double, 1, 1>(rr_var / f),
               {params_.gate_range_rate, {}, 0, {}, params_.gate_soft});
        rr_var /= 1.0 - f;
      }
      deferRangeRate(m, ci, ship_depth, back, rr_var);
    } else {
      update(Sensor::kRangeRate, m.toa,
             predictRangeRate(x_, layout_, c, ship_depth, m.range_rate_scaled),
             Eigen::Matrix<double, 1, 1>(m.range_rate), Eigen::Matrix<double, 1, 1>(rr_var),
             {params_.gate_range_rate, {}, 0, {}, params_.gate_soft});
    }
  }
  // One launch, one range: unless its range-rate waits for it, nothing uses this clone again,
  // so marginalize it now rather than at clone_max_age. Dropping a Gaussian's rows and columns
  // is exact, and until then every prediction and update carried its 4 rows through P, a
  // large share of the run's work (docs/can_nav_realtime.md). A second range of the same launch (a
  // duplicate) gets an extrapolated clone, as an off-schedule one does, unless a waiting range-rate
  // still holds the real one. A late range re-filters from a checkpoint that still holds it.
  releaseClone(clones_[static_cast<size_t>(ci)].id);
  current_ = given;
}

void Navigator::deferRangeRate(const RangeMeasurement& m, int ship_clone, double ship_depth,
                               const Eigen::Vector3d& back, double variance) {
  const Prediction motion = predictVehicleMotion(x_, layout_);
  DeferredRangeRate d;
  d.fuse_at = m.toa + params_.range_rate_lag;
  d.toa = m.toa;
  d.z = m.range_rate;
  d.vertical_offset = motion.h(4) + back(2) - ship_depth;
  d.vertical_velocity = motion.h(5);
  d.scaled = m.range_rate_scaled;
  // The vertical term dp_d v_d / r is taken as known: the depths differ by metres where the
  // ranges are hundreds, and the two clones stay four states each. Its first-order variance goes
  // into the noise instead.
  const int s = layout_.clone(ship_clone);
  const Eigen::Vector2d dp(motion.h(0) + back(0) - x_(s + kShipN),
                           motion.h(1) + back(1) - x_(s + kShipE));
  const double r = std::max(std::hypot(dp.norm(), d.vertical_offset), kMinRangeForDirection);
  const std::vector<int>& cols = motion.cols;
  const Eigen::MatrixXd hv = motion.H.bottomRows(2)(Eigen::all, cols);  // [d; v_d]
  const Eigen::Matrix2d cov = hv * P_(cols, cols) * hv.transpose();
  const Eigen::Vector2d g(d.vertical_velocity / r, d.vertical_offset / r);
  d.variance = variance + g.dot(cov * g);
  d.ship_clone = clones_[static_cast<size_t>(ship_clone)].id;
  d.vehicle_clone = addVehicleClone(m.toa, motion, back.head<2>());
  deferred_.push_back(d);
}

void Navigator::fuseDueRangeRates() {
  // In TOA order, and the lag is the same for every one: the due ones are at the front.
  while (!deferred_.empty() && deferred_.front().fuse_at <= time_) {
    const DeferredRangeRate d = deferred_.front();
    deferred_.erase(deferred_.begin());
    const int v = cloneById(d.vehicle_clone), s = cloneById(d.ship_clone);
    if (v < 0 || s < 0) {
      reject("no_clone", Sensor::kRangeRate);  // marginalized at clone_max_age
    } else {
      update(Sensor::kRangeRate, d.toa,
             predictClonedRangeRate(x_, layout_.clone(v), layout_.clone(s), d.vertical_offset,
                                    d.vertical_velocity, d.scaled ? layout_.rangeScale() : -1),
             Eigen::Matrix<double, 1, 1>(d.z), Eigen::Matrix<double, 1, 1>(d.variance),
             {params_.gate_range_rate, {}, 0, {}, params_.gate_soft});
    }
    releaseClone(d.vehicle_clone);
    releaseClone(d.ship_clone);
  }
}

bool Navigator::update(Sensor sensor, double t, const Prediction& pred, const Eigen::VectorXd& z,
                       const Eigen::MatrixXd& R, const UpdateOptions& options) {
  const double gate = options.gate;
  const std::vector<int>& consider = options.consider;
  const std::vector<int>& cols = pred.cols;
  const int n = static_cast<int>(P_.rows());
  const int m = static_cast<int>(z.size());
  const int k = static_cast<int>(cols.size());
  int reopen_after = options.reopen_after;
  UpdateRecord rec;
  if (on_update_ && current_) rec.measurement = *current_;
  rec.time = t;
  rec.sensor = sensor;
  rec.gate = gate;
  auto finish = [&](const char* reason) {
    rec.reason = reason;
    if (*reason) reject(reason, sensor);
    rec.accepted = !*reason;
    // A re-filtered input was reported when it first came; report only the late one.
    if (on_update_ && !replaying_) on_update_(rec);
    return rec.accepted;
  };
  if (m > kMaxMeasurementDim || k > kMaxObservedStates) return finish("numerical");
  SmallVector y = z - pred.h;
  for (int r : options.angle_rows) y(r) = wrapAngle(y(r));
  rec.innovation = y;
  if (!y.allFinite()) return finish("numerical");
  if (reopen_after <= 0) reopen_after = params_.gate_reopen;
  int& rejected_in_a_row = consecutive_rejects_[static_cast<size_t>(sensor)];
  // H touches only a few states: work on those columns alone. The n x m products go into
  // kept work space (an update allocates nothing once the state has its size).
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxMeasurementDim, kMaxObservedStates>
      Hs(m, k);
  for (int c = 0; c < k; ++c) Hs.col(c) = pred.H.col(cols[c]);
  if (update_work_.size() < static_cast<size_t>(3 * n * m + n)) update_work_.resize(3 * n * m + n);
  Eigen::Map<Eigen::MatrixXd> PHt(update_work_.data(), n, m);
  Eigen::Map<Eigen::MatrixXd> K(PHt.data() + n * m, n, m);
  Eigen::Map<Eigen::MatrixXd> W(K.data() + n * m, n, m);  // G or K L, below
  Eigen::Map<Eigen::VectorXd> dx(W.data() + n * m, n);
  SmallMatrix S(m, m);
  Eigen::LLT<SmallMatrix> llt;
  for (int attempt = 0;; ++attempt) {
    // PHt = P(:, cols) Hs', a column of P at a time (plain loops: the columns are short).
    for (int r = 0; r < m; ++r) {
      double* out = PHt.col(r).data();
      std::fill(out, out + n, 0.0);
      for (int c = 0; c < k; ++c) {
        const double* pc = P_.col(cols[c]).data();
        const double h = Hs(r, c);
        for (int i = 0; i < n; ++i) out[i] += pc[i] * h;
      }
    }
    for (int r = 0; r < m; ++r)
      for (int q = 0; q < m; ++q) {
        double v = R(r, q);
        for (int c = 0; c < k; ++c) v += Hs(r, c) * PHt(cols[c], q);
        S(r, q) = v;
      }
    llt.compute(S);
    if (llt.info() != Eigen::Success) return finish("numerical");
    rec.nis = y.dot(llt.solve(y));
    rec.innovation_variance = S.diagonal();
    if (attempt == 0 && sensor == Sensor::kRange) {
      range_nis_.push_back(rec.nis);
      while (static_cast<int>(range_nis_.size()) > params_.nis_window) range_nis_.pop_front();
    }
    if (rec.nis <= gate) break;
    // Just past the gate, a good measurement and a filter a little too sure of itself are more
    // likely than an outlier (multipath arrivals are tens of metres late): fuse it as a
    // gate-sized surprise, its innovation variance scaled until its NIS is the gate's. The gain
    // and the covariance update both follow from that variance.
    if (attempt == 0 && rec.nis <= options.soft_gate) {
      S *= rec.nis / gate;
      llt.compute(S);
      if (llt.info() != Eigen::Success) return finish("numerical");
      reject("gate_soft", sensor);
      break;
    }
    if (attempt > 0 || rejected_in_a_row + 1 < reopen_after) {
      ++rejected_in_a_row;
      return finish("gate");
    }
    // This sensor has disagreed several times in a row: the filter is more likely wrong than
    // the sensor. Widen the states it observes by the innovation and take it. The slow states
    // (compass bias, water current) are left alone: widening them on a transient would let one
    // burst of innovations rewrite what the whole dive has taught them.
    // Each row gets variance only along the direction it observes, and only as much as makes
    // its innovation a one-sigma one: P += (y^2 - S) h h' / |h|^4 (h: that row of H without
    // the slow states). Widening every touched state by y^2 / h_i^2 instead would blow up the
    // directions a range barely sees.
    // An innovation too large to square is garbage, not a filter that is wrong.
    if (!(y.array() * y.array()).allFinite()) return finish("numerical");
    reject("gate_reopen", sensor);
    for (int r = 0; r < m; ++r) {
      Eigen::VectorXd h = Hs.row(r).transpose();
      for (int c = 0; c < k; ++c) {
        if (isSlowState(cols[c])) h(c) = 0.0;
      }
      const double h2 = h.squaredNorm();
      const double excess = y(r) * y(r) - S(r, r);
      if (h2 > 1e-12 && excess > 0.0) P_(cols, cols) += (excess / (h2 * h2)) * h * h.transpose();
    }
  }
  rejected_in_a_row = 0;
  // K = PHt S^-1 (S symmetric).
  const SmallMatrix s_inv = llt.solve(SmallMatrix::Identity(m, m));
  timesSmall(PHt, s_inv, &K);
  // Schmidt update: zero gain on the considered states, the optimal gain on the others.
  for (int i : consider) K.row(i).setZero();
  dx.noalias() = K * y;
  // RTS recording: this update on the recorder's interval (applied below once the update is
  // known to be usable).
  Eigen::MatrixXd rts_hc, rts_khc;
  if (rtsActive()) {
    rts_hc = Eigen::MatrixXd::Zero(m, rts_.C.cols());
    for (int c = 0; c < k; ++c) rts_hc += Hs.col(c) * rts_.C.row(cols[c]);
    // cov(e_now, e_k) after the update is (I - K H) C - (P H' - K S) S^-1 H C: with the
    // optimal gain the second term vanishes, with Schmidt's (K's considered rows zero) it
    // does not, and both together are P H' S^-1 H C on every row.
    rts_khc = PHt * (Eigen::MatrixXd(s_inv) * rts_hc);
  }
  // With S = L L' and G = PHt L^-T, the optimal update is P - G G'. Schmidt's
  // P - K PHt' - PHt K' + K S K' is, with W = G without the considered rows (K L) and V = G - W
  // (those rows alone): P - W W' - W V' - V W'. So the considered states' own block stays, their
  // cross-covariance with the others changes by -V W', and the rest is the optimal update.
  // One rank-m pass over P plus a row per considered state, not three rank-m passes.
  const SmallMatrix l_inv_t = SmallMatrix(llt.matrixL())
                                  .triangularView<Eigen::Lower>()
                                  .solve(SmallMatrix::Identity(m, m))
                                  .transpose();
  timesSmall(PHt, l_inv_t, &W);
  // V's rows go into K's space, which dx no longer needs.
  for (int i : consider) {
    K.row(i) = W.row(i);
    W.row(i).setZero();
  }
  // P changes by products of W (and V) only. Its new diagonal, P_ii - |W_i|^2, decides whether
  // the update is usable before anything is written (n m numbers instead of a copy of P).
  bool usable = dx.allFinite() && K.allFinite() && W.allFinite();
  for (int i = 0; usable && i < n; ++i) usable = P_(i, i) - W.row(i).squaredNorm() > 0.0;
  if (!usable) return finish("numerical");
  x_ += dx;
  symmetricDowndate(W, &P_);
  if (rtsActive()) {
    // x_k's gain on this measurement is cov(x_k, x_now) H' S^-1 = (H C)' S^-1.
    const Eigen::MatrixXd sinv_hc = Eigen::MatrixXd(s_inv) * rts_hc;
    rts_.xa += sinv_hc.transpose() * Eigen::VectorXd(y);
    rts_.Pa -= rts_hc.transpose() * sinv_hc;
    rts_.C -= rts_khc;
  }
  for (int i : consider) {
    // Row and column i: -V_i W' (zero where W is, so the considered block keeps its values).
    double vi[kMaxMeasurementDim];
    for (int r = 0; r < m; ++r) vi[r] = K(i, r);
    for (int j = 0; j < n; ++j) {
      double d = 0.0;
      for (int r = 0; r < m; ++r) d += vi[r] * W(j, r);
      P_(i, j) -= d;
      P_(j, i) -= d;
    }
  }
  x_(kRoll) = wrapAngle(x_(kRoll));
  x_(kYaw) = wrapAngle(x_(kYaw));
  if (layout_.has_bias) x_(layout_.bias()) = wrapAngle(x_(layout_.bias()));
  if (sensor == Sensor::kRange) repairCovariance();
  return finish("");
}

std::vector<int> Navigator::slowStates(bool with_bias, bool with_scale) const {
  const StateLayout& L = layout_;
  std::vector<int> s;
  if (with_bias && L.has_bias) s.push_back(L.bias());
  if (L.has_current) s.insert(s.end(), {kCurrentN, kCurrentE});
  if (L.has_model_error) s.insert(s.end(), {L.modelError() + kErrU, L.modelError() + kErrV});
  if (L.has_current_rate) s.insert(s.end(), {L.currentRate(), L.currentRate() + 1});
  if (with_scale && L.has_range_scale) s.push_back(L.rangeScale());
  if (with_scale && L.has_range_bias) s.push_back(L.rangeBias());
  return s;
}

std::vector<int> Navigator::consideredBy(Sensor sensor) const {
  std::vector<int> s;
  switch (sensor) {
    case Sensor::kAttitude:
      if (!params_.current_from_depth_attitude) s = slowStates(false);
      break;
    case Sensor::kDepth:
      if (!params_.current_from_depth_attitude) s = slowStates(false);
      if (!params_.depth_corrects_horizontal) s.insert(s.end(), {kPosN, kPosE, kVelU, kVelV});
      break;
    case Sensor::kVehicleGps:
      // The surface transient that must not leak into the bias, the current or the model error
      // says nothing about the sound speed: a fix beside a range is the best calibration of
      // the range scale there is.
      if (!params_.gps_corrects_slow_states) s = slowStates(true, false);
      break;
    default:
      break;
  }
  std::sort(s.begin(), s.end());
  return s;
}

bool Navigator::isSlowState(int i) const {
  const std::vector<int> s = slowStates(true);
  return std::find(s.begin(), s.end(), i) != s.end();
}

void Navigator::repairCovariance() {
  // The short-form update can lose positive-definiteness to rounding; check at each range
  // (the largest update) and clamp eigenvalues when it happened.
  Eigen::LLT<Eigen::MatrixXd> llt(P_);
  if (llt.info() == Eigen::Success) return;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(P_);
  Eigen::VectorXd ev = es.eigenvalues().cwiseMax(1e-12);
  P_ = es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
  reject("covariance_repair", Sensor::kFilter);
}

}  // namespace core
}  // namespace can_nav
