// rtsSmooth against a batch solution on a linear-Gaussian case where RTS is exact: a constant-
// velocity track, a position measurement at every step and snapshots every third step, the
// interval carried as the Navigator carries it (C <- F C, the fixed-lag xa, Pa at each update).
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "can_nav/core/rts_recorder.h"

namespace can_nav {
namespace core {
namespace {

TEST(RtsSmooth, MatchesTheBatchSolutionOfALinearGaussianTrack) {
  const int steps = 30, every = 3;
  const double dt = 1.0, q = 0.05, r = 0.5;
  Eigen::Matrix2d F;
  F << 1, dt, 0, 1;
  const Eigen::Matrix2d Q =
      q * q * (Eigen::Matrix2d() << dt * dt * dt / 3, dt * dt / 2, dt * dt / 2, dt).finished();
  const Eigen::RowVector2d H(1, 0);
  const Eigen::Vector2d x0(0.0, 1.0);
  const Eigen::Matrix2d P0 = Eigen::Vector2d(4.0, 1.0).asDiagonal();
  std::mt19937 rng(7);
  std::normal_distribution<double> n01;
  std::vector<double> z(steps + 1);
  for (int k = 1; k <= steps; ++k) z[k] = 1.0 * k * dt + r * n01(rng);

  // The filter with the recorder's bookkeeping; snapshots at steps 0, 3, 6, ...
  Eigen::Vector2d x = x0;
  Eigen::Matrix2d P = P0;
  std::vector<RtsSnapshot> snaps;
  RtsInterval iv;
  auto snapshot = [&]() {
    if (iv.open) {
      snaps.back().xa = iv.xa;
      snaps.back().Pa = iv.Pa;
      snaps.back().C = iv.C;
      snaps.back().linked = true;
    }
    RtsSnapshot s;
    s.x = x;
    s.P = P;
    snaps.push_back(s);
    iv.open = true;
    iv.C = P;
    iv.xa = x;
    iv.Pa = P;
  };
  snapshot();
  for (int k = 1; k <= steps; ++k) {
    x = F * x;
    P = F * P * F.transpose() + Q;
    iv.C = F * iv.C;
    const double S = (H * P * H.transpose())(0) + r * r;
    const Eigen::Vector2d K = P * H.transpose() / S;
    const double y = z[k] - (H * x)(0);
    const Eigen::RowVectorXd hc = H * iv.C;
    iv.xa += hc.transpose() * (y / S);
    iv.Pa -= hc.transpose() * hc / S;
    iv.C -= P * H.transpose() * hc / S;
    x += K * y;
    P -= K * S * K.transpose();
    if (k % every == 0) snapshot();
  }
  std::vector<Eigen::VectorXd> xs;
  std::vector<Eigen::MatrixXd> Ps;
  ASSERT_TRUE(rtsSmooth(snaps, -1, &xs, &Ps));

  // The batch: every step's state, information form.
  const int n = 2 * (steps + 1);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  const Eigen::Matrix2d P0i = P0.inverse(), Qi = Q.inverse();
  A.block<2, 2>(0, 0) += P0i;
  b.head<2>() += P0i * x0;
  for (int k = 1; k <= steps; ++k) {
    Eigen::MatrixXd G(2, 4);  // x_k - F x_{k-1} = w
    G << -F, Eigen::Matrix2d::Identity();
    A.block(2 * (k - 1), 2 * (k - 1), 4, 4) += G.transpose() * Qi * G;
    A.block<2, 2>(2 * k, 2 * k) += H.transpose() * H / (r * r);
    b.segment<2>(2 * k) += H.transpose() * z[k] / (r * r);
  }
  const Eigen::MatrixXd cov = A.inverse();
  const Eigen::VectorXd mean = cov * b;
  ASSERT_EQ(static_cast<int>(xs.size()), steps / every + 1);
  for (size_t i = 0; i < xs.size(); ++i) {
    const int k = static_cast<int>(i) * every;
    EXPECT_NEAR(xs[i](0), mean(2 * k), 1e-8) << "step " << k;
    EXPECT_NEAR(xs[i](1), mean(2 * k + 1), 1e-8) << "step " << k;
    EXPECT_LT((Ps[i] - cov.block<2, 2>(2 * k, 2 * k)).cwiseAbs().maxCoeff(), 1e-8) << "step " << k;
  }
}

}  // namespace
}  // namespace core
}  // namespace can_nav
