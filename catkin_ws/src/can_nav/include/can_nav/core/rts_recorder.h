#pragma once

/// @file
/// What a Rauch-Tung-Striebel pass over the Navigator needs, recorded while it filters (off by
/// default: Navigator::enableRtsRecording; issue 23, docs/can_tools_smoother_design.md).
///
/// Snapshots are taken by the caller (e.g. at each output time). Between two snapshots k and
/// k+1 the filter applies many linear(ized) maps to its error: predictions (F), clone additions
/// and removals, surface re-initializations, and measurement updates (I - K H, with the gain
/// the filter really used: Schmidt, soft gate and gate decisions included). The recorder
/// carries C = cov(x_now, x_k) through the same maps (C <- A C), and the fixed-lag estimate of
/// x_k given every update since (the update's gain on an appended clone of x_k). At k+1 that
/// gives cov(x_{k+1}, x_k | Z_{k+1}) and E[x_k | Z_{k+1}], all a backward pass needs, for a
/// state whose size changes between snapshots (C is n_{k+1} x n_k).

#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace can_nav {
namespace core {

struct RtsSnapshot {
  double t = 0.0;       ///< filter time (s, UTC)
  Eigen::VectorXd x;    ///< filtered state at t (inputs up to t)
  Eigen::MatrixXd P;    ///< its covariance
  bool linked = false;  ///< xa, Pa and C hold the link to the next snapshot
  /// The last snapshot, closed: xa, Pa hold E[x_t | every input] (the inputs at t and after
  /// it; x, P are the prediction to t, before the inputs stamped t).
  bool closed = false;
  Eigen::VectorXd xa;  ///< E[x_t | inputs up to the next snapshot]
  Eigen::MatrixXd Pa;  ///< its covariance
  Eigen::MatrixXd C;   ///< cov(x_next, x_t | the same inputs): n_next x n_t
};

/// The open interval since the last snapshot (copied into the Navigator's checkpoints, so a
/// re-filter restores it with the filter).
struct RtsInterval {
  bool open = false;
  size_t snapshots = 0;  ///< snapshots taken when this interval state was current
  Eigen::MatrixXd C;     ///< cov(x_now, x_k): n_now x n_k
  Eigen::VectorXd xa;    ///< E[x_k | inputs so far]
  Eigen::MatrixXd Pa;
};

/// The backward pass. @param yaw_index a state wrapped to (-pi, pi] in differences (-1: none).
/// @return false when a snapshot's covariance, cross-covariance or gain is not finite. xs, Ps: one
/// per snapshot.
bool rtsSmooth(const std::vector<RtsSnapshot>& snaps, int yaw_index,
               std::vector<Eigen::VectorXd>* xs, std::vector<Eigen::MatrixXd>* Ps);

}  // namespace core
}  // namespace can_nav
