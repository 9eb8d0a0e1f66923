#pragma once

/// @file
/// Open-loop velocity prediction of a vehicle model against the DVL: from the measured state at
/// the start of each window, integrate the dynamic model with the logged actuators only, and
/// compare its body velocity over ground with the DVL. This is how well the model alone carries
/// the filter between ranges.

#include <vector>

#include <Eigen/Core>

#include "can_nav/core/vehicle_model.h"
#include "can_tools/dataset.h"

namespace can_tools {

struct OpenLoopOptions {
  double window_s = 60.0;   ///< prediction horizon per window (s)
  double t_begin = -1e300;  ///< only windows inside [t_begin, t_end] (s, UTC)
  double t_end = 1e300;
  double min_depth_m = 1.0;  ///< windows start only when submerged this deep (m)
  Eigen::Vector2d current = Eigen::Vector2d::Zero();  ///< water current n, e (m/s)
  /// Hold roll/pitch/yaw to the AHRS (the filter has it at 4 Hz) instead of integrating them.
  bool attitude_from_ahrs = true;
  double step_s = 0.05;  ///< RK4 step (s)
};

struct OpenLoopResult {
  int windows = 0;
  int samples = 0;
  double surge_rmse = 0.0, sway_rmse = 0.0, heave_rmse = 0.0;  ///< (m/s)
  std::vector<double> t, u_pred, v_pred, u_dvl, v_dvl;         ///< for plots
};

/// @return false with *error when the dive has no DVL or no window fits.
bool openLoopPrediction(const Dive& dive, const can_nav::core::VehicleModel& model,
                        const OpenLoopOptions& opt, OpenLoopResult* out, std::string* error);

}  // namespace can_tools
