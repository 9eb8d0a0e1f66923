#include "can_nav/core/ship_manoeuvre.h"

#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace can_nav {
namespace core {

namespace {
constexpr double kOpen = std::numeric_limits<double>::infinity();
}

ShipManoeuvreDetector::ShipManoeuvreDetector(const Config& config) : config_(config) {}

bool ShipManoeuvreDetector::addFix(double t, double n, double e, double* changed_from) {
  if (!std::isfinite(t) || !std::isfinite(n) || !std::isfinite(e) || (started_ && t <= last_t_)) {
    ++ignored_;
    return false;
  }
  const double r = config_.sigma_fix * config_.sigma_fix;
  if (!started_) {
    started_ = true;
    last_t_ = last_failure_ = t;
    x_ << n, e, 0.0, 0.0;
    const double v = config_.init_sigma_velocity * config_.init_sigma_velocity;
    P_ = Eigen::Vector4d(r, r, v, v).asDiagonal();
    return false;
  }
  const double dt = t - last_t_;
  const double gap_start = last_t_ + config_.hold;
  last_t_ = t;
  // Constant velocity with white-noise acceleration of the straight run: the test is always
  // against "the ship runs straight", also inside a manoeuvre (that is how one ends).
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  F(0, 2) = F(1, 3) = dt;
  x_ = F * x_;
  P_ = F * P_ * F.transpose();
  const double q = config_.q_straight * config_.q_straight;
  for (int i = 0; i < 2; ++i) {
    P_(i, i) += q * dt * dt * dt / 3.0;
    P_(i, i + 2) += q * dt * dt / 2.0;
    P_(i + 2, i) += q * dt * dt / 2.0;
    P_(i + 2, i + 2) += q * dt;
  }
  if (t > gap_start) {
    // No fix for longer than the hold (a GPS dropout, a cable): what the ship did meanwhile is
    // unknown, so the gap was a manoeuvre. overlaps() said so while it lasted; record it, so a
    // re-filter through it says the same, and let the velocity go as a manoeuvre would.
    P_.bottomRightCorner<2, 2>() +=
        config_.q_manoeuvre * config_.q_manoeuvre * (t - gap_start) * Eigen::Matrix2d::Identity();
    if (!in_manoeuvre_) {
      in_manoeuvre_ = true;
      intervals_.push_back({gap_start, kOpen});
    }
    last_failure_ = t;
    window_.clear();
  }
  const Eigen::Vector2d y(n - x_(0), e - x_(1));
  const Eigen::Matrix2d S = P_.topLeftCorner<2, 2>() + r * Eigen::Matrix2d::Identity();
  const Eigen::Matrix2d S_inv = S.inverse();
  const Eigen::Matrix<double, 4, 2> K = P_.leftCols<2>() * S_inv;
  x_ += K * y;
  P_ -= K * P_.topRows<2>();
  P_ = 0.5 * (P_ + P_.transpose());
  window_.push_back({t, y.dot(S_inv * y)});
  while (static_cast<int>(window_.size()) > config_.window) window_.pop_front();

  double sum = 0.0;
  for (const auto& w : window_) sum += w.second;
  const bool full = static_cast<int>(window_.size()) == config_.window;
  if (full && sum > config_.gate) {
    // The straight run failed: widen the velocity by what a manoeuvre adds over the window,
    // so the filter follows the turn, and test fresh fixes from here.
    const double span = t - window_.front().first;
    const double widen = config_.q_manoeuvre * config_.q_manoeuvre * std::max(span, dt);
    P_(2, 2) += widen;
    P_(3, 3) += widen;
    window_.clear();
    last_failure_ = t;
    if (in_manoeuvre_) return false;
    in_manoeuvre_ = true;
    const double start = t - config_.lookback;
    if (!intervals_.empty() && start <= intervals_.back().second) {
      // Back into the manoeuvre that just ended: it goes on.
      if (changed_from) *changed_from = intervals_.back().second;
      intervals_.back().second = kOpen;
    } else {
      if (changed_from) *changed_from = start;
      intervals_.push_back({start, kOpen});
    }
    return true;
  }
  if (in_manoeuvre_ && full && t - last_failure_ > config_.hold) {
    in_manoeuvre_ = false;
    intervals_.back().second = t;
  }
  return false;
}

bool ShipManoeuvreDetector::overlaps(double t0, double t1) const {
  // Before the first fix, and beyond the hold after the newest one, the ship is unknown.
  if (!started_ || t1 > last_t_ + config_.hold) return true;
  // Newest first: the filter asks about recent times.
  for (auto it = intervals_.rbegin(); it != intervals_.rend(); ++it) {
    if (t1 >= it->first && t0 <= it->second) return true;
    if (it->second < t0) return false;  // in time order, apart
  }
  return false;
}

}  // namespace core
}  // namespace can_nav
