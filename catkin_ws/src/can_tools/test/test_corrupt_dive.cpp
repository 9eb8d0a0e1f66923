// A dive with corrupt rows through the evaluate and identify programs, and identify's
// determinism, on a short copy of lawnmower_a (its first kSeconds, rows copied byte for byte).
//
// The independent expectation for a skipped row: the run equals the run on the same dive
// without that row (the clean copy), byte for byte for evaluate's outputs and coefficient for
// coefficient for identify's model. --strict refuses the dive at the first corrupt row.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "benchmark_dives.h"
#include "can_nav/config_io.h"
#include "can_tools/dataset.h"
#include "can_tools/identification.h"
#include "dive_copy.h"

using namespace can_tools;
namespace nc = can_nav::core;

namespace {

constexpr double kSeconds = 240.0;  // long enough for a turn and more than 10 segments

// Inserts `text` after line `after` (1 = the header) of a file; it becomes line after + 1.
void insertAfter(const std::string& path, size_t after, const std::string& text) {
  std::vector<std::string> ls = lines(path);
  ASSERT_LT(after, ls.size());
  ls.insert(ls.begin() + after, text);
  writeLines(path, ls);
}

// Field `i` of line `n` (1 = the header) of a file.
std::string field(const std::string& path, size_t n, int i) {
  std::stringstream s(lines(path).at(n - 1));
  std::string f;
  for (int k = 0; k <= i; ++k) std::getline(s, f, ',');
  return f;
}

class CorruptDive : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // A folder of its own: several worktrees may run this test at once.
    std::string pattern = std::string(::testing::TempDir()) + "/corrupt_dive_XXXXXX";
    if (!::mkdtemp(&pattern[0])) {
      ADD_FAILURE() << "cannot create " << pattern;
      return;
    }
    const std::string tmp = pattern;
    clean_ = tmp + "/clean";
    corrupt_ = tmp + "/corrupt";
    tmp_ = tmp;
    const std::string src = benchmarkDive("lawnmower_a");
    ok_ = truncatedCopy(src, clean_, kSeconds) && truncatedCopy(src, corrupt_, kSeconds);
    if (!ok_) return;
    // One corrupt row of each kind, each inserted into a copy of the clean files.
    const std::string c = corrupt_ + "/";
    // actuators line 51: too few columns
    insertAfter(c + "vehicle_actuators.csv", 50,
                field(c + "vehicle_actuators.csv", 50, 0) + ",0,0");
    // AHRS line 201: a NaN pitch, at a time between its neighbours
    const double t_ahrs = std::strtod(field(c + "vehicle_ahrs.csv", 200, 0).c_str(), nullptr);
    insertAfter(c + "vehicle_ahrs.csv", 200, std::to_string(t_ahrs + 0.1) + ",30.0,nan,0.0");
    // depth line 301: a duplicate time with another depth
    insertAfter(c + "vehicle_depth.csv", 300, field(c + "vehicle_depth.csv", 300, 0) + ",9.9");
    // DVL line 401: time going backwards (the time of line 10)
    insertAfter(c + "vehicle_dvl.csv", 400,
                field(c + "vehicle_dvl.csv", 10, 0) + ",1.3,0.0,0.0,10.0");
    // owtt line 4: not numbers
    insertAfter(c + "owtt.csv", 3, "toa,tol,src,dest,travel_time_s,lat,lon,depth,rate");
  }

  static void TearDownTestSuite() {
    // Kept when a test failed, for a look at the programs' logs and outputs.
    const ::testing::TestSuite* suite = ::testing::UnitTest::GetInstance()->current_test_suite();
    if (!tmp_.empty() && suite && !suite->Failed() &&
        std::system(("rm -rf '" + tmp_ + "'").c_str()) != 0)
      std::cerr << "cannot remove " << tmp_ << "\n";
  }

  static std::string clean_, corrupt_, tmp_;
  static bool ok_;
};

std::string CorruptDive::clean_, CorruptDive::corrupt_, CorruptDive::tmp_;
bool CorruptDive::ok_ = false;

IdentificationData identificationData(const std::string& dir, double* prop_diameter) {
  Dive d;
  std::string err;
  EXPECT_TRUE(readDive(dir, true, &d, &err)) << err;
  IdentificationData data;
  EXPECT_TRUE(identificationDataFromDive(d, &data, &err)) << err;
  *prop_diameter = d.meta.prop_diameter_m;
  return data;
}

}  // namespace

TEST_F(CorruptDive, ReadSkipsExactlyTheInsertedRows) {
  ASSERT_TRUE(ok_);
  Dive clean, corrupt;
  std::vector<SkippedRows> skipped;
  std::string err;
  ASSERT_TRUE(readDive(clean_, true, ReadOptions(), &clean, &skipped, &err)) << err;
  EXPECT_TRUE(skipped.empty());
  ASSERT_TRUE(readDive(corrupt_, true, ReadOptions(), &corrupt, &skipped, &err)) << err;
  ASSERT_EQ(skipped.size(), 5u);
  // In the order readDive reads the files: actuators, AHRS, depth, ..., owtt, DVL.
  const size_t lines_expected[5] = {51, 201, 301, 4, 401};
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(skipped[i].skipped, 1u) << skipped[i].describe();
    EXPECT_EQ(skipped[i].first_line, lines_expected[i]) << skipped[i].describe();
  }
  EXPECT_EQ(skipped[0].wrong_fields, 1u);
  EXPECT_EQ(skipped[1].not_finite, 1u);
  EXPECT_EQ(skipped[2].time_order, 1u);
  EXPECT_EQ(skipped[3].not_a_number, 1u);
  EXPECT_EQ(skipped[4].time_order, 1u);
  // What remains is the clean dive.
  EXPECT_EQ(corrupt.actuators.data, clean.actuators.data);
  EXPECT_EQ(corrupt.ahrs.data, clean.ahrs.data);
  EXPECT_EQ(corrupt.depth.data, clean.depth.data);
  EXPECT_EQ(corrupt.dvl.data, clean.dvl.data);
  EXPECT_EQ(corrupt.owtt.data, clean.owtt.data);
}

// can_dyn without --model flies the built-in prior with the prior's filter overlay, as
// can_nav.launch does: the same bytes as naming the overlay, and it says so.
TEST_F(CorruptDive, EvaluateWithoutAModelUsesThePriorOverlay) {
  ASSERT_TRUE(ok_);
  const std::string exe = CAN_TOOLS_EVALUATE;
  const std::string overlay = std::string(CAN_NAV_CONFIG_DIR) + "/nav_prior_model.yaml";
  const std::string args = " --dataset " + clean_ + " --estimator can_dyn --no-figures --out ";
  const Process plain = runProcess(exe + args + tmp_ + "/prior_plain", tmp_ + "/prior_plain_log");
  ASSERT_EQ(plain.rc, 0) << plain.err;
  EXPECT_NE(plain.err.find("with its filter overlay"), std::string::npos) << plain.err;
  EXPECT_NE(plain.err.find("nav_prior_model.yaml"), std::string::npos) << plain.err;
  const Process named =
      runProcess(exe + args + tmp_ + "/prior_named --config " + overlay, tmp_ + "/prior_named_log");
  ASSERT_EQ(named.rc, 0) << named.err;
  const std::string a = slurp(tmp_ + "/prior_plain/estimate.csv");
  EXPECT_FALSE(a.empty());
  EXPECT_TRUE(a == slurp(tmp_ + "/prior_named/estimate.csv"));
  // One filter, as the overlay says (current_hypotheses: []): no bank weights in state.csv.
  EXPECT_EQ(lines(tmp_ + "/prior_plain/state.csv").at(0).find("weight_"), std::string::npos);
}

TEST_F(CorruptDive, EvaluateSkipsAndWarnsStrictRefuses) {
  ASSERT_TRUE(ok_);
  const std::string exe = CAN_TOOLS_EVALUATE;
  const std::string args = " --estimator can_kin_dvl --no-figures --out ";
  const Process clean = runProcess(exe + " --dataset " + clean_ + args + tmp_ + "/eval_clean",
                                   tmp_ + "/eval_clean_log");
  ASSERT_EQ(clean.rc, 0) << clean.err;
  EXPECT_EQ(clean.err.find("warning"), std::string::npos) << clean.err;
  const Process lenient = runProcess(exe + " --dataset " + corrupt_ + args + tmp_ + "/eval_corrupt",
                                     tmp_ + "/eval_corrupt_log");
  ASSERT_EQ(lenient.rc, 0) << lenient.err;
  // One warning per file, with the count, the first bad line and why.
  EXPECT_NE(lenient.err.find("evaluate: warning: " + corrupt_ + "/vehicle_ahrs.csv: skipped 1 of"),
            std::string::npos)
      << lenient.err;
  EXPECT_NE(lenient.err.find("first at line 201: column 'pitch_deg' is not a finite number"),
            std::string::npos)
      << lenient.err;
  EXPECT_NE(lenient.err.find("first at line 301: duplicate time"), std::string::npos)
      << lenient.err;
  EXPECT_NE(lenient.err.find("first at line 401: time goes backwards"), std::string::npos)
      << lenient.err;
  EXPECT_NE(lenient.err.find("vehicle_actuators.csv: skipped 1 of"), std::string::npos)
      << lenient.err;
  EXPECT_NE(lenient.err.find("owtt.csv: skipped 1 of"), std::string::npos) << lenient.err;
  // Skipping a row is as if it had never been logged.
  for (const char* f : {"estimate.csv", "innovations.csv", "state.csv", "error.csv"}) {
    const std::string a = slurp(tmp_ + "/eval_clean/" + f), b = slurp(tmp_ + "/eval_corrupt/" + f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_TRUE(a == b) << f << " differs from the clean dive's";
  }
  EXPECT_TRUE(finiteCsv(tmp_ + "/eval_corrupt/estimate.csv"));

  const Process strict =
      runProcess(exe + " --strict --dataset " + corrupt_ + args + tmp_ + "/eval_strict",
                 tmp_ + "/eval_strict_log");
  EXPECT_EQ(strict.rc, 1) << strict.err;
  EXPECT_NE(strict.err.find("vehicle_actuators.csv:51: expected 6 columns"), std::string::npos)
      << strict.err;
  EXPECT_FALSE(fileExists(tmp_ + "/eval_strict/estimate.csv"));
  // --strict on a clean dive changes nothing.
  const Process strict_clean =
      runProcess(exe + " --strict --dataset " + clean_ + args + tmp_ + "/eval_strict_clean",
                 tmp_ + "/eval_strict_clean_log");
  ASSERT_EQ(strict_clean.rc, 0) << strict_clean.err;
  EXPECT_TRUE(slurp(tmp_ + "/eval_strict_clean/estimate.csv") ==
              slurp(tmp_ + "/eval_clean/estimate.csv"));
}

TEST_F(CorruptDive, IdentifyTwiceGivesTheSameModel) {
  ASSERT_TRUE(ok_);
  double diameter = 0.0;
  const IdentificationData data = identificationData(clean_, &diameter);
  IdentifyOptions opt;  // identify's defaults, as the program runs them, but one solver thread:
  // with two, Ceres sums the residual blocks' contributions in the order the threads finish, and
  // two runs agree to about 1e-11 relative, not to the bit (the next test checks that bound).
  opt.threads = 1;
  opt.verbose = false;
  opt.prop_diameter_m = diameter;
  const nc::VehicleModel prior = defaultIdentificationPrior();
  IdentifyResult a, b;
  std::string err;
  ASSERT_TRUE(identify(data, prior, opt, &a, &err)) << err;
  ASSERT_TRUE(identify(data, prior, opt, &b, &err)) << err;
  // A real fit, not two copies of the prior.
  EXPECT_GE(a.segments, 5);  // 180 s of fit data in 30 s segments
  EXPECT_GE(a.iterations, 2);
  EXPECT_LT(a.final_cost, 0.7 * a.initial_cost);
  double moved = 0.0;
  for (int i = 0; i < nc::kNumCoeffs; ++i)
    moved = std::max(moved, std::abs(a.model.coeffs[i] - prior.coeffs[i]) /
                                std::max(1e-9, std::abs(prior.coeffs[i])));
  EXPECT_GT(moved, 0.05);
  // The same, to the last bit.
  EXPECT_EQ(a.segments, b.segments);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.initial_cost, b.initial_cost);
  EXPECT_EQ(a.final_cost, b.final_cost);
  for (int i = 0; i < nc::kNumCoeffs; ++i) EXPECT_EQ(a.model.coeffs[i], b.model.coeffs[i]) << i;
  EXPECT_EQ(a.current, b.current);
  EXPECT_EQ(a.fit_dvl_rmse, b.fit_dvl_rmse);
  ASSERT_EQ(a.covariance.rows(), b.covariance.rows());
  EXPECT_GT(a.covariance.rows(), 0);
  EXPECT_TRUE(a.covariance == b.covariance);
  ASSERT_EQ(a.params.size(), b.params.size());
  for (size_t i = 0; i < a.params.size(); ++i) EXPECT_EQ(a.params[i].sigma, b.params[i].sigma);
}

TEST_F(CorruptDive, IdentifySkipsAndWarnsStrictRefuses) {
  ASSERT_TRUE(ok_);
  // The reference: the library on the clean copy (one thread: reproducible to the bit).
  double diameter = 0.0;
  const IdentificationData data = identificationData(clean_, &diameter);
  IdentifyOptions opt;
  opt.threads = 1;
  opt.verbose = false;
  opt.prop_diameter_m = diameter;  // what the program takes from meta.json
  IdentifyResult ref;
  std::string err;
  ASSERT_TRUE(identify(data, defaultIdentificationPrior(), opt, &ref, &err)) << err;

  // The program (two solver threads) on the corrupt copy: warns, and fits the clean copy's
  // model: to 1e-8 relative, the model file's 10 digits and the threads' rounding.
  const std::string exe = CAN_TOOLS_IDENTIFY;
  const std::string out = tmp_ + "/id_corrupt.yaml";
  const Process lenient = runProcess(exe + " --quiet --dataset " + corrupt_ + " --out " + out,
                                     tmp_ + "/id_corrupt_log");
  ASSERT_EQ(lenient.rc, 0) << lenient.err;
  EXPECT_NE(lenient.err.find("identify: warning: " + corrupt_ + "/vehicle_dvl.csv: skipped 1 of"),
            std::string::npos)
      << lenient.err;
  EXPECT_NE(lenient.err.find("first at line 401: time goes backwards"), std::string::npos)
      << lenient.err;
  EXPECT_NE(lenient.err.find("identify: warning: " + corrupt_ + "/vehicle_ahrs.csv"),
            std::string::npos)
      << lenient.err;
  nc::VehicleModel from_cli;
  ASSERT_TRUE(can_nav::loadVehicleModel(out, &from_cli, &err)) << err;
  for (int i = 0; i < nc::kNumCoeffs; ++i) {
    EXPECT_NEAR(from_cli.coeffs[i], ref.model.coeffs[i],
                1e-8 * std::abs(ref.model.coeffs[i]) + 1e-15)
        << nc::coeffNames()[i];
  }

  const Process strict = runProcess(
      exe + " --quiet --strict --dataset " + corrupt_ + " --out " + tmp_ + "/id_strict.yaml",
      tmp_ + "/id_strict_log");
  EXPECT_EQ(strict.rc, 1) << strict.err;
  EXPECT_NE(strict.err.find("dive 1 of 1 (" + corrupt_ + "): " + corrupt_ +
                            "/vehicle_actuators.csv:51: expected 6 columns"),
            std::string::npos)
      << strict.err;
}
