#pragma once

/// @file
/// Posterior Cramer-Rao lower bound (PCRB) of the horizontal position, filtering and smoothing,
/// along a given track (docs/can_tools_bound.md). The model is a reduced, linearized one of
/// what can_nav's estimator assumes: position (north, east, depth), the body velocity's error
/// about the dynamic model's prediction (damped by the model's own Jacobian), the water current
/// and its rate, the compass bias and the ranges' scale, with the estimator's process and
/// sensor noise. Depth measurements are information about the velocity too (through the pitch),
/// which the bound keeps: any estimator may use it.
/// For that linear-Gaussian system the Tichavsky-Muravchik-Nehorai recursion is the Kalman
/// covariance recursion (information form and covariance form are the same matrix identity),
/// and the smoothing bound is the Rauch-Tung-Striebel covariance.
///
/// Everything is local NED of the dive origin: north, east (m), velocities (m/s), heading
/// (rad, clockwise from north), times UTC epoch (s).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "can_nav/core/params.h"
#include "can_nav/core/vehicle_model.h"

namespace can_tools {

/// The estimator's assumed noise, as the bound uses it. Standard deviations; q_* are
/// continuous white-noise densities (unit per sqrt(s)).
struct BoundNoise {
  /// Body velocity error states (surge, sway, heave) and the depth error; false: the velocity
  /// is known exactly and the depth is not a state (tests).
  bool velocity = true;
  bool current = true, current_rate = true, heading_bias = true, range_scale = true;
  bool range_rate = true;                 ///< fuse each used range's range-rate
  bool range_rate_scaled = false;         ///< the scale state multiplies the range-rate (Doppler)
  double q_position = 0.01;               ///< (m/sqrt(s))
  double q_surge = 0.03, q_sway = 0.005;  ///< (m/s^2/sqrt(Hz)); q_sway is heave's too
  double q_current = 3e-4;                ///< (m/s/sqrt(s))
  double q_current_rate = 6e-6;           ///< (m/s^2/sqrt(s))
  double q_heading_bias = 2e-5;           ///< (rad/sqrt(s))
  double q_range_scale = 1e-5;            ///< (1/sqrt(s))
  double sigma_range_m = 1.0, sigma_range_rate_mps = 0.1;
  double sigma_vehicle_gps_m = 2.0, sigma_dvl_mps = 0.014, sigma_depth_m = 0.1;
  // The prior at the track's first sample.
  double init_position_m = 3.0, init_depth_m = 0.3;
  double init_surge_mps = 0.8, init_sway_mps = 0.1;  ///< init_sway_mps: heave's too
  double init_current_mps = 0.07, init_current_rate_mps2 = 5e-5;
  double init_heading_bias_rad = 0.035, init_range_scale = 0.015;
  // The ship's own filter (constant velocity per axis, 1 Hz GPS), for the ship's position and
  // velocity variance at each range's TOL.
  double sigma_ship_gps_m = 1.5;
  double q_ship_accel = 0.03;     ///< (m/s^2/sqrt(Hz))
  double q_ship_position = 0.05;  ///< (m/sqrt(s))
  double init_ship_position_m = 3.0, init_ship_velocity_mps = 1.0;
};

/// The noise that `params` assumes for one of its current hypotheses (the first of a bank when
/// `hypothesis` is empty; ignored without a bank). @param with_profile the dive has a
/// sound-speed profile (the scale's tighter prior). @return false with *error for an unknown
/// hypothesis name.
bool boundNoise(const can_nav::core::NavParams& params, const std::string& hypothesis,
                bool with_profile, BoundNoise* noise, std::string* error);

/// The linearization point at one time: the track and what the model predicts there.
struct BoundSample {
  double t = 0.0;                                           ///< (s)
  double north_m = 0.0, east_m = 0.0;                       ///< track position (m)
  double depth_m = 0.0;                                     ///< (m, down)
  double heading_rad = 0.0;                                 ///< measured heading
  double roll_rad = 0.0, pitch_rad = 0.0;                   ///< measured attitude
  double surge_mps = 0.0, sway_mps = 0.0, heave_mps = 0.0;  ///< body velocity (m/s, FRD)
  /// d(u, v, w rate)/d(u, v, w) of the vehicle model (1/s); zero: a random walk.
  Eigen::Matrix3d damping = Eigen::Matrix3d::Zero();
  /// Vehicle GPS fixes (at the surface), DVL velocities and depth readings since the sample
  /// before, fused here as one measurement each with their variance divided by the count.
  int gps = 0, dvl = 0, depth = 0;
};

/// One range the estimator used: ship at TOL, vehicle at TOA (the vehicle's sample at TOA is
/// interpolated from the BoundSamples around it).
struct BoundRange {
  double toa = 0.0, tol = 0.0;  ///< (s)
  double ship_north_m = 0.0, ship_east_m = 0.0, ship_depth_m = 1.0;
  double ship_vn_mps = 0.0, ship_ve_mps = 0.0;  ///< ship velocity at TOL (m/s)
  double range_rate_mps = 0.0;                  ///< for the scale's range-rate Jacobian when scaled
  bool has_range_rate = true;
};

struct BoundInput {
  std::vector<BoundSample> samples;    ///< time-sorted
  std::vector<BoundRange> ranges;      ///< TOA-sorted, within the samples' span
  std::vector<double> ship_fix_times;  ///< ship GPS fixes (s), time-sorted
  std::vector<double> output_times;    ///< rows of the result (s), within the samples' span
};

struct BoundRow {
  double t = 0.0;
  double sigma_north_m = 0.0, sigma_east_m = 0.0;
  double smoothed_sigma_north_m = 0.0, smoothed_sigma_east_m = 0.0;
};

struct BoundResult {
  std::vector<BoundRow> rows;
  int ranges_fused = 0;
  /// Ranges left out because their geometry is degenerate (zero slant range, non-finite).
  int ranges_skipped = 0;
};

/// The ship's position variance per axis at time t (m^2) and its velocity's (m^2/s^2), from a
/// constant-velocity filter on fixes at the given times: forward (fixes up to t) or smoothed
/// (every fix).
struct ShipVariance {
  double position_m2 = 0.0, velocity_m2s2 = 0.0;
};
class ShipBound {
 public:
  ShipBound(const std::vector<double>& fix_times, const BoundNoise& noise);
  ShipVariance at(double t, bool smoothed) const;

 private:
  std::vector<double> t_;
  std::vector<Eigen::Matrix2d> filtered_, smoothed_;
  BoundNoise noise_;
};

/// The slow states (compass bias, current and its rate, range scale) known at the start: their
/// priors zero, their random walks kept (the estimator's belief that they drift). What one dive
/// allows once its constants are told: a genie's bound, still below the error of any estimator,
/// which has to learn them.
void knowSlowStates(BoundNoise* noise);

/// Runs the bound. @param smoother_noise the smoother's own noise for the smoothing columns
/// (nullptr: @p noise, the filter's, for both). @return false with *error on an input that
/// cannot give a finite bound (no samples, unsorted times, a non-finite value).
bool computeBound(const BoundInput& input, const BoundNoise& noise, BoundResult* result,
                  std::string* error, const BoundNoise* smoother_noise = nullptr);

/// Writes bound.csv: t,sigma_north_m,sigma_east_m,smoothed_sigma_north_m,smoothed_sigma_east_m.
bool writeBoundCsv(const std::string& path, const BoundResult& result, std::string* error);

/// RMS over the rows of the horizontal sigma, sqrt(sigma_n^2 + sigma_e^2): the figure an XY
/// RMSE is compared with (m). @param smoothed the smoother's columns.
double boundRms(const BoundResult& result, bool smoothed);

/// The model's (u, v, w) damping at a body velocity, attitude and input (see BoundSample).
/// @param nu body [u v w p q r] (m/s, rad/s); @param att roll, pitch, yaw (rad).
Eigen::Matrix3d modelDamping(const can_nav::core::VehicleModel& model, const double* att,
                             const double* nu, const can_nav::core::VehicleInput& in);

}  // namespace can_tools
