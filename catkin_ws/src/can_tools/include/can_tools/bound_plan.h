#pragma once

/// @file
/// Planning mode of the bound: a planned vehicle path and a planned ship path, as CSV
/// waypoints in a local NED frame (m), give the bound's input over the mission.
///
/// Waypoint files: a header line naming the columns, then one waypoint a line.
/// - vehicle: `north_m,east_m[,depth_m][,speed_mps]`;
/// - ship: `north_m,east_m[,speed_mps]`.
/// A speed is the one on the leg that ends at that waypoint (the first row's is unused); a
/// missing or empty column takes the command line's value. Both start at their first waypoint
/// at t = 0; the ship holds its last waypoint when its path ends before the vehicle's. The
/// mission ends when the vehicle reaches its last waypoint.

#include <string>
#include <vector>

#include "can_tools/bound.h"

namespace can_tools {

struct Waypoint {
  double north_m = 0.0, east_m = 0.0;
  double depth_m = -1.0;    ///< (m); negative: PlanOptions::depth_m
  double speed_mps = -1.0;  ///< (m/s); non-positive: the default speed
};

/// Reads a waypoint file. @param vehicle true for the vehicle's columns (depth_m allowed).
/// @return false with *error naming the file and line (at least two waypoints are needed).
bool readWaypoints(const std::string& path, bool vehicle, std::vector<Waypoint>* waypoints,
                   std::string* error);

struct PlanOptions {
  double depth_m = 10.0;                            ///< vehicle depth where the file gives none (m)
  double speed_mps = 1.5;                           ///< vehicle speed through the water (m/s)
  double ship_speed_mps = 1.0;                      ///< (m/s)
  double cycle_s = 30.0;                            ///< TDMA cycle (s)
  std::vector<double> slots_s = {5.0, 10.0, 15.0};  ///< ship CAN launches within it (s)
  double sound_speed_mps = 1500.0;
  double ship_depth_m = 1.0;       ///< ship transducer depth (m)
  double sample_period_s = 1.0;    ///< the track's and the rows' period (s)
  double ship_fix_period_s = 1.0;  ///< the ship's GPS fixes (s)
  double depth_period_s = 0.25;    ///< the vehicle's depth readings (s)
};

/// The planned tracks, for the figure.
struct PlanTracks {
  std::vector<double> t, vehicle_n, vehicle_e, ship_n, ship_e;
};

/// Builds the input: the vehicle at depth along its path, heading along each leg, its body
/// velocity (speed, 0, 0), level, with the model's damping at the propeller speed that holds that
/// speed (zero damping without a dynamic model); one range per slot (TOA = TOL + slant / sound
/// speed), with a range-rate when params use them. Rows every sample period, all submerged.
bool planInput(const std::vector<Waypoint>& vehicle, const std::vector<Waypoint>& ship,
               const PlanOptions& options, const can_nav::core::VehicleModel& model,
               bool dynamic_model, BoundInput* input, PlanTracks* tracks, std::string* error);

}  // namespace can_tools
