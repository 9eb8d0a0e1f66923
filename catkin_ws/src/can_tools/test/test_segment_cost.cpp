// The identification residual (SegmentCost, multiple shooting) against derivatives and values
// worked out without the code under test: the Jacobians Ceres' automatic differentiation gives
// (with the cost built exactly as identify() builds it) against central differences of the
// residuals, and the residuals of a segment's first sample against the hand formula.
//
// SegmentCost and Segment live in identification.cpp's anonymous namespace; this file includes
// the implementation to reach them, so identification.cpp itself stays as it is. The test links
// dataset.cpp and can_nav, not can_tools_lib, so each function is defined once.

#include "../src/identification.cpp"  // NOLINT(build/include): the file under test

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <vector>

namespace {

namespace nc = can_nav::core;
using can_tools::IdentifyOptions;
using can_tools::Sample;
using can_tools::Segment;
using can_tools::SegmentCost;
using can_tools::SubStep;

// A 6 s segment of a turning, pitching vehicle: 0.1 s sub-steps, a DVL sample every 0.2 s,
// inputs and attitude that change along it, away from the kinks of the model (no zero fin
// angle of attack, propeller and speed well away from zero).
std::unique_ptr<Segment> makeSegment() {
  auto seg = std::make_unique<Segment>();
  seg->t0 = 100.0;
  const int n_steps = 60;
  auto attitude = [](double t) {
    return Eigen::Vector3d(0.03 * std::sin(0.7 * t), 0.08 + 0.05 * std::sin(0.4 * t),
                           0.6 + 0.12 * t);
  };
  for (int k = 0; k < n_steps; ++k) {
    const double t = 0.1 * k;
    SubStep st;
    st.h = 0.1;
    st.att0 = attitude(t);
    st.attm = attitude(t + 0.05);
    st.att1 = attitude(t + 0.1);
    const double rudder = 0.12 + 0.05 * std::sin(0.5 * t);
    const double elevator = -0.07 + 0.03 * std::cos(0.9 * t);
    st.input.fin = {{rudder, rudder, elevator, elevator}};
    st.input.prop_speed = 81.7 + 2.0 * std::sin(0.3 * t);
    seg->steps.push_back(st);
  }
  for (int k = 0; k <= n_steps; k += 2) {
    const double t = 0.1 * k;
    Sample s;
    s.steps = k;
    s.dvl = Eigen::Vector3d(1.3 + 0.01 * std::sin(t), -0.02 + 0.01 * t, 0.015);
    s.rates = Eigen::Vector3d(0.02 * std::cos(0.7 * t), 0.02 * std::cos(0.4 * t), 0.12);
    const Eigen::Vector3d a = attitude(t);
    s.current_to_body = nc::bodyToWorld(a(0), a(1), a(2)).transpose().leftCols<2>();
    seg->samples.push_back(s);
  }
  return seg;
}

// A point to differentiate at: the prior with every coefficient moved a little, so that no
// derivative is taken exactly at the prior.
std::array<double, nc::kNumCoeffs> testTheta() {
  std::array<double, nc::kNumCoeffs> theta = can_tools::defaultIdentificationPrior().coeffs;
  for (int i = 0; i < nc::kNumCoeffs; ++i) theta[i] *= 1.0 + 0.01 * std::sin(1.0 + i);
  return theta;
}

constexpr double kNu0[6] = {1.28, 0.03, -0.02, 0.015, -0.01, 0.11};
constexpr double kCurrent[2] = {0.12, -0.07};

// The cost exactly as identify() adds it to the problem, and its three parameter blocks at
// testTheta(), kNu0 and kCurrent.
struct CostAtTestPoint {
  CostAtTestPoint(const nc::VehicleModel& prior, const Segment* seg, const IdentifyOptions& opt)
      : functor(new SegmentCost(&prior.geometry, seg, opt)),
        n_res(functor->numResiduals()),
        cost(functor, n_res),
        theta(testTheta()) {
    std::copy(kNu0, kNu0 + 6, nu0);
    std::copy(kCurrent, kCurrent + 2, cur);
  }
  SegmentCost* functor;  ///< owned by cost
  int n_res;
  ceres::AutoDiffCostFunction<SegmentCost, ceres::DYNAMIC, nc::kNumCoeffs, 6, 2> cost;
  std::array<double, nc::kNumCoeffs> theta;
  double nu0[6], cur[2];
  double* params[3] = {theta.data(), nu0, cur};
};

}  // namespace

TEST(SegmentCost, AutodiffJacobiansMatchCentralDifferences) {
  const nc::VehicleModel prior = can_tools::defaultIdentificationPrior();
  const auto seg = makeSegment();
  const IdentifyOptions opt;
  CostAtTestPoint at(prior, seg.get(), opt);
  const int n_res = at.n_res;
  ASSERT_EQ(n_res, 6 * 31);
  std::array<double, nc::kNumCoeffs>& theta = at.theta;
  double *nu0 = at.nu0, *cur = at.cur;
  double* const* params = at.params;
  const int sizes[3] = {nc::kNumCoeffs, 6, 2};
  std::vector<double> res(n_res);
  std::vector<std::vector<double>> jac(3);
  double* jac_ptrs[3];
  for (int b = 0; b < 3; ++b) {
    jac[b].assign(static_cast<size_t>(n_res) * sizes[b], 0.0);
    jac_ptrs[b] = jac[b].data();
  }
  ASSERT_TRUE(at.cost.Evaluate(params, res.data(), jac_ptrs));

  // Central differences on the plain-double residuals, relative steps, with one Richardson
  // extrapolation (4 D(h/2) - D(h)) / 3: the roll rate's response to a CG or CB offset across
  // the segment is steep enough that a plain central difference is only good to about 1e-6.
  const SegmentCost plain(&prior.geometry, seg.get(), opt);
  auto centralDifference = [&](double* x, double h, std::vector<double>* d) {
    std::vector<double> rp(n_res), rm(n_res);
    const double x0 = *x;
    *x = x0 + h;
    const bool ok_p = plain(theta.data(), nu0, cur, rp.data());
    *x = x0 - h;
    const bool ok_m = plain(theta.data(), nu0, cur, rm.data());
    *x = x0;
    d->resize(n_res);
    for (int r = 0; r < n_res; ++r) (*d)[r] = (rp[r] - rm[r]) / (2.0 * h);
    return ok_p && ok_m;
  };
  int compared = 0, nonzero = 0;
  double worst = 0.0;
  std::vector<double> d1, d2;
  for (int b = 0; b < 3; ++b) {
    for (int j = 0; j < sizes[b]; ++j) {
      // Steps of 1e-5 of a scale: the coefficient itself (1 in its units where it is zero);
      // for the CG and CB offsets (m), velocities (m/s), rates (rad/s) and the current (m/s),
      // at least 0.1, so that round-off (1e-16 |res| / h) stays far below the tolerance.
      const double x0 = std::abs(params[b][j]);
      const bool coefficient = b == 0 && j < nc::kCg;
      const double h = 1e-5 * (coefficient ? (x0 > 0.0 ? x0 : 1.0) : std::max(x0, 0.1));
      ASSERT_TRUE(centralDifference(&params[b][j], h, &d1));
      ASSERT_TRUE(centralDifference(&params[b][j], 0.5 * h, &d2));
      for (int r = 0; r < n_res; ++r) {
        const double numeric = (4.0 * d2[r] - d1[r]) / 3.0;
        const double ad = jac[b][static_cast<size_t>(r) * sizes[b] + j];
        // Measured: at most 6e-8 (relative, or absolute below 1); a derivative off by 1e-5 of
        // its value (sigma_rate changed by that much in the differenced copy) fails here.
        const double rel = std::abs(ad - numeric) / std::max(1.0, std::abs(numeric));
        EXPECT_LT(rel, 1e-6) << "block " << b << " parameter " << j << " residual " << r
                             << ": autodiff " << ad << ", numeric " << numeric;
        worst = std::max(worst, rel);
        ++compared;
        if (std::abs(numeric) > 1e-3) ++nonzero;
      }
    }
  }
  EXPECT_EQ(compared, n_res * (nc::kNumCoeffs + 8));
  // Not a comparison of zeros: most of the Jacobian is populated.
  EXPECT_GT(nonzero, compared / 3) << "worst relative difference " << worst;
  // The residuals themselves: the plain and the Jet evaluation agree.
  std::vector<double> plain_res(n_res);
  ASSERT_TRUE(plain(theta.data(), nu0, cur, plain_res.data()));
  for (int r = 0; r < n_res; ++r)
    EXPECT_NEAR(res[r], plain_res[r], 1e-9 * std::max(1.0, std::abs(plain_res[r])));
}

TEST(SegmentCost, FirstSampleResidualsAndDerivativesByHand) {
  // At the segment start no step is integrated: the residuals are the initial state against
  // the measurements, (nu0 + R^T c - dvl) / sigma_dvl and (omega0 - rates) / sigma_rate, and
  // their derivatives 1/sigma on nu0, R^T / sigma_dvl on the current, 0 on the coefficients.
  const nc::VehicleModel prior = can_tools::defaultIdentificationPrior();
  const auto seg = makeSegment();
  IdentifyOptions opt;
  opt.sigma_dvl = 0.02;
  opt.sigma_rate = 0.05;
  CostAtTestPoint at(prior, seg.get(), opt);
  const int n_res = at.n_res;
  std::vector<double> res(n_res), j_theta(n_res * nc::kNumCoeffs), j_nu(n_res * 6),
      j_cur(n_res * 2);
  double* jac_ptrs[3] = {j_theta.data(), j_nu.data(), j_cur.data()};
  ASSERT_TRUE(at.cost.Evaluate(at.params, res.data(), jac_ptrs));

  const Sample& s0 = seg->samples[0];
  // The heading at t0 is 0.6 rad, pitch 0.08, roll 0: R^T applied to a horizontal current.
  const double yaw = 0.6, pitch = 0.08;
  const Eigen::Vector3d c_world(kCurrent[0], kCurrent[1], 0.0);
  const Eigen::Matrix3d rz = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d ry = Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d c_body = (rz * ry).transpose() * c_world;  // body = (Rz Ry)^T world
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(res[i], (kNu0[i] + c_body(i) - s0.dvl(i)) / 0.02, 1e-9) << i;
    EXPECT_NEAR(res[3 + i], (kNu0[3 + i] - s0.rates(i)) / 0.05, 1e-9) << i;
  }
  for (int r = 0; r < 6; ++r) {
    for (int j = 0; j < 6; ++j)
      EXPECT_NEAR(j_nu[r * 6 + j], r == j ? (r < 3 ? 1.0 / 0.02 : 1.0 / 0.05) : 0.0, 1e-12);
    for (int j = 0; j < nc::kNumCoeffs; ++j) EXPECT_EQ(j_theta[r * nc::kNumCoeffs + j], 0.0);
  }
  for (int r = 0; r < 3; ++r) {
    const Eigen::Vector3d e_n = (rz * ry).transpose() * Eigen::Vector3d::UnitX();
    const Eigen::Vector3d e_e = (rz * ry).transpose() * Eigen::Vector3d::UnitY();
    EXPECT_NEAR(j_cur[r * 2 + 0], e_n(r) / 0.02, 1e-9);
    EXPECT_NEAR(j_cur[r * 2 + 1], e_e(r) / 0.02, 1e-9);
    EXPECT_EQ(j_cur[(3 + r) * 2 + 0], 0.0);
  }
  // Later samples do depend on the coefficients: the model is integrated to reach them.
  double later = 0.0;
  for (int j = 0; j < nc::kNumCoeffs; ++j)
    later += std::abs(j_theta[(n_res - 6) * nc::kNumCoeffs + j]);
  EXPECT_GT(later, 0.0);
}
