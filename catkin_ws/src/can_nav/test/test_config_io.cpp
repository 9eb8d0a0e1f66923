#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "can_nav/config_io.h"

using namespace can_nav;

namespace {
std::string tmpPath(const std::string& name) {
  return std::string(::testing::TempDir()) + "/" + name;
}
}  // namespace

TEST(ConfigIo, ShippedModelFileLoads) {
  core::VehicleModel m;
  std::string err;
  ASSERT_TRUE(
      loadVehicleModel(std::string(CAN_NAV_CONFIG_DIR) + "/remus_prior_model.yaml", &m, &err))
      << err;
  EXPECT_EQ(m.geometry.fins.size(), 4u);
  EXPECT_EQ(m.validate(), "");
}

TEST(ConfigIo, ModelRoundTrip) {
  const core::VehicleModel m = core::defaultRemusModel();
  std::string err;
  const std::string path = tmpPath("model_roundtrip.yaml");
  ASSERT_TRUE(saveVehicleModel(path, m, "test", &err)) << err;
  core::VehicleModel back;
  ASSERT_TRUE(loadVehicleModel(path, &back, &err)) << err;
  for (int i = 0; i < core::kNumCoeffs; ++i)
    EXPECT_NEAR(back.coeffs[i], m.coeffs[i], 1e-9 * (1 + std::abs(m.coeffs[i])));
  ASSERT_EQ(back.geometry.fins.size(), m.geometry.fins.size());
  EXPECT_NEAR(back.geometry.fins[0].roll_position, m.geometry.fins[0].roll_position, 1e-9);
}

TEST(ConfigIo, FinNamesWithYamlSyntaxReadBack) {
  // Found by the nav_model fuzz target: names were written unquoted into a flow map, so one
  // holding a comma or a colon gave a file that did not load, or loaded other fins.
  core::VehicleModel m = core::defaultRemusModel();
  const std::vector<std::string> names = {"top, rudder", "bottom: b", "port #2", "[stbd]"};
  for (size_t i = 0; i < names.size() && i < m.geometry.fins.size(); ++i)
    m.geometry.fins[i].name = names[i];
  std::string err;
  const std::string path = tmpPath("model_quoted_names.yaml");
  ASSERT_TRUE(saveVehicleModel(path, m, "test", &err)) << err;
  core::VehicleModel back;
  ASSERT_TRUE(loadVehicleModel(path, &back, &err)) << err;
  ASSERT_EQ(back.geometry.fins.size(), m.geometry.fins.size());
  for (size_t i = 0; i < m.geometry.fins.size(); ++i)
    EXPECT_EQ(back.geometry.fins[i].name, m.geometry.fins[i].name);
}

TEST(ConfigIo, ANanParameterIsRefusedByName) {
  // Found by the nav_params fuzz target: validate() does not bound every key, and a NaN
  // gate_soft silently turned the soft band off (nis <= NaN is false).
  core::NavParams p;
  std::string err;
  EXPECT_FALSE(loadNavParamsFromYaml("{gate_soft: .nan}", "~nav", &p, &err));
  EXPECT_NE(err.find("gate_soft"), std::string::npos) << err;
  EXPECT_FALSE(loadNavParamsFromYaml("{sigma_sound_speed_constant: .nan}", "~nav", &p, &err));
  EXPECT_NE(err.find("sigma_sound_speed_constant"), std::string::npos) << err;
  EXPECT_TRUE(loadNavParamsFromYaml("{gate_soft: 16.0}", "~nav", &p, &err)) << err;
}

TEST(ConfigIo, RpmUnitIsConverted) {
  std::string err;
  const std::string path = tmpPath("model_rpm.yaml");
  ASSERT_TRUE(saveVehicleModel(path, core::defaultRemusModel(), "t", &err));
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string from = "propeller_speed_unit: rad_s";
  text.replace(text.find(from), from.size(), "propeller_speed_unit: rpm");
  std::ofstream(path) << text;
  core::VehicleModel m;
  ASSERT_TRUE(loadVehicleModel(path, &m, &err)) << err;
  const double k = 60.0 / (2.0 * core::kPi);
  EXPECT_NEAR(m.coeffs[core::kThrust], core::defaultRemusModel().coeffs[core::kThrust] * k * k,
              1e-9 * m.coeffs[core::kThrust]);
}

TEST(ConfigIo, MissingCoefficientFailsWithItsName) {
  const std::string path = tmpPath("model_missing.yaml");
  std::ofstream(path)
      << "propeller_speed_unit: rad_s\ngeometry: {rho_kg_m3: 1025, fin_area_m2: 0.1, "
         "fin_stall_angle_deg: 20, fins: []}\ncoefficients: {m_11: 1}\n";
  core::VehicleModel m;
  std::string err;
  EXPECT_FALSE(loadVehicleModel(path, &m, &err));
  EXPECT_NE(err.find("m_22"), std::string::npos) << err;
  EXPECT_FALSE(loadVehicleModel(tmpPath("does_not_exist.yaml"), &m, &err));
}

TEST(ConfigIo, NavParamsOverlayAndTypos) {
  const std::string path = tmpPath("nav.yaml");
  std::ofstream(path) << "estimator: can_kin_dvl\nsigma_range: 2.5\ntol_slots: [5, 10]\n";
  core::NavParams p;
  std::string err;
  ASSERT_TRUE(loadNavParams(path, &p, &err)) << err;
  EXPECT_EQ(p.variant, core::Variant::kCanKinDvl);
  EXPECT_TRUE(p.use_dvl);
  EXPECT_FALSE(p.dynamic_model);
  EXPECT_DOUBLE_EQ(p.sigma_range, 2.5);
  EXPECT_EQ(p.tol_slots.size(), 2u);
  std::ofstream(path) << "sigma_rnage: 2.5\n";
  EXPECT_FALSE(loadNavParams(path, &p, &err));
  EXPECT_NE(err.find("sigma_rnage"), std::string::npos);
  std::ofstream(path) << "sigma_range: -1\n";
  EXPECT_FALSE(loadNavParams(path, &p, &err));
}

TEST(ConfigIo, ShippedDefaultsFileMatchesTheCodeDefaults) {
  // The commented defaults file is documentation users copy; it must say what the code does.
  core::NavParams from_file;
  std::string err;
  ASSERT_TRUE(
      loadNavParams(std::string(CAN_NAV_CONFIG_DIR) + "/nav_default.yaml", &from_file, &err))
      << err;
  core::NavParams code;
  code.applyVariant(core::Variant::kCanDyn);
  EXPECT_EQ(diffNavParams(from_file, code), "");
  code.sigma_range = 3.0;
  EXPECT_NE(diffNavParams(from_file, code).find("sigma_range"), std::string::npos);
}

TEST(ConfigIo, NavParamsFromYamlTextNameTheSource) {
  core::NavParams p;
  std::string err;
  ASSERT_TRUE(loadNavParamsFromYaml("{estimator: can_kin, sigma_range: 2.0}", "~nav", &p, &err))
      << err;
  EXPECT_EQ(p.variant, core::Variant::kCanKin);
  EXPECT_DOUBLE_EQ(p.sigma_range, 2.0);
  EXPECT_FALSE(loadNavParamsFromYaml("{sigma_rnage: 2.0}", "~nav", &p, &err));
  EXPECT_EQ(err.rfind("~nav: ", 0), 0u) << err;
}

TEST(ConfigIo, CurrentHypothesesParseAndValidate) {
  core::NavParams p;
  p.applyVariant(core::Variant::kCanDyn);
  EXPECT_EQ(p.current_hypotheses.size(), 3u);  // the variant's bank
  std::string err;
  ASSERT_TRUE(loadNavParamsFromYaml(
      "{current_hypotheses: [steady, none], current_hypothesis_weights: [3, 1]}", "t", &p, &err))
      << err;
  ASSERT_EQ(p.current_hypotheses.size(), 2u);
  EXPECT_EQ(p.current_hypotheses[0], core::CurrentHypothesis::kSteady);
  EXPECT_EQ(p.current_hypotheses[1], core::CurrentHypothesis::kNone);
  EXPECT_NE(diffNavParams(p, core::NavParams()).find("current_hypotheses"), std::string::npos);
  const core::NavParams none = p.forHypothesis(core::CurrentHypothesis::kNone);
  EXPECT_FALSE(none.estimate_current);
  EXPECT_TRUE(none.current_hypotheses.empty());  // a member is one filter, not a bank again
  const core::NavParams steady = p.forHypothesis(core::CurrentHypothesis::kSteady);
  EXPECT_TRUE(steady.estimate_current);
  EXPECT_FALSE(steady.estimate_current_rate);
  EXPECT_TRUE(p.forHypothesis(core::CurrentHypothesis::kChanging).estimate_current_rate);
  // Each mistake is refused with its name.
  const char* bad[][2] = {
      {"{current_hypotheses: [steady, tidal]}", "tidal"},
      {"{current_hypotheses: [steady, steady]}", "twice"},
      {"{current_hypotheses: [steady, none], current_hypothesis_weights: [1]}", "one weight"},
      {"{current_hypotheses: [steady, none], current_hypothesis_weights: [1, 0]}", "> 0"},
      {"{hypothesis_switch: 0.5}", "hypothesis_switch"},
  };
  for (const auto& b : bad) {
    core::NavParams q;
    EXPECT_FALSE(loadNavParamsFromYaml(b[0], "t", &q, &err)) << b[0];
    EXPECT_NE(err.find(b[1]), std::string::npos) << b[0] << ": " << err;
  }
}

TEST(ConfigIo, LaunchOverlayFormAndTheShippedOverlaysLoad) {
  core::NavParams p;
  std::string err;
  ASSERT_TRUE(loadNavParamsFromYaml("{nav: {sigma_range: 2.0}}", "t", &p, &err)) << err;
  EXPECT_DOUBLE_EQ(p.sigma_range, 2.0);
  // Node keys beside `nav:` are not the filter's: refused, not silently ignored.
  EXPECT_FALSE(
      loadNavParamsFromYaml("{nav: {sigma_range: 2.0}, publish_tf: false}", "t", &p, &err));
  EXPECT_NE(err.find("nav:"), std::string::npos) << err;
  EXPECT_FALSE(loadNavParamsFromYaml("{nav: {sigma_rnage: 2.0}}", "t", &p, &err));
  for (const char* f : {"nav_prior_model.yaml"}) {
    core::NavParams q;
    q.applyVariant(core::Variant::kCanDyn);
    EXPECT_TRUE(loadNavParams(std::string(CAN_NAV_CONFIG_DIR) + "/" + f, &q, &err)) << f << err;
  }
  core::NavParams prior;
  prior.applyVariant(core::Variant::kCanDyn);
  ASSERT_TRUE(
      loadNavParams(std::string(CAN_NAV_CONFIG_DIR) + "/nav_prior_model.yaml", &prior, &err));
  EXPECT_DOUBLE_EQ(prior.q_accel_linear, 0.01);
  EXPECT_DOUBLE_EQ(prior.q_ship_accel, 0.3);
}

// The keys carry their unit; a file written before that still loads, each old name reported
// once and naming the new one, and the old name wins when a file has both (it is the user's).
TEST(ConfigIo, OldKeyNamesStillLoadWithAWarning) {
  core::NavParams p;
  std::string err;
  std::vector<std::string> warnings;
  ASSERT_TRUE(loadNavParamsFromYaml("{sigma_range_m: 2.0, tdma_cycle_s: 20.0, tol_slots_s: [1.0]}",
                                    "new.yaml", &p, &err, true, &warnings))
      << err;
  EXPECT_DOUBLE_EQ(p.sigma_range, 2.0);
  EXPECT_DOUBLE_EQ(p.tdma_cycle, 20.0);
  EXPECT_TRUE(warnings.empty());

  core::NavParams q;
  ASSERT_TRUE(loadNavParamsFromYaml(
      "{sigma_range: 3.0, max_input_delay: 4.0, tol_slots: [2.0, 7.0], sigma_depth_m: 0.2}",
      "old.yaml", &q, &err, true, &warnings))
      << err;
  EXPECT_DOUBLE_EQ(q.sigma_range, 3.0);
  EXPECT_DOUBLE_EQ(q.max_input_delay, 4.0);
  ASSERT_EQ(q.tol_slots.size(), 2u);
  EXPECT_DOUBLE_EQ(q.sigma_depth, 0.2);
  ASSERT_EQ(warnings.size(), 3u);
  EXPECT_NE(warnings[0].find("old.yaml"), std::string::npos) << warnings[0];
  bool named = false;
  for (const std::string& w : warnings)
    named |= w.find("'sigma_range' is now 'sigma_range_m'") != std::string::npos;
  EXPECT_TRUE(named);

  core::NavParams both;
  warnings.clear();
  ASSERT_TRUE(loadNavParamsFromYaml("{sigma_range_m: 1.5, sigma_range: 4.0}", "both.yaml", &both,
                                    &err, true, &warnings));
  EXPECT_DOUBLE_EQ(both.sigma_range, 4.0);
  EXPECT_EQ(warnings.size(), 1u);
  // The shipped files use the new names only.
  core::NavParams shipped;
  warnings.clear();
  ASSERT_TRUE(loadNavParams(std::string(CAN_NAV_CONFIG_DIR) + "/nav_default.yaml", &shipped, &err,
                            true, &warnings))
      << err;
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  ASSERT_TRUE(loadNavParams(std::string(CAN_NAV_CONFIG_DIR) + "/nav_prior_model.yaml", &shipped,
                            &err, true, &warnings))
      << err;
  EXPECT_TRUE(warnings.empty()) << warnings.front();
}
