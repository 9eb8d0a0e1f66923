// Multi-dive identification on dives simulated by the CAN-DYN model itself: a known parameter
// set and a known, different water current per dive, so what the fit must recover is known
// exactly and does not come from the code under test.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "can_nav/core/geometry.h"
#include "can_tools/identification.h"
#include "tiny_dive.h"

using namespace can_tools;
namespace nc = can_nav::core;

namespace {

constexpr double kPropSpeed = 780.0 * 2.0 * nc::kPi / 60.0;  // (rad/s)

// The prior with a few coefficients moved, as a real vehicle differs from its prior.
nc::VehicleModel truthModel() {
  nc::VehicleModel m = defaultIdentificationPrior();
  m.coeffs[nc::kQuadDrag + 0] *= 1.3;
  m.coeffs[nc::kThrust] *= 1.1;
  m.coeffs[nc::kFinLiftSlope] *= 0.85;
  return m;
}

// Integrates the model (RK4, 0.01 s) through the water under sinusoidal rudder and elevator
// commands, and logs what a vehicle would: commands at 10 Hz, attitude at 10 Hz, DVL over
// ground (water-relative velocity plus the current in the body frame) at 5 Hz, depth at 1 Hz.
IdentificationData simulate(const nc::VehicleModel& model, const Eigen::Vector2d& current_ne,
                            double t0, double duration_s, const std::string& name,
                            double rudder_period_s = 60.0) {
  IdentificationData d;
  d.name = name;
  double nu[6] = {1.3, 0.0, 0.0, 0.0, 0.0, 0.0};
  Eigen::Vector3d att(0.0, 0.0, 30.0 * nc::kDegToRad);  // roll, pitch, yaw
  const double h = 0.01;
  const int steps = static_cast<int>(std::round(duration_s / h));
  const double cur[2] = {current_ne(0), current_ne(1)};
  for (int k = 0; k <= steps; ++k) {
    const double t = k * h;
    nc::VehicleInput in;
    const double rudder = 8.0 * nc::kDegToRad * std::sin(2.0 * nc::kPi * t / rudder_period_s);
    // A pitch-holding elevator (positive pitches the nose down) with a sinusoid on top, so that
    // heave and pitch are excited without the vehicle flying off in pitch.
    const double elevator =
        std::clamp(att(1) + 2.0 * nc::kDegToRad * std::sin(2.0 * nc::kPi * t / 23.0),
                   -15.0 * nc::kDegToRad, 15.0 * nc::kDegToRad);
    in.fin = {{rudder, rudder, elevator, elevator}};
    in.prop_speed = kPropSpeed;
    if (k % 10 == 0) {
      d.act_t.push_back(t0 + t);
      d.inputs.push_back(in);
      d.ahrs_t.push_back(t0 + t);
      d.attitude.push_back(Eigen::Vector3d(att(0), att(1), nc::wrapAngle(att(2))));
    }
    if (k % 20 == 0) {
      const Eigen::Matrix3d r_wb = nc::bodyToWorld(att(0), att(1), att(2));
      const Eigen::Vector3d c_b = r_wb.transpose() * Eigen::Vector3d(cur[0], cur[1], 0.0);
      d.dvl_t.push_back(t0 + t);
      d.dvl.push_back(Eigen::Vector3d(nu[0], nu[1], nu[2]) + c_b);
    }
    if (k % 100 == 0) {
      d.depth_t.push_back(t0 + t);
      d.depth.push_back(3.0);
    }
    // The commands are held over the step, as the identification assumes.
    auto deriv = [&](const double* x, const Eigen::Vector3d& a, double* xd, Eigen::Vector3d* ad) {
      const double a3[3] = {a(0), a(1), a(2)};
      nc::bodyAcceleration(model.geometry, model.coeffs.data(), a3, x, in, xd, cur);
      *ad = nc::bodyRatesToEulerRates(a(0), a(1)) * Eigen::Vector3d(x[3], x[4], x[5]);
    };
    double k1[6], k2[6], k3[6], k4[6], tmp[6];
    Eigen::Vector3d a1, a2, a3, a4;
    deriv(nu, att, k1, &a1);
    for (int i = 0; i < 6; ++i) tmp[i] = nu[i] + 0.5 * h * k1[i];
    deriv(tmp, att + 0.5 * h * a1, k2, &a2);
    for (int i = 0; i < 6; ++i) tmp[i] = nu[i] + 0.5 * h * k2[i];
    deriv(tmp, att + 0.5 * h * a2, k3, &a3);
    for (int i = 0; i < 6; ++i) tmp[i] = nu[i] + h * k3[i];
    deriv(tmp, att + h * a3, k4, &a4);
    for (int i = 0; i < 6; ++i) nu[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    att += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
  }
  return d;
}

IdentifyOptions quietOptions() {
  IdentifyOptions opt;
  opt.verbose = false;
  opt.threads = 1;
  return opt;
}

}  // namespace

TEST(IdentificationMulti, SimulatedDiveStaysLevelAndTurns) {
  // The sanity of the data the other tests rely on: the heading sweeps (so a current is
  // observable), pitch stays moderate.
  const IdentificationData d = simulate(truthModel(), Eigen::Vector2d(0.2, -0.1), 0.0, 180.0, "a");
  double max_pitch = 0.0, min_yaw = 1e9, max_yaw = -1e9;
  for (const auto& a : d.attitude) {
    max_pitch = std::max(max_pitch, std::abs(a(1)));
    min_yaw = std::min(min_yaw, a(2));
    max_yaw = std::max(max_yaw, a(2));
  }
  EXPECT_LT(max_pitch, 20.0 * nc::kDegToRad);
  EXPECT_GT(max_yaw - min_yaw, 90.0 * nc::kDegToRad);
}

TEST(IdentificationMulti, TwoDivesTwoCurrentsOneParameterSet) {
  const nc::VehicleModel truth = truthModel();
  const Eigen::Vector2d ca(0.20, -0.10), cb(-0.15, 0.25);
  const std::vector<IdentificationData> dives = {
      simulate(truth, ca, 1.5e9, 180.0, "dive_a"),
      simulate(truth, cb, 1.5e9 + 1e4, 180.0, "dive_b", 45.0)};
  IdentifyResult r;
  std::string err;
  ASSERT_TRUE(identify(dives, defaultIdentificationPrior(), quietOptions(), &r, &err)) << err;
  ASSERT_EQ(r.dives.size(), 2u);
  EXPECT_EQ(r.dives[0].name, "dive_a");
  EXPECT_EQ(r.dives[1].name, "dive_b");
  EXPECT_NEAR(r.dives[0].current(0), ca(0), 0.01);
  EXPECT_NEAR(r.dives[0].current(1), ca(1), 0.01);
  EXPECT_NEAR(r.dives[1].current(0), cb(0), 0.01);
  EXPECT_NEAR(r.dives[1].current(1), cb(1), 0.01);
  // The single-dive fields keep meaning the first dive.
  EXPECT_EQ(r.current, r.dives[0].current);
  EXPECT_DOUBLE_EQ(r.fit_end_t, r.dives[0].fit_end_t);
  // Per-dive entries: segments add up, each dive's fit ends at 75 % of its own record.
  EXPECT_EQ(r.dives[0].segments + r.dives[1].segments, r.segments);
  for (size_t k = 0; k < 2; ++k) {
    // 135 s of fit data in segments of 30 s (the default): four whole ones and the remainder.
    EXPECT_EQ(quietOptions().segment_s, 30.0);
    EXPECT_EQ(r.dives[k].segments, 5);
    const double t_first = dives[k].dvl_t.front(), t_last = dives[k].dvl_t.back();
    EXPECT_NEAR(r.dives[k].fit_end_t, t_first + 0.75 * (t_last - t_first), 1e-6);
    // Noise-free data from the model family: the fit is nearly exact.
    EXPECT_LT(r.dives[k].fit_dvl_rmse, 0.01);
    EXPECT_GT(r.dives[k].current_sigma(0), 0.0);
    EXPECT_LT(r.dives[k].current_sigma(0), 0.01);
  }
  // One parameter set that behaves like the truth: its cruise speed, which the moved drag and
  // thrust set, is the truth's, and the prior's is not (so the check can fail).
  const double u_truth = nc::steadySurgeSpeed(truth, kPropSpeed);
  const double u_prior = nc::steadySurgeSpeed(defaultIdentificationPrior(), kPropSpeed);
  const double u_id = nc::steadySurgeSpeed(r.model, kPropSpeed);
  ASSERT_GT(std::abs(u_prior - u_truth), 0.03);
  EXPECT_NEAR(u_id, u_truth, 0.01);
  // The covariance covers the free coefficients and is symmetric with a positive diagonal.
  ASSERT_GT(r.covariance.rows(), 0);
  EXPECT_EQ(r.covariance.rows(), static_cast<int>(r.covariance_index.size()));
  EXPECT_LT((r.covariance - r.covariance.transpose()).norm(), 1e-9 * r.covariance.norm());
  for (int i = 0; i < r.covariance.rows(); ++i) EXPECT_GE(r.covariance(i, i), 0.0);
}

TEST(IdentificationMulti, SameDiveTwiceGivesTheSameModel) {
  const nc::VehicleModel truth = truthModel();
  const IdentificationData a = simulate(truth, Eigen::Vector2d(0.1, 0.15), 1.5e9, 180.0, "a");
  IdentifyResult once, twice;
  std::string err;
  ASSERT_TRUE(identify(a, defaultIdentificationPrior(), quietOptions(), &once, &err)) << err;
  ASSERT_TRUE(identify(std::vector<IdentificationData>{a, a}, defaultIdentificationPrior(),
                       quietOptions(), &twice, &err))
      << err;
  ASSERT_EQ(once.dives.size(), 1u);
  ASSERT_EQ(twice.dives.size(), 2u);
  EXPECT_EQ(twice.segments, 2 * once.segments);
  for (const auto& d : twice.dives) {
    EXPECT_NEAR(d.current(0), once.current(0), 1e-3);
    EXPECT_NEAR(d.current(1), once.current(1), 1e-3);
  }
  // Twice the data against one prior moves weakly determined coefficients a little; what the
  // data fix (each within its own sigma) must not move.
  ASSERT_EQ(once.params.size(), twice.params.size());
  for (size_t i = 0; i < once.params.size(); ++i) {
    const auto& p = once.params[i];
    if (!p.free || p.sigma <= 0.0) continue;
    EXPECT_NEAR(twice.params[i].value, p.value, std::max(p.sigma, 1e-3 * std::abs(p.value)))
        << p.name;
  }
  EXPECT_NEAR(nc::steadySurgeSpeed(twice.model, kPropSpeed),
              nc::steadySurgeSpeed(once.model, kPropSpeed), 2e-3);
}

TEST(IdentificationMulti, ADiveWithoutDvlAmongSeveralIsNamed) {
  const nc::VehicleModel truth = truthModel();
  IdentificationData no_dvl = simulate(truth, Eigen::Vector2d::Zero(), 0.0, 60.0, "no_dvl_dive");
  no_dvl.dvl.clear();
  no_dvl.dvl_t.clear();
  const std::vector<IdentificationData> dives = {
      simulate(truth, Eigen::Vector2d::Zero(), 0.0, 180.0, "good"), no_dvl,
      simulate(truth, Eigen::Vector2d::Zero(), 0.0, 180.0, "good_too")};
  IdentifyResult r;
  std::string err;
  EXPECT_FALSE(identify(dives, defaultIdentificationPrior(), quietOptions(), &r, &err));
  EXPECT_NE(err.find("dive 2 of 3"), std::string::npos) << err;
  EXPECT_NE(err.find("no_dvl_dive"), std::string::npos) << err;
  EXPECT_NE(err.find("DVL"), std::string::npos) << err;
}

TEST(IdentificationMulti, ATooShortDiveIsNamed) {
  const nc::VehicleModel truth = truthModel();
  const std::vector<IdentificationData> dives = {
      simulate(truth, Eigen::Vector2d::Zero(), 0.0, 180.0, "long"),
      simulate(truth, Eigen::Vector2d::Zero(), 0.0, 30.0, "short")};
  IdentifyResult r;
  std::string err;
  EXPECT_FALSE(identify(dives, defaultIdentificationPrior(), quietOptions(), &r, &err));
  EXPECT_NE(err.find("dive 2 of 2 (short)"), std::string::npos) << err;
  EXPECT_NE(err.find("segments"), std::string::npos) << err;
}

TEST(IdentificationMulti, NoDivesIsAnError) {
  IdentifyResult r;
  std::string err;
  EXPECT_FALSE(identify(std::vector<IdentificationData>{}, defaultIdentificationPrior(),
                        quietOptions(), &r, &err));
  EXPECT_FALSE(err.empty());
}

TEST(IdentificationMulti, DiveFolderWithoutDvlSaysSo) {
  // The folder reader's side of the same input error: a dive read without its DVL.
  const std::string dir = makeDive("multi_no_dvl");
  Dive dive;
  std::string err;
  ASSERT_TRUE(readDive(dir, false, &dive, &err)) << err;
  IdentificationData d;
  EXPECT_FALSE(identificationDataFromDive(dive, &d, &err));
  EXPECT_NE(err.find("vehicle_dvl.csv"), std::string::npos) << err;
}
