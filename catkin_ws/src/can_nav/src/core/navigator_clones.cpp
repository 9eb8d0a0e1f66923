// Navigator: the clones (delayed states): the ship at launch times for the ranges, and the
// vehicle at arrival times for the range-rates fused later.
#include "can_nav/core/navigator.h"

#include <cmath>

#include "can_nav/core/viz_geometry.h"

namespace can_nav {
namespace core {

void Navigator::addClone(double t) {
  const int n = static_cast<int>(x_.size());
  const int s = layout_.ship();
  x_.conservativeResize(n + kShipDim);
  x_.tail<kShipDim>() = x_.segment<kShipDim>(s);
  Eigen::MatrixXd P(n + kShipDim, n + kShipDim);
  P.topLeftCorner(n, n) = P_;
  P.topRightCorner(n, kShipDim) = P_.middleCols(s, kShipDim);
  P.bottomLeftCorner(kShipDim, n) = P_.middleRows(s, kShipDim);
  P.bottomRightCorner<kShipDim, kShipDim>() = P_.block<kShipDim, kShipDim>(s, s);
  P_.swap(P);
  clones_.push_back({t, CloneKind::kShip, next_clone_id_++});
  if (rtsActive()) {
    Eigen::MatrixXd& C = rts_.C;
    C.conservativeResize(n + kShipDim, Eigen::NoChange);
    C.bottomRows(kShipDim) = C.middleRows(s, kShipDim);
  }
}

uint64_t Navigator::addVehicleClone(double toa, const Prediction& motion,
                                    const Eigen::Vector2d& position_offset) {
  // The clone is g(x), linear to first order: [x; g] has covariance [P, P G'; G P, G P G'].
  const int n = static_cast<int>(x_.size());
  const std::vector<int>& cols = motion.cols;
  const Eigen::MatrixXd G = motion.H.topRows(kShipDim)(Eigen::all, cols);
  const Eigen::MatrixXd PGt = P_(Eigen::all, cols) * G.transpose();  // n x kShipDim
  x_.conservativeResize(n + kShipDim);
  x_.tail<kShipDim>() = motion.h.head<kShipDim>();
  x_(n + kShipN) += position_offset(0);
  x_(n + kShipE) += position_offset(1);
  Eigen::MatrixXd P(n + kShipDim, n + kShipDim);
  P.topLeftCorner(n, n) = P_;
  P.topRightCorner(n, kShipDim) = PGt;
  P.bottomLeftCorner(kShipDim, n) = PGt.transpose();
  const Eigen::Matrix4d GPGt = G * PGt(cols, Eigen::all);
  P.bottomRightCorner<kShipDim, kShipDim>() = 0.5 * (GPGt + GPGt.transpose());
  P_.swap(P);
  clones_.push_back({toa, CloneKind::kVehicle, next_clone_id_});
  if (rtsActive()) {
    Eigen::MatrixXd& C = rts_.C;
    const Eigen::MatrixXd GC = G * C(cols, Eigen::all);
    C.conservativeResize(n + kShipDim, Eigen::NoChange);
    C.bottomRows(kShipDim) = GC;
  }
  return next_clone_id_++;
}

void Navigator::addExtrapolatedClone(double tol) {
  // No clone was taken at this TOL (an off-schedule launch): reconstruct the ship at TOL from
  // the constant-velocity model run backwards, with the process noise of that interval.
  addClone(tol);
  const int c = layout_.clone(static_cast<int>(clones_.size()) - 1);
  const double dt = time_ - tol;
  Eigen::MatrixXd J = Eigen::MatrixXd::Identity(x_.size(), x_.size());
  J(c + kShipN, c + kShipVn) = -dt;
  J(c + kShipE, c + kShipVe) = -dt;
  x_(c + kShipN) -= dt * x_(c + kShipVn);
  x_(c + kShipE) -= dt * x_(c + kShipVe);
  P_ = J * P_ * J.transpose();
  if (rtsActive()) {
    rts_.C.row(c + kShipN) -= dt * rts_.C.row(c + kShipVn);
    rts_.C.row(c + kShipE) -= dt * rts_.C.row(c + kShipVe);
  }
  const double q_ship = shipAccelNoise(tol, time_);
  const double q =
      q_ship * q_ship * dt * dt * dt / 3.0 + params_.q_ship_position * params_.q_ship_position * dt;
  P_(c + kShipN, c + kShipN) += q;
  P_(c + kShipE, c + kShipE) += q;
}

void Navigator::removeClone(size_t i) {
  const int c = layout_.clone(static_cast<int>(i));
  const int n = static_cast<int>(x_.size());
  const int tail = n - c - kShipDim;
  Eigen::VectorXd x(n - kShipDim);
  x << x_.head(c), x_.tail(tail);
  Eigen::MatrixXd P(n - kShipDim, n - kShipDim);
  P.topLeftCorner(c, c) = P_.topLeftCorner(c, c);
  P.topRightCorner(c, tail) = P_.topRightCorner(c, tail);
  P.bottomLeftCorner(tail, c) = P_.bottomLeftCorner(tail, c);
  P.bottomRightCorner(tail, tail) = P_.bottomRightCorner(tail, tail);
  x_.swap(x);
  P_.swap(P);
  clones_.erase(clones_.begin() + static_cast<long>(i));
  if (rtsActive()) {
    Eigen::MatrixXd C(n - kShipDim, rts_.C.cols());
    C << rts_.C.topRows(c), rts_.C.bottomRows(tail);
    rts_.C.swap(C);
  }
}

void Navigator::releaseClone(uint64_t id) {
  for (const DeferredRangeRate& d : deferred_) {
    if (d.vehicle_clone == id || d.ship_clone == id) return;
  }
  const int i = cloneById(id);
  if (i >= 0) removeClone(static_cast<size_t>(i));
}

int Navigator::cloneById(uint64_t id) const {
  for (size_t i = 0; i < clones_.size(); ++i) {
    if (clones_[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

void Navigator::marginalizeOldClones() {
  // Marginalizing a Gaussian is dropping its rows and columns; no pending range can use a
  // clone older than the longest travel time we accept, and a range-rate that waits longer
  // than clone_max_age minus its travel time finds its clones gone (counted, not fused).
  for (size_t i = 0; i < clones_.size();) {
    if (time_ - clones_[i].time > params_.clone_max_age) {
      removeClone(i);
    } else {
      ++i;
    }
  }
}

int Navigator::findClone(double tol) const {
  for (size_t i = 0; i < clones_.size(); ++i) {
    if (clones_[i].kind == CloneKind::kShip &&
        std::abs(clones_[i].time - tol) <= params_.clone_match_tolerance)
      return static_cast<int>(i);
  }
  return -1;
}

bool Navigator::shipAtLaunch(double tol, Eigen::Vector2d* ship_ne) const {
  const int i = findClone(tol);
  if (i < 0) return false;
  *ship_ne = x_.segment<2>(layout_.clone(i) + kShipN);
  return true;
}

Navigator::RangeGeometry Navigator::rangeGeometry(const RangeMeasurement& m) const {
  RangeGeometry g;
  g.vehicle_depth = x_(kPosD);
  g.position_ne = x_.segment<2>(kPosN);
  g.position_cov = P_.block<2, 2>(kPosN, kPosN);
  g.have_ship = shipAtLaunch(m.tol, &g.ship_ne);
  const double scale = layout_.has_range_scale ? 1.0 + x_(layout_.rangeScale()) : 1.0;
  const double bias = layout_.has_range_bias ? x_(layout_.rangeBias()) : 0.0;
  g.horizontal_range = horizontalRange((m.range - bias) / scale, g.vehicle_depth - shipDepth(m));
  return g;
}

double Navigator::shipDepth(const RangeMeasurement& m) const {
  return m.ship_depth >= 0.0 ? m.ship_depth : params_.default_ship_depth;
}

double Navigator::soundSpeedSigma() const {
  return profile_ ? params_.sigma_sound_speed_profile : params_.sigma_sound_speed_constant;
}

bool Navigator::setSoundSpeedProfile(const marine_io::SoundSpeedProfile& profile) {
  std::shared_ptr<const marine_io::SoundSpeedProfile> next;
  if (!profile.depth_m.empty()) {
    auto checked = std::make_shared<marine_io::SoundSpeedProfile>();
    std::string why;
    if (!marine_io::makeSoundSpeedProfile(profile.depth_m, profile.sound_speed_mps, checked.get(),
                                          &why)) {
      reject("bad_profile", Sensor::kRange);
      return false;
    }
    checked->source = profile.source;
    next = std::move(checked);
  }
  const bool had = profile_ != nullptr;
  profile_ = std::move(next);
  if (initialized_ && layout_.has_range_scale && (had || profile_)) {
    // The state was the old speed's error; the new speed's is another, known to its own prior.
    const int k = layout_.rangeScale();
    x_(k) = 0.0;
    P_.row(k).setZero();
    P_.col(k).setZero();
    if (rtsActive()) rts_.C.row(k).setZero();
    P_(k, k) = soundSpeedSigma() * soundSpeedSigma();
  }
  return true;
}

}  // namespace core
}  // namespace can_nav
