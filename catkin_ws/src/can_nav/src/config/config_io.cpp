#include "can_nav/config_io.h"

#include <cmath>
#include <fstream>
#include <functional>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "can_nav/core/geometry.h"

namespace can_nav {
namespace {

constexpr double kRpmPerRadS = 60.0 / (2.0 * core::kPi);

bool readDouble(const YAML::Node& node, const std::string& key, double* out, std::string* error) {
  const YAML::Node v = node[key];
  if (!v) {
    *error = "missing key '" + key + "'";
    return false;
  }
  try {
    *out = v.as<double>();
  } catch (const YAML::Exception&) {
    *error = "key '" + key + "' is not a number";
    return false;
  }
  if (!std::isfinite(*out)) {
    *error = "key '" + key + "' is not finite";
    return false;
  }
  return true;
}

}  // namespace

bool loadVehicleModel(const std::string& path, core::VehicleModel* model, std::string* error) {
  std::string err;
  try {
    const YAML::Node root = YAML::LoadFile(path);
    core::VehicleModel m;
    const YAML::Node geo = root["geometry"];
    const YAML::Node co = root["coefficients"];
    if (!geo || !co) {
      *error = path + ": needs 'geometry' and 'coefficients' sections";
      return false;
    }
    double stall_deg = 0.0;
    if (!readDouble(geo, "rho_kg_m3", &m.geometry.rho, &err) ||
        !readDouble(geo, "fin_area_m2", &m.geometry.fin_area, &err) ||
        !readDouble(geo, "fin_stall_angle_deg", &stall_deg, &err)) {
      *error = path + ": geometry: " + err;
      return false;
    }
    m.geometry.fin_stall_angle = stall_deg * core::kDegToRad;
    if (geo["thrust_inflow"]) {
      const std::string inflow = geo["thrust_inflow"].as<std::string>();
      if (inflow != "water" && inflow != "ground") {
        *error = path + ": geometry: thrust_inflow must be 'water' or 'ground'";
        return false;
      }
      m.geometry.thrust_inflow_over_ground = (inflow == "ground");
    }
    const YAML::Node fins = geo["fins"];
    if (!fins || !fins.IsSequence()) {
      *error = path + ": geometry: 'fins' must be a list";
      return false;
    }
    for (const auto& f : fins) {
      core::FinGeometry fin;
      fin.name = f["name"] ? f["name"].as<std::string>() : "fin";
      const YAML::Node pos = f["position_m"];
      if (!pos || !pos.IsSequence() || pos.size() != 3) {
        *error = path + ": fin " + fin.name + ": position_m must be [x, y, z]";
        return false;
      }
      for (int i = 0; i < 3; ++i) fin.position_b(i) = pos[i].as<double>();
      double roll_deg = 0.0;
      if (!readDouble(f, "roll_position_deg", &roll_deg, &err) ||
          !readDouble(f, "sign", &fin.sign, &err)) {
        *error = path + ": fin " + fin.name + ": " + err;
        return false;
      }
      fin.roll_position = roll_deg * core::kDegToRad;
      m.geometry.fins.push_back(fin);
    }
    const auto& names = core::coeffNames();
    for (int i = 0; i < core::kNumCoeffs; ++i) {
      if (!readDouble(co, names[i], &m.coeffs[i], &err)) {
        *error = path + ": coefficients: " + err;
        return false;
      }
    }
    const std::string unit =
        root["propeller_speed_unit"] ? root["propeller_speed_unit"].as<std::string>() : "";
    if (unit == "rpm") {
      m.coeffs[core::kThrust] *= kRpmPerRadS * kRpmPerRadS;
      m.coeffs[core::kThrustAdvance] *= kRpmPerRadS;
    } else if (unit != "rad_s") {
      *error = path + ": propeller_speed_unit must be 'rpm' or 'rad_s'";
      return false;
    }
    const std::string why = m.validate();
    if (!why.empty()) {
      *error = path + ": " + why;
      return false;
    }
    *model = m;
    return true;
  } catch (const YAML::Exception& e) {
    *error = path + ": " + e.what();
    return false;
  }
}

bool saveVehicleModel(const std::string& path, const core::VehicleModel& model,
                      const std::string& comment, std::string* error) {
  std::ofstream out(path);
  if (!out) {
    *error = "cannot write " + path;
    return false;
  }
  out << std::setprecision(10);
  out << "# CAN-DYN vehicle model (can_nav). " << comment << "\n";
  out << "# Body frame FRD, origin at the reference point of cg/cb/fin positions. Sign\n"
         "# convention: M nu_dot + C nu + D nu + g = tau, so drag coefficients are >= 0.\n";
  out << "format_version: 1\n";
  out << "propeller_speed_unit: rad_s   # thrust_coeff in N/(rad/s)^2, advance in "
         "N/((rad/s)(m/s))\n";
  out << "geometry:\n";
  out << "  rho_kg_m3: " << model.geometry.rho << "\n";
  out << "  fin_area_m2: " << model.geometry.fin_area << "\n";
  out << "  fin_stall_angle_deg: " << model.geometry.fin_stall_angle * core::kRadToDeg
      << "   # smooth saturation of the angle of attack\n";
  out << "  thrust_inflow: " << (model.geometry.thrust_inflow_over_ground ? "ground" : "water")
      << "   # propeller advance speed: water (real propellers) or ground (the benchmark "
         "simulator's)\n";
  out << "  # roll_position_deg: span axis (0 stbd, 90 bottom, 180 port, -90 top); sign maps the\n"
         "  # command so that +rudder turns to starboard and +elevator pitches nose down.\n";
  out << "  fins:\n";
  for (const auto& f : model.geometry.fins) {
    // Quoted and escaped: a name with YAML syntax in it (", : # [ ] { }") must read back.
    YAML::Emitter name;
    name << YAML::DoubleQuoted << f.name;
    out << "    - {name: " << name.c_str() << ", position_m: [" << f.position_b(0) << ", "
        << f.position_b(1) << ", " << f.position_b(2)
        << "], roll_position_deg: " << f.roll_position * core::kRadToDeg << ", sign: " << f.sign
        << "}\n";
  }
  out << "coefficients:\n";
  const auto& names = core::coeffNames();
  const char* notes[core::kNumCoeffs] = {"kg",
                                         "kg",
                                         "kg",
                                         "kg m^2",
                                         "kg m^2",
                                         "kg m^2",
                                         "kg/m",
                                         "kg/m",
                                         "kg/m",
                                         "kg m^2/rad^2",
                                         "kg m^2/rad^2",
                                         "kg m^2/rad^2",
                                         "kg/s",
                                         "kg/s",
                                         "kg/s",
                                         "kg m^2/(s rad)",
                                         "kg m^2/(s rad)",
                                         "kg m^2/(s rad)",
                                         "fin C_L per rad",
                                         "fin C_D at alpha = 0",
                                         "fin C_D growth per rad^2",
                                         "N/(rad/s)^2: thrust = beta w|w|",
                                         "N/((rad/s)(m/s)): thrust loss - k u |w|",
                                         "N, W = m g",
                                         "N, B = rho g V",
                                         "m",
                                         "m",
                                         "m",
                                         "m",
                                         "m",
                                         "m"};
  for (int i = 0; i < core::kNumCoeffs; ++i) {
    out << "  " << names[i] << ": " << model.coeffs[i] << "   # " << notes[i] << "\n";
  }
  if (!out) {
    *error = "write failed: " + path;
    return false;
  }
  return true;
}

namespace {

struct ParamFields {
  std::map<std::string, double*> doubles;
  std::map<std::string, bool*> bools;
  std::map<std::string, int*> ints;
};

// Every NavParams key a file may set, bound to the fields of p.
ParamFields paramFields(core::NavParams& p) {
  ParamFields f;
  f.doubles = {
      {"rk4_step_s", &p.rk4_step},
      {"q_accel_linear", &p.q_accel_linear},
      {"q_accel_lateral", &p.q_accel_lateral},
      {"q_accel_angular", &p.q_accel_angular},
      {"q_position", &p.q_position},
      {"q_attitude", &p.q_attitude},
      {"q_ship_accel", &p.q_ship_accel},
      {"q_ship_position", &p.q_ship_position},
      {"q_ship_accel_straight", &p.q_ship_accel_straight},
      {"q_ship_accel_manoeuvre", &p.q_ship_accel_manoeuvre},
      {"ship_manoeuvre_gate", &p.ship_manoeuvre_gate},
      {"ship_manoeuvre_lookback_s", &p.ship_manoeuvre_lookback},
      {"ship_manoeuvre_hold_s", &p.ship_manoeuvre_hold},
      {"q_heading_bias", &p.q_heading_bias},
      {"q_current", &p.q_current},
      {"q_current_rate", &p.q_current_rate},
      {"init_sigma_current_rate_mps2", &p.init_sigma_current_rate},
      {"sigma_sound_speed_constant", &p.sigma_sound_speed_constant},
      {"sigma_sound_speed_profile", &p.sigma_sound_speed_profile},
      {"q_range_scale", &p.q_range_scale},
      {"sigma_range_bias_m", &p.sigma_range_bias},
      {"q_range_bias", &p.q_range_bias},
      {"clock_second_sigmas", &p.clock_second_sigmas},
      {"model_error_sigma_surge_mps", &p.model_error_sigma_surge},
      {"model_error_sigma_sway_mps", &p.model_error_sigma_sway},
      {"model_error_tau_s", &p.model_error_tau},
      {"sigma_range_m", &p.sigma_range},
      {"sigma_range_rate_mps", &p.sigma_range_rate},
      {"sigma_depth_m", &p.sigma_depth},
      {"sigma_attitude_rad", &p.sigma_attitude},
      {"sigma_dvl_mps", &p.sigma_dvl},
      {"sigma_ship_gps_m", &p.sigma_ship_gps},
      {"sigma_vehicle_gps_m", &p.sigma_vehicle_gps},
      {"gate_range", &p.gate_range},
      {"gate_range_rate", &p.gate_range_rate},
      {"gate_soft", &p.gate_soft},
      {"gate_attitude", &p.gate_attitude},
      {"gate_dvl", &p.gate_dvl},
      {"gate_depth", &p.gate_depth},
      {"gate_gps", &p.gate_gps},
      {"init_sigma_position_m", &p.init_sigma_position},
      {"init_sigma_depth_m", &p.init_sigma_depth},
      {"init_sigma_attitude_rad", &p.init_sigma_attitude},
      {"init_sigma_surge_mps", &p.init_sigma_surge},
      {"init_sigma_sway_heave_mps", &p.init_sigma_sway_heave},
      {"init_sigma_rate_rad_s", &p.init_sigma_rate},
      {"init_sigma_heading_bias_rad", &p.init_sigma_heading_bias},
      {"init_sigma_current_mps", &p.init_sigma_current},
      {"init_sigma_ship_position_m", &p.init_sigma_ship_position},
      {"init_sigma_ship_velocity_mps", &p.init_sigma_ship_velocity},
      {"init_surge_mps", &p.init_surge},
      {"tdma_cycle_s", &p.tdma_cycle},
      {"clone_max_age_s", &p.clone_max_age},
      {"range_rate_lag_s", &p.range_rate_lag},
      {"range_rate_split", &p.range_rate_split},
      {"clone_match_tolerance_s", &p.clone_match_tolerance},
      {"default_ship_depth_m", &p.default_ship_depth},
      {"max_input_delay_s", &p.max_input_delay},
      {"checkpoint_period_s", &p.checkpoint_period},
      {"surface_depth_m", &p.surface_depth},
      {"reorder_window_s", &p.reorder_window},
      {"nis_diverged", &p.nis_diverged},
      {"hypothesis_switch", &p.hypothesis_switch},
  };
  f.bools = {
      {"dynamic_model", &p.dynamic_model},
      {"exact_jacobian", &p.exact_jacobian},
      {"surface_reinit", &p.surface_reinit},
      {"current_from_depth_attitude", &p.current_from_depth_attitude},
      {"depth_corrects_horizontal", &p.depth_corrects_horizontal},
      {"gps_corrects_slow_states", &p.gps_corrects_slow_states},
      {"use_dvl", &p.use_dvl},
      {"use_ranges", &p.use_ranges},
      {"use_range_rate", &p.use_range_rate},
      {"estimate_heading_bias", &p.estimate_heading_bias},
      {"estimate_current", &p.estimate_current},
      {"estimate_model_error", &p.estimate_model_error},
      {"model_error_level", &p.model_error_level},
      {"estimate_current_rate", &p.estimate_current_rate},
      {"estimate_range_scale", &p.estimate_range_scale},
      {"estimate_range_bias", &p.estimate_range_bias},
      {"clock_second_check", &p.clock_second_check},
      {"parallel_hypotheses", &p.parallel_hypotheses},
      {"ship_manoeuvre_detection", &p.ship_manoeuvre_detection},
  };
  f.ints = {{"range_reject_reopen", &p.range_reject_reopen},
            {"gate_reopen", &p.gate_reopen},
            {"nis_window", &p.nis_window},
            {"ship_manoeuvre_window", &p.ship_manoeuvre_window},
            {"clock_second_max", &p.clock_second_max}};
  return f;
}

}  // namespace

namespace {

// Filter keys renamed to carry their unit (CONTRIBUTING.md), old -> new. A file may still use
// the old names: they are read, and each one is reported as a warning naming the new key.
const std::map<std::string, std::string>& renamedKeys() {
  static const std::map<std::string, std::string> renamed = {
      {"rk4_step", "rk4_step_s"},
      {"init_sigma_current_rate", "init_sigma_current_rate_mps2"},
      {"model_error_sigma_surge", "model_error_sigma_surge_mps"},
      {"model_error_sigma_sway", "model_error_sigma_sway_mps"},
      {"model_error_tau", "model_error_tau_s"},
      {"sigma_range", "sigma_range_m"},
      {"sigma_range_rate", "sigma_range_rate_mps"},
      {"sigma_depth", "sigma_depth_m"},
      {"sigma_attitude", "sigma_attitude_rad"},
      {"sigma_dvl", "sigma_dvl_mps"},
      {"sigma_ship_gps", "sigma_ship_gps_m"},
      {"sigma_vehicle_gps", "sigma_vehicle_gps_m"},
      {"init_sigma_position", "init_sigma_position_m"},
      {"init_sigma_depth", "init_sigma_depth_m"},
      {"init_sigma_attitude", "init_sigma_attitude_rad"},
      {"init_sigma_surge", "init_sigma_surge_mps"},
      {"init_sigma_sway_heave", "init_sigma_sway_heave_mps"},
      {"init_sigma_rate", "init_sigma_rate_rad_s"},
      {"init_sigma_heading_bias", "init_sigma_heading_bias_rad"},
      {"init_sigma_current", "init_sigma_current_mps"},
      {"init_sigma_ship_position", "init_sigma_ship_position_m"},
      {"init_sigma_ship_velocity", "init_sigma_ship_velocity_mps"},
      {"init_surge", "init_surge_mps"},
      {"tdma_cycle", "tdma_cycle_s"},
      {"clone_max_age", "clone_max_age_s"},
      {"clone_match_tolerance", "clone_match_tolerance_s"},
      {"default_ship_depth", "default_ship_depth_m"},
      {"max_input_delay", "max_input_delay_s"},
      {"checkpoint_period", "checkpoint_period_s"},
      {"surface_depth", "surface_depth_m"},
      {"reorder_window", "reorder_window_s"},
      {"tol_slots", "tol_slots_s"},
  };
  return renamed;
}

// The one parser behind loadNavParams and loadNavParamsFromYaml. `load` yields the root node;
// `path` names the source in error messages.
bool navParamsFromNode(const std::function<YAML::Node()>& load, const std::string& path,
                       core::NavParams* params, std::string* error, bool apply_estimator_key,
                       std::vector<std::string>* warnings) {
  core::NavParams p = *params;
  ParamFields fields = paramFields(p);
  auto& doubles = fields.doubles;
  auto& bools = fields.bools;
  auto& ints = fields.ints;
  std::string key;  // named in the error when its value does not convert
  try {
    YAML::Node root = load();
    if (!root.IsMap()) {
      *error = path + ": expected a map of parameter names to values";
      return false;
    }
    // The launch-overlay form (filter keys under `nav:`) is read the same way, so one file
    // serves evaluate --config and a launch overlay. Node keys beside it are not filter keys.
    if (root["nav"]) {
      if (root.size() != 1 || !root["nav"].IsMap()) {
        *error = path +
                 ": a file with a `nav:` map must hold nothing else (node parameters "
                 "belong in the node's overlay)";
        return false;
      }
      root = root["nav"];
    }
    // The variant goes first: it sets the use_* flags that explicit keys may then override.
    if (apply_estimator_key && root["estimator"]) {
      core::Variant v;
      if (!core::parseVariant(root["estimator"].as<std::string>(), &v)) {
        *error = path + ": unknown estimator '" + root["estimator"].as<std::string>() + "'";
        return false;
      }
      p.applyVariant(v);
    }
    std::set<std::string> present;
    for (const auto& kv : root) present.insert(kv.first.as<std::string>());
    for (const auto& kv : root) {
      key = kv.first.as<std::string>();
      if (key == "estimator") continue;
      const auto renamed = renamedKeys().find(key);
      if (renamed != renamedKeys().end()) {
        if (warnings)
          warnings->push_back(path + ": '" + key + "' is now '" + renamed->second +
                              "' (read under its old name)");
        key = renamed->second;
      } else {
        // Both names set: the old one wins. The shipped defaults use the new names only, so an
        // old name comes from the user's own file over them (as marine_io::getRenamedParam).
        bool old_also = false;
        for (const auto& r : renamedKeys()) old_also |= r.second == key && present.count(r.first);
        if (old_also) continue;
      }
      if (doubles.count(key)) {
        // validate() bounds most keys, not all: a NaN (`.nan`) is refused here for every one.
        const double v = kv.second.as<double>();
        if (std::isnan(v)) {
          *error = path + ": '" + key + "' is NaN";
          return false;
        }
        *doubles[key] = v;
      } else if (bools.count(key)) {
        *bools[key] = kv.second.as<bool>();
      } else if (ints.count(key)) {
        *ints[key] = kv.second.as<int>();
      } else if (key == "tol_slots_s") {
        p.tol_slots = kv.second.as<std::vector<double>>();
      } else if (key == "current_hypothesis_weights") {
        p.current_hypothesis_weights = kv.second.as<std::vector<double>>();
      } else if (key == "current_hypotheses") {
        p.current_hypotheses.clear();
        for (const std::string& name : kv.second.as<std::vector<std::string>>()) {
          core::CurrentHypothesis h;
          if (!core::parseCurrentHypothesis(name, &h)) {
            *error =
                path + ": unknown current hypothesis '" + name + "' (changing, steady or none)";
            return false;
          }
          p.current_hypotheses.push_back(h);
        }
      } else if (key == "ship_position_source") {
        const std::string s = kv.second.as<std::string>();
        if (s == "ship_gps") {
          p.ship_position_source = core::ShipPositionSource::kShipGps;
        } else if (s == "packet") {
          p.ship_position_source = core::ShipPositionSource::kPacket;
        } else {
          *error = path + ": ship_position_source must be 'ship_gps' or 'packet'";
          return false;
        }
      } else {
        *error = path + ": unknown parameter '" + key + "'";
        return false;
      }
    }
  } catch (const YAML::Exception& e) {
    *error = path + ": " + (key.empty() ? "" : "'" + key + "': ") + e.what();
    return false;
  }
  const std::string why = p.validate();
  if (!why.empty()) {
    *error = path + ": " + why;
    return false;
  }
  *params = p;
  return true;
}

}  // namespace

bool loadNavParams(const std::string& path, core::NavParams* params, std::string* error,
                   bool apply_estimator_key, std::vector<std::string>* warnings) {
  return navParamsFromNode([&] { return YAML::LoadFile(path); }, path, params, error,
                           apply_estimator_key, warnings);
}

bool loadNavParamsFromYaml(const std::string& yaml, const std::string& source,
                           core::NavParams* params, std::string* error, bool apply_estimator_key,
                           std::vector<std::string>* warnings) {
  return navParamsFromNode([&] { return YAML::Load(yaml); }, source, params, error,
                           apply_estimator_key, warnings);
}

std::string diffNavParams(const core::NavParams& a, const core::NavParams& b) {
  core::NavParams ca = a, cb = b;
  const ParamFields fa = paramFields(ca), fb = paramFields(cb);
  std::ostringstream d;
  for (const auto& kv : fa.doubles) {
    if (*kv.second != *fb.doubles.at(kv.first))
      d << kv.first << ": " << *kv.second << " vs " << *fb.doubles.at(kv.first) << "; ";
  }
  for (const auto& kv : fa.bools) {
    if (*kv.second != *fb.bools.at(kv.first))
      d << kv.first << ": " << *kv.second << " vs " << *fb.bools.at(kv.first) << "; ";
  }
  for (const auto& kv : fa.ints) {
    if (*kv.second != *fb.ints.at(kv.first))
      d << kv.first << ": " << *kv.second << " vs " << *fb.ints.at(kv.first) << "; ";
  }
  if (a.tol_slots != b.tol_slots) d << "tol_slots differ; ";
  if (a.current_hypotheses != b.current_hypotheses) d << "current_hypotheses differ; ";
  if (a.current_hypothesis_weights != b.current_hypothesis_weights)
    d << "current_hypothesis_weights differ; ";
  if (a.ship_position_source != b.ship_position_source) d << "ship_position_source differs; ";
  if (a.variant != b.variant) d << "estimator differs; ";
  return d.str();
}

}  // namespace can_nav
