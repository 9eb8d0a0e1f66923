#include "can_sim/core/frontseat_sim_setup.h"

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdlib>
#include <iostream>

#include "can_nav/core/geometry.h"
#include "can_nav/core/local_frame.h"
#include "iver3_interface/protocol/messages.h"

namespace can_sim {
namespace frontseat {

std::string simUsage(const std::string& program) {
  return "usage: " + program +
         " [--link PATH] [--config FILE] [--calibration FILE]\n"
         "       [--model FILE] [--remote-helm N] [--autostart [true|false]]\n"
         "       [--offset-north-m M] [--offset-east-m M]\n"
         "  Serves the simulated UVC on a pty linked at PATH (default /tmp/iver3_sim).\n"
         "  --model: can_nav vehicle model file (default: can_nav's\n"
         "  config/remus_prior_model.yaml).\n"
         "  --offset-north-m/--offset-east-m: move the start and the mission (m).\n";
}

bool parseSimCommandLine(int argc, const char* const* argv, SimCommandLine* out) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--link" && has_value) {
      out->link = argv[++i];
    } else if (a == "--config" && has_value) {
      out->config = argv[++i];
    } else if (a == "--calibration" && has_value) {
      out->calibration = argv[++i];
    } else if (a == "--model" && has_value) {
      out->model_file = argv[++i];
    } else if (a == "--remote-helm" && has_value) {
      out->remote_helm = std::atoi(argv[++i]);
    } else if ((a == "--offset-north-m" || a == "--offset-east-m") && has_value) {
      char* end = nullptr;
      const double v = std::strtod(argv[++i], &end);
      if (end == argv[i] || *end != '\0' || !std::isfinite(v)) return false;
      (a == "--offset-north-m" ? out->offset_north_m : out->offset_east_m) = v;
    } else if (a == "--autostart") {
      // Optional value so that a launch file can pass $(arg autostart).
      out->autostart = true;
      if (has_value) {
        const std::string v = argv[i + 1];
        if (v == "true" || v == "1" || v == "false" || v == "0") {
          out->autostart = v == "true" || v == "1";
          ++i;
        }
      }
    } else if (a.rfind("__", 0) == 0 || a.find(":=") != std::string::npos) {
      // roslaunch appends __name:= and __log:=; remappings belong to ROS.
    } else {
      return false;
    }
  }
  return true;
}

bool loadSimConfigFile(const std::string& path, SimConfig* c, CanNavModelOptions* mo,
                       std::string* err, std::vector<std::string>* warnings) {
  try {
    const YAML::Node y = YAML::LoadFile(path);
    if (y["remote_helm_version"]) c->proto.remote_helm_version = y["remote_helm_version"].as<int>();
    if (y["origin_lat_deg"]) c->origin_lat_deg = y["origin_lat_deg"].as<double>();
    if (y["origin_lon_deg"]) c->origin_lon_deg = y["origin_lon_deg"].as<double>();
    if (y["mission_name"]) c->mission_name = y["mission_name"].as<std::string>();
    if (y["max_depth_m"]) c->max_depth_m = y["max_depth_m"].as<double>();
    if (y["water_depth_m"]) mo->water_depth_m = y["water_depth_m"].as<double>();
    if (y["current_n_mps"]) mo->current_n_mps = y["current_n_mps"].as<double>();
    if (y["current_e_mps"]) mo->current_e_mps = y["current_e_mps"].as<double>();
    if (y["waypoint_radius_m"]) c->waypoint_radius_m = y["waypoint_radius_m"].as<double>();
    if (y["magdec_rad"]) c->magdec_rad = y["magdec_rad"].as<double>();
    // The old name wins when both are set (CONTRIBUTING.md 3): it comes from a user's file.
    if (y["magdec_deg"]) {
      c->magdec_rad = y["magdec_deg"].as<double>() * kDegToRad;
      const std::string w = path + ": magdec_deg is deprecated, set magdec_rad (rad) instead";
      if (warnings) {
        warnings->push_back(w);
      } else {
        std::cerr << "frontseat_sim: " << w << "\n";
      }
    }
    if (y["mission"]) {
      for (const auto& w : y["mission"]) {
        SimWaypoint p;
        p.lat_deg = w["lat_deg"].as<double>();
        p.lon_deg = w["lon_deg"].as<double>();
        p.depth_m = w["depth_m"].as<double>();
        p.speed_mps = w["speed_mps"].as<double>();
        c->mission.push_back(p);
      }
    }
  } catch (const std::exception& e) {
    *err = path + ": " + e.what();
    return false;
  }
  return true;
}

void shiftSimConfig(double north_m, double east_m, SimConfig* c) {
  const Eigen::Vector3d d(north_m, east_m, 0.0);
  auto shift = [&](double* lat, double* lon) {
    const can_nav::core::LocalFrame f(*lat, *lon);
    double depth_m = 0.0;
    f.toGeodetic(d, lat, lon, &depth_m);
  };
  shift(&c->origin_lat_deg, &c->origin_lon_deg);
  for (SimWaypoint& w : c->mission) shift(&w.lat_deg, &w.lon_deg);
}

std::unique_ptr<FrontseatSim> makeFrontseatSim(const SimCommandLine& cl, CanNavModelOptions* mo,
                                               std::string* err,
                                               std::vector<std::string>* warnings) {
  SimConfig cfg;
  if (!cl.config.empty() && !loadSimConfigFile(cl.config, &cfg, mo, err, warnings)) {
    return nullptr;
  }
  if (cl.remote_helm >= 0) cfg.proto.remote_helm_version = cl.remote_helm;
  if (cl.offset_north_m != 0.0 || cl.offset_east_m != 0.0) {
    shiftSimConfig(cl.offset_north_m, cl.offset_east_m, &cfg);
  }
  if (!cl.calibration.empty() && !loadCalibrationFile(cl.calibration, &cfg.calibration, err))
    return nullptr;
  auto vehicle = CanNavVehicleModel::fromFile(cl.model_file, *mo, err);
  if (!vehicle) return nullptr;
  auto simulator = std::make_unique<FrontseatSim>(cfg, std::move(vehicle));
  if (cl.autostart) {
    protocol::OmstartCommand s;
    s.mission_name = cfg.mission_name;
    simulator->handleLine(protocol::serialize(s, cfg.proto), 0.0);
  }
  return simulator;
}

SimTruth simTruth(const FrontseatSim& sim, double current_n_mps, double current_e_mps) {
  const VehicleState& s = sim.state();
  SimTruth t;
  const auto ll = sim.latLon();
  t.lat_deg = ll.first;
  t.lon_deg = ll.second;
  t.depth_m = s.depth_m;
  t.roll_rad = s.roll_rad;
  t.pitch_rad = s.pitch_rad;
  t.heading_rad = s.heading_rad;
  // The model's velocity is through the water; over ground adds the current, seen in the body.
  const Eigen::Matrix3d r_wb = can_nav::core::bodyToWorld(s.roll_rad, s.pitch_rad, s.heading_rad);
  const Eigen::Vector3d current_b =
      r_wb.transpose() * Eigen::Vector3d(current_n_mps, current_e_mps, 0);
  t.vel_ground_frd = {s.u_mps + current_b(0), s.v_mps + current_b(1), s.w_mps + current_b(2)};
  t.rates_frd = {s.p_radps, s.q_radps, s.r_radps};
  return t;
}

}  // namespace frontseat
}  // namespace can_sim
