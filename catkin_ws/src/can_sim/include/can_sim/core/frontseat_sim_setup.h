/**
 * @file sim_setup.h
 * @brief What both frontseat simulator executables share: the command line, the config file,
 * building the simulator, and the true vehicle state in a form other simulators can use.
 *
 * `frontseat_sim` (plain executable) and `frontseat_sim_node` (the same simulator plus a ROS
 * truth publisher) both build their simulator here, so they fly identically. ROS-free.
 */
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "can_sim/core/can_nav_vehicle_model.h"
#include "can_sim/core/frontseat_sim.h"

namespace can_sim {
namespace frontseat {

/** Command line of the simulator executables. */
struct SimCommandLine {
  std::string link = "/tmp/iver3_sim";  ///< pty symlink to create
  std::string config;                   ///< frontseat_sim YAML (empty: built-in defaults)
  std::string calibration;              ///< calibration YAML (empty: built-in defaults)
  std::string model_file;               ///< can_nav vehicle model (empty: caller's default)
  int remote_helm = -1;                 ///< overrides the config's version when >= 0
  bool autostart = false;               ///< start the waypoint mission at once
  /// Shift of the start and of every waypoint (m, north and east of where the config puts
  /// them), so several vehicles can fly the same mission side by side.
  double offset_north_m = 0.0;
  double offset_east_m = 0.0;
};

/** Usage text of the simulator command line. */
std::string simUsage(const std::string& program);

/**
 * @brief Parse the simulator's arguments. Arguments starting with "__" (roslaunch's __name:=,
 * __log:=) and ROS remappings ("a:=b") are ignored.
 * @return false on an unknown or incomplete argument.
 */
bool parseSimCommandLine(int argc, const char* const* argv, SimCommandLine* out);

/**
 * @brief Read a frontseat_sim YAML file (config/frontseat_sim_default.yaml documents it).
 * @param warnings receives one line per deprecated key read (`magdec_deg`, now `magdec_rad`);
 * null prints them on stderr instead.
 */
bool loadSimConfigFile(const std::string& path, SimConfig* cfg, CanNavModelOptions* model_options,
                       std::string* error, std::vector<std::string>* warnings = nullptr);

/**
 * @brief Move the start (origin_lat_deg/origin_lon_deg) and every waypoint of @p cfg by
 * @p north_m, @p east_m (m) on the ellipsoid, each in its own local tangent plane.
 */
void shiftSimConfig(double north_m, double east_m, SimConfig* cfg);

/**
 * @brief Build the simulator from a parsed command line (model_file must be set), with the
 * mission started when autostart is set.
 * @param model_options receives the model options read from the config (water depth, current).
 * @param warnings as loadSimConfigFile().
 * @return null with @p error (file and reason) on a bad file or model.
 */
std::unique_ptr<FrontseatSim> makeFrontseatSim(const SimCommandLine& cl,
                                               CanNavModelOptions* model_options,
                                               std::string* error,
                                               std::vector<std::string>* warnings = nullptr);

/** The simulated vehicle's true state, as another simulator or a test needs it. */
struct SimTruth {
  double lat_deg = 0.0, lon_deg = 0.0;  ///< position the simulator reports in $OSI/$GPRMC (deg)
  double depth_m = 0.0;                 ///< (m, positive down)
  double roll_rad = 0.0, pitch_rad = 0.0, heading_rad = 0.0;  ///< NED/FRD Z-Y-X Euler (rad)
  /** Body velocity over ground, FRD (m/s): velocity through the water plus the current. */
  std::array<double, 3> vel_ground_frd{{0, 0, 0}};
  std::array<double, 3> rates_frd{{0, 0, 0}};  ///< body rates p, q, r, FRD (rad/s)
};

/**
 * @brief The true state of @p sim.
 * @param current_n_mps, current_e_mps the water current the model flies in (NED, m/s).
 */
SimTruth simTruth(const FrontseatSim& sim, double current_n_mps, double current_e_mps);

}  // namespace frontseat
}  // namespace can_sim
