// frontseat_sim: the simulated Iver3 UVC on a pty. See README "Frontseat simulator".
#include <ros/package.h>
#include <yaml-cpp/yaml.h>

#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

#include "iver3_interface/conversions.h"
#include "iver3_interface/sim/can_nav_vehicle_model.h"
#include "iver3_interface/sim/frontseat_sim.h"
#include "iver3_interface/sim/pty_server.h"

namespace {
volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) {
  g_stop = 1;
}

void usage() {
  std::cerr << "usage: frontseat_sim [--link PATH] [--config FILE] [--calibration FILE]\n"
               "                     [--model FILE] [--remote-helm N] [--autostart [true|false]]\n"
               "  Serves the simulated UVC on a pty linked at PATH (default /tmp/iver3_sim).\n"
               "  --model: can_nav vehicle model file (default: can_nav's\n"
               "  config/remus_prior_model.yaml).\n";
}

bool loadConfig(const std::string& path, iver3_interface::sim::SimConfig* c,
                iver3_interface::sim::CanNavModelOptions* mo, std::string* err) {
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
    if (y["magdec_deg"]) c->magdec_deg = y["magdec_deg"].as<double>();
    if (y["mission"]) {
      for (const auto& w : y["mission"]) {
        iver3_interface::sim::SimWaypoint p;
        p.lat_deg = w["lat_deg"].as<double>();
        p.lon_deg = w["lon_deg"].as<double>();
        p.depth_m = w["depth_m"].as<double>();
        p.speed_mps = w["speed_mps"].as<double>();
        c->mission.push_back(p);
      }
    }
  } catch (const std::exception& e) {
    *err = e.what();
    return false;
  }
  return true;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace iver3_interface;
  std::string link = "/tmp/iver3_sim", config, calibration, model_file;
  sim::SimConfig cfg;
  sim::CanNavModelOptions mo;
  bool autostart = false;
  int rh = -1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--link" && i + 1 < argc) {
      link = argv[++i];
    } else if (a == "--config" && i + 1 < argc) {
      config = argv[++i];
    } else if (a == "--calibration" && i + 1 < argc) {
      calibration = argv[++i];
    } else if (a == "--model" && i + 1 < argc) {
      model_file = argv[++i];
    } else if (a == "--remote-helm" && i + 1 < argc) {
      rh = std::atoi(argv[++i]);
    } else if (a == "--autostart") {
      // Optional value so that a launch file can pass $(arg autostart).
      autostart = true;
      if (i + 1 < argc) {
        const std::string v = argv[i + 1];
        if (v == "true" || v == "1" || v == "false" || v == "0") {
          autostart = v == "true" || v == "1";
          ++i;
        }
      }
    } else if (a.rfind("__", 0) == 0) {
      // roslaunch appends __name:= and __log:= arguments.
    } else {
      usage();
      return 2;
    }
  }
  std::string err;
  if (!config.empty() && !loadConfig(config, &cfg, &mo, &err)) {
    std::cerr << "frontseat_sim: " << config << ": " << err << "\n";
    return 1;
  }
  if (rh >= 0) cfg.proto.remote_helm_version = rh;
  if (!calibration.empty() && !loadCalibrationFile(calibration, &cfg.calibration, &err)) {
    std::cerr << "frontseat_sim: " << err << "\n";
    return 1;
  }
  if (model_file.empty()) {
    // Looked up at run time so that the default works from devel, install or another machine.
    const std::string can_nav = ros::package::getPath("can_nav");
    if (can_nav.empty()) {
      std::cerr << "frontseat_sim: package can_nav not found (is the workspace sourced?); "
                   "pass --model FILE\n";
      return 1;
    }
    model_file = can_nav + "/config/remus_prior_model.yaml";
  }
  auto vehicle = sim::CanNavVehicleModel::fromFile(model_file, mo, &err);
  if (!vehicle) {
    std::cerr << "frontseat_sim: " << err << "\n";
    return 1;
  }
  auto simulator = std::make_unique<sim::FrontseatSim>(cfg, std::move(vehicle));
  if (autostart) {
    simulator->handleLine(protocol::serialize(
                              [&] {
                                protocol::OmstartCommand s;
                                s.mission_name = cfg.mission_name;
                                return s;
                              }(),
                              cfg.proto),
                          0.0);
  }
  sim::PtySimServer server(std::move(simulator), link);
  if (!server.start(&err)) {
    std::cerr << "frontseat_sim: " << err << "\n";
    return 1;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::cout << "frontseat_sim: serving the simulated UVC at " << link << " (Remote Helm "
            << cfg.proto.remote_helm_version << ", vehicle model " << model_file << ")"
            << std::endl;
  while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  server.stop();
  return 0;
}
