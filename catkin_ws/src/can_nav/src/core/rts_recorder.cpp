// The RTS backward pass over RtsSnapshot (issue 23; docs/can_tools_smoother_design.md).
#include "can_nav/core/rts_recorder.h"

#include <algorithm>

#include <Eigen/Cholesky>

#include "can_nav/core/geometry.h"

namespace can_nav {
namespace core {

namespace {
// LDLT pivots of P_{k+1}'s correlation matrix below this are a duplicated block, not information.
constexpr double kRelativeTolerance = 1e-9;
}  // namespace

bool rtsSmooth(const std::vector<RtsSnapshot>& snaps, int yaw_index,
               std::vector<Eigen::VectorXd>* xs, std::vector<Eigen::MatrixXd>* Ps) {
  const size_t N = snaps.size();
  xs->assign(N, Eigen::VectorXd());
  Ps->assign(N, Eigen::MatrixXd());
  if (N == 0) return true;
  const RtsSnapshot& last = snaps[N - 1];
  (*xs)[N - 1] = last.closed ? last.xa : last.x;
  (*Ps)[N - 1] = last.closed ? last.Pa : last.P;
  for (size_t k = N - 1; k-- > 0;) {
    const RtsSnapshot& s = snaps[k];
    const RtsSnapshot& next = snaps[k + 1];
    if (!s.linked || s.C.rows() != next.x.size() || s.C.cols() != s.x.size()) {
      // A break in the chain (a restart): the filtered estimate, as it is.
      (*xs)[k] = s.linked || s.closed ? s.xa : s.x;
      (*Ps)[k] = s.linked || s.closed ? s.Pa : s.P;
      continue;
    }
    // J = cov(x_k, x_{k+1}) P_{k+1}^-1 = C' P_{k+1}^-1: solve P_{k+1} J' = C.
    if (!next.P.allFinite() || !s.C.allFinite() || !s.xa.allFinite() || !s.Pa.allFinite())
      return false;
    // J' = G C with G a generalized inverse of P_{k+1} (P G P = P): P is only semi-definite
    // when a clone was taken at the snapshot (it duplicates the ship block), and a plain
    // solve turned that near-zero pivot into a huge gain on rounding noise. Any such G gives
    // the same J v for every v in P's range, and C's columns, xs - x and Ps - P are all there
    // (a duplicated state has duplicated rows in each). G: the pivoted LDLT of P's
    // correlation matrix with the pivots of the duplicated directions (below a relative
    // tolerance) taken as zero: one factorization, cheaper than an eigen-decomposition.
    const Eigen::VectorXd d = next.P.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
    const Eigen::MatrixXd R = d.asDiagonal() * next.P * d.asDiagonal();
    // Not ldlt.info(): it flags the rounding-negative pivots of a duplicated block, which
    // are the ones set to zero below.
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(R);
    Eigen::MatrixXd Jt = ldlt.transpositionsP() * (d.asDiagonal() * s.C);
    ldlt.matrixL().solveInPlace(Jt);
    const Eigen::VectorXd D = ldlt.vectorD();
    for (int i = 0; i < D.size(); ++i) {
      if (D(i) > kRelativeTolerance)
        Jt.row(i) /= D(i);
      else
        Jt.row(i).setZero();
    }
    ldlt.matrixU().solveInPlace(Jt);
    Jt = d.asDiagonal() * (ldlt.transpositionsP().transpose() * Jt);  // n_{k+1} x n_k
    if (!Jt.allFinite()) return false;
    Eigen::VectorXd dx = (*xs)[k + 1] - next.x;
    if (yaw_index >= 0 && yaw_index < dx.size()) dx(yaw_index) = wrapAngle(dx(yaw_index));
    (*xs)[k] = s.xa + Jt.transpose() * dx;
    if (yaw_index >= 0 && yaw_index < (*xs)[k].size())
      (*xs)[k](yaw_index) = wrapAngle((*xs)[k](yaw_index));
    const Eigen::MatrixXd dP = (*Ps)[k + 1] - next.P;
    Eigen::MatrixXd P = s.Pa + Jt.transpose() * dP * Jt;
    (*Ps)[k] = 0.5 * (P + P.transpose());
  }
  return true;
}

}  // namespace core
}  // namespace can_nav
