// Whole-system test: launch/sim.launch (frontseat simulator, modem channel simulator, ship,
// both modem drivers, the Iver3 driver and can_nav in one manager) runs a mission in real time;
// this node compares can_nav/odom with the simulator's truth (sim/vehicle/truth, same map
// frame: sim.launch gives can_nav the simulator's origin). Truth is the simulator's state,
// independent of the estimator; the bounds are stated below with the measurement they come
// from.
#include <can_msgs/NavStatus.h>
#include <can_msgs/OwttRange.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <mutex>
#include <string>
#include <vector>

#include <marine_io/ros/rostest_main.h>
#include <marine_io/testing/wait_for.h>

namespace {

struct TruthSample {
  double t;
  Eigen::Vector2d xy;  // ENU (m)
};

struct Scored {
  double t;
  double err;  // XY error (m)
  double d2;   // squared Mahalanobis distance of truth under the estimate's XY covariance
};

class SystemObserver {
 public:
  explicit SystemObserver(ros::NodeHandle& nh) {
    odom_sub_ = nh.subscribe("/can_nav/odom", 1000, &SystemObserver::onOdom, this);
    truth_sub_ = nh.subscribe("/sim/vehicle/truth", 1000, &SystemObserver::onTruth, this);
    status_sub_ = nh.subscribe("/can_nav/status", 10, &SystemObserver::onStatus, this);
    owtt_sub_ = nh.subscribe("/owtt", 100, &SystemObserver::onOwtt, this);
  }
  /// Unsubscribes; returns once no callback runs.
  void stop() {
    for (ros::Subscriber* s : {&odom_sub_, &truth_sub_, &status_sub_, &owtt_sub_}) s->shutdown();
  }

  // The estimate's stamp lags the newest input by about the reorder window, so it is scored
  // against truth interpolated at that stamp, once truth on both sides has arrived.
  void onOdom(const nav_msgs::Odometry::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mu_);
    ++odom_count_;
    const auto& p = m->pose.pose.position;
    bool finite = std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) &&
                  std::isfinite(m->pose.pose.orientation.w) &&
                  std::isfinite(m->twist.twist.linear.x);
    for (double c : m->pose.covariance) finite = finite && std::isfinite(c);
    if (!finite) {
      ++non_finite_;
      return;
    }
    if (m->header.frame_id != "map") ++wrong_frame_;
    pending_.push_back(m);
    scorePending();
  }

  void onTruth(const nav_msgs::Odometry::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mu_);
    truth_.push_back({m->header.stamp.toSec(),
                      Eigen::Vector2d(m->pose.pose.position.x, m->pose.pose.position.y)});
    while (truth_.size() > 3000) truth_.pop_front();  // 5 min at 10 Hz
    scorePending();
  }

  void onStatus(const can_msgs::NavStatus::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mu_);
    status_ = m;
    // Scoring starts once the filter has used its first ranges: before that the error is the
    // surface GPS start plus dead reckoning, not what the acoustic navigation achieves.
    if (score_from_ < 0 && m->ranges_used >= kRangesBeforeScoring)
      score_from_ = m->header.stamp.toSec();
  }

  void onOwtt(const can_msgs::OwttRange::ConstPtr& m) {
    std::lock_guard<std::mutex> l(mu_);
    ++owtt_count_;
    // How long after its TOA the range reached us: the modem simulator's processing delay.
    if (!m->toa.isZero()) {
      const double d = (ros::Time::now() - m->toa).toSec();
      min_report_delay_ = std::min(min_report_delay_, d);
      ++timed_ranges_;
    }
  }

  static constexpr uint32_t kRangesBeforeScoring = 3;

  std::mutex mu_;
  std::vector<Scored> scored_;
  can_msgs::NavStatus::ConstPtr status_;
  double min_report_delay_ = 1e9;  // (s), over the timed_ranges_ that carried a TOA
  size_t timed_ranges_ = 0;
  size_t odom_count_ = 0, owtt_count_ = 0, non_finite_ = 0, wrong_frame_ = 0;
  double score_from_ = -1.0;

 private:
  void scorePending() {
    while (!pending_.empty()) {
      const auto& m = pending_.front();
      const double t = m->header.stamp.toSec();
      if (truth_.empty() || truth_.back().t < t) return;  // wait for truth after t
      pending_.pop_front();
      if (score_from_ < 0 || t < score_from_) continue;
      size_t i = 1;
      while (i < truth_.size() && truth_[i].t < t) ++i;
      if (i >= truth_.size() || truth_[i - 1].t > t) continue;  // truth history too short
      const TruthSample& a = truth_[i - 1];
      const TruthSample& b = truth_[i];
      const double f = b.t > a.t ? (t - a.t) / (b.t - a.t) : 0.0;
      const Eigen::Vector2d truth = a.xy + f * (b.xy - a.xy);
      const Eigen::Vector2d est(m->pose.pose.position.x, m->pose.pose.position.y);
      Eigen::Matrix2d cov;
      cov << m->pose.covariance[0], m->pose.covariance[1], m->pose.covariance[6],
          m->pose.covariance[7];
      const Eigen::Vector2d d = est - truth;
      scored_.push_back({t, d.norm(), d.dot(cov.ldlt().solve(d))});
    }
  }

  ros::Subscriber odom_sub_, truth_sub_, status_sub_, owtt_sub_;
  std::deque<nav_msgs::Odometry::ConstPtr> pending_;
  std::deque<TruthSample> truth_;
};

}  // namespace

TEST(SimSystem, NavigatesTheSimulatedMissionWithinBounds) {
  ros::NodeHandle nh, pnh("~");
  double duration = 270.0, max_rmse = 8.0, min_inside = 0.8;
  int min_ranges_used = 15;
  // With the ranges reported this long after TOA (> can_nav's reorder window), every range
  // used was fused late (nav/max_input_delay).
  double min_report_delay = 0.0;
  pnh.param("min_report_delay_s", min_report_delay, min_report_delay);
  pnh.param("duration_s", duration, duration);
  pnh.param("max_rmse_m", max_rmse, max_rmse);
  pnh.param("min_inside_3sigma", min_inside, min_inside);
  pnh.param("min_ranges_used", min_ranges_used, min_ranges_used);
  SystemObserver obs(nh);
  const ros::WallTime start = ros::WallTime::now();
  marine_io::testing::waitFor([] { return !ros::ok(); }, duration, 0.5);
  obs.stop();  // nothing writes what is read below from here on

  std::lock_guard<std::mutex> l(obs.mu_);
  ASSERT_TRUE(obs.status_) << "no can_nav/status in " << duration << " s";
  double se = 0.0, max_err = 0.0;
  size_t inside = 0;
  for (const auto& s : obs.scored_) {
    se += s.err * s.err;
    max_err = std::max(max_err, s.err);
    if (s.d2 <= 9.0) ++inside;  // d^2 <= 9, as can_tools scoreRun counts "inside 3 sigma"
  }
  const size_t n = obs.scored_.size();
  const double rmse = n ? std::sqrt(se / n) : NAN;
  const double inside_share = n ? static_cast<double>(inside) / n : 0.0;
  std::printf(
      "[sim] %.0f s wall: %zu odometry messages, %zu ranges from the vehicle modem, %u used, %u "
      "rejected by can_nav; scored %zu samples from %.0f s after the start\n"
      "[sim] XY RMSE %.2f m, max %.2f m, truth inside 3 sigma %.0f %% (bounds: RMSE < %.1f m, "
      "inside >= %.0f %%)\n",
      (ros::WallTime::now() - start).toSec(), obs.odom_count_, obs.owtt_count_,
      obs.status_->ranges_used, obs.status_->ranges_rejected, n,
      obs.score_from_ > 0 ? obs.score_from_ - start.toSec() : -1.0, rmse, max_err,
      100 * inside_share, max_rmse, 100 * min_inside);
  for (const auto& r : obs.status_->rejection_reasons)
    std::printf("[sim] rejected %s\n", r.c_str());

  EXPECT_EQ(obs.non_finite_, 0u) << "non-finite odometry was published";
  EXPECT_EQ(obs.wrong_frame_, 0u);
  EXPECT_TRUE(obs.status_->initialized);
  EXPECT_FALSE(obs.status_->diverged);
  EXPECT_GE(obs.owtt_count_, static_cast<size_t>(min_ranges_used));
  std::printf("[sim] ranges reached the vehicle stack at least %.2f s after their TOA\n",
              obs.min_report_delay_);
  EXPECT_GE(obs.min_report_delay_, min_report_delay);
  EXPECT_GE(obs.timed_ranges_, static_cast<size_t>(min_ranges_used)) << "ranges without a TOA";
  EXPECT_GE(obs.status_->ranges_used, static_cast<uint32_t>(min_ranges_used));
  ASSERT_GT(n, 100u) << "too few scored samples";
  EXPECT_LT(rmse, max_rmse);
  EXPECT_GE(inside_share, min_inside);
}

MARINE_IO_ROSTEST_MAIN("test_sim_system")
