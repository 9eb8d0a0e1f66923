#pragma once

/// @file
/// Runs an estimator over a dive as fast as the CPU allows, then scores it against truth.
/// The run never sees truth.csv; scoring reads it afterwards.

#include <functional>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "can_nav/core/navigator.h"
#include "can_tools/dataset.h"

namespace can_tools {

/// One row of estimate.csv (1 Hz). Local NED of the dive origin; velocity over ground, FRD.
struct EstimateRow {
  double t = 0.0;  ///< (s, UTC)
  double lat_deg = 0.0, lon_deg = 0.0, depth_m = 0.0;
  double north_m = 0.0, east_m = 0.0;
  double var_n = 0.0, var_e = 0.0, cov_ne = 0.0;  ///< (m^2)
  double u = 0.0, v = 0.0, w = 0.0;               ///< (m/s)
  double ship_n = 0.0, ship_e = 0.0;              ///< (m)
  double heading_bias = 0.0;                      ///< (rad)
  double current_n = 0.0, current_e = 0.0;        ///< (m/s)
  /// 1-sigma of the compass bias (rad) and of the current's components (m/s).
  double heading_bias_sigma = 0.0, current_sigma_n = 0.0, current_sigma_e = 0.0;
  /// The ranges' scale error and its 1-sigma (unitless; Estimate::range_scale).
  double range_scale = 0.0, range_scale_sigma = 0.0;
  double range_bias = 0.0, range_bias_sigma = 0.0;  ///< (m; Estimate::range_bias)
  std::vector<double> hypothesis_weights;           ///< one per RunResult::hypotheses
};

/// The estimate right after an accepted range, for the 3-sigma ellipses.
struct AcousticFix {
  double t = 0.0;
  double north_m = 0.0, east_m = 0.0;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  double ship_n = 0.0, ship_e = 0.0;
};

/// One filter update of an acoustic or GPS measurement, as the filter saw it.
struct InnovationRow {
  double t = 0.0;      ///< measurement time (s, UTC epoch)
  std::string sensor;  ///< range, range_rate, vehicle_gps, ship_gps
  bool accepted = false;
  std::string reason;                 ///< why it was rejected; empty when accepted
  double nis = 0.0;                   ///< normalized innovation squared (unitless)
  double innovation[2] = {0.0, 0.0};  ///< first components (m or m/s; GPS north, east)
  double sigma[2] = {0.0, 0.0};       ///< their predicted standard deviations (same units)
};

struct RunResult {
  std::string estimator;
  bool smoothed = false;                ///< rows from the RTS pass (smoothDive), not the filter
  std::vector<std::string> hypotheses;  ///< the current hypotheses of the bank ("single": one)
  std::vector<EstimateRow> rows;
  std::vector<AcousticFix> fixes;
  std::vector<InnovationRow> innovations;  ///< range, range-rate and GPS updates in time order
  std::map<std::string, uint64_t> rejections;
  uint64_t ranges_used = 0, ranges_rejected = 0, ranges_total = 0;
  /// The ship's manoeuvres the filter saw (turns, starts, stops, fix dropouts), and its re-filters
  /// for them.
  uint64_t ship_manoeuvres = 0, ship_manoeuvre_refilters = 0;
  double wall_s = 0.0;    ///< wall time of the run alone (s)
  double data_s = 0.0;    ///< span of the dive that was navigated (s)
  bool diverged = false;  ///< the divergence monitor's flag at the end
  /// The navigator's estimate at the end of the dive: its compass bias, current, range scale
  /// and bias are what metrics.json and the summary report (units as can_nav::core::Estimate).
  can_nav::core::Estimate final_estimate;
};

/**
 * @brief The estimator's parameters and model as every offline tool (evaluate, smooth, bound)
 * loads them: the variant named @p estimator; without @p model_path, a no-DVL dynamic variant
 * adds the prior model's overlay (nav_prior_model.yaml, from @p can_nav_config_dir, else
 * share/can_nav/config on CMAKE_PREFIX_PATH), as can_nav.launch does; then @p config_path
 * (which tunes, never picks, the variant); then the model file, or the built-in REMUS-class
 * prior.
 * @param smoother the smoother's model: a no-DVL dynamic variant without a model-error state of
 *        its own adds nav_smoother.yaml (found as nav_prior_model.yaml is) before
 *        @p config_path: a level, lasting error of the model's speed (smooth and bound's
 *        smoothing bound use it; the online filter never does)
 * @param notes what the user should be told (the overlay used or missing, keys read under
 *        their old names), one line each, without the tool's name
 * @return false with @p error on an unknown estimator or an unreadable file
 */
bool loadEstimatorParams(const std::string& estimator, const std::string& model_path,
                         const std::string& config_path, const std::string& can_nav_config_dir,
                         can_nav::core::NavParams* params, can_nav::core::VehicleModel* model,
                         std::vector<std::string>* notes, std::string* error,
                         bool smoother = false);

/// What the dive's meta.json says of the acoustics: its TDMA launch slots and cycle (when it
/// lists them) and the ship transducer's depth (m), into @p params.
void applyDiveMeta(const Dive& dive, can_nav::core::NavParams* params);

/// The smoother's parameters: loadEstimatorParams with `smoother`, keeping only the notes about
/// nav_smoother.yaml (the others were the filter's load's, already told).
bool loadSmootherParams(const std::string& estimator, const std::string& model_path,
                        const std::string& config_path, const std::string& can_nav_config_dir,
                        can_nav::core::NavParams* params, std::vector<std::string>* notes,
                        std::string* error);

/// Runs the navigator over a dive. Feeds every input the variant uses, in time order.
/// @param output_period estimate rows every this many seconds (s).
bool runDive(const Dive& dive, const can_nav::core::NavParams& params,
             const can_nav::core::VehicleModel& model, double output_period, RunResult* result,
             std::string* error);

/// Called while a long run goes: the share of the dive navigated so far (0..1), then 1 once
/// the backward pass is done.
using ProgressFn = std::function<void(double fraction)>;

/// runDive with RTS recording on (a snapshot at each output row; can_nav/core/rts_recorder.h),
/// then the backward pass (docs/can_tools_smoother_design.md). `filtered` is runDive's result,
/// unchanged; `smoothed` the same rows (less any before the first snapshot) with the smoothed
/// vehicle position, covariance, velocity and slow states, its fixes the smoothed estimate at
/// the filtered fixes' times. With a bank, each member is smoothed and the members are mixed
/// with the bank's final weights (position moment-matched; the slow states are the most
/// probable member's). smooth_wall_s: the backward passes alone (s). Reads no truth.
/// @param smoother_params the smoother's own model (loadEstimatorParams with smoother): its
///        forward pass is recorded and smoothed, while `filtered` is still runDive with
///        @p params (the two run in parallel); nullptr: the smoother smooths the filter's run.
bool smoothDive(const Dive& dive, const can_nav::core::NavParams& params,
                const can_nav::core::VehicleModel& model, double output_period, RunResult* filtered,
                RunResult* smoothed, double* smooth_wall_s, std::string* error,
                const ProgressFn& progress = nullptr,
                const can_nav::core::NavParams* smoother_params = nullptr);

/// bound.csv (can_tools bound): the posterior Cramer-Rao bound of a dive, one row a second.
struct BoundTable {
  std::vector<double> t;  ///< (s, UTC)
  /// Horizontal 1-sigma bound, sqrt(sigma_north^2 + sigma_east^2), of a filter and of a
  /// smoother (m).
  std::vector<double> filter_sigma_m, smoother_sigma_m;
  double filter_rms_m = 0.0, smoother_rms_m = 0.0;  ///< RMS of those over the rows (m)
};

/// Reads bound.csv; its header must be exactly
/// t,sigma_north_m,sigma_east_m,smoothed_sigma_north_m,smoothed_sigma_east_m and every value
/// finite and the sigmas >= 0 (a file that is not the bound tool's is refused, not guessed).
bool readBoundCsv(const std::string& path, BoundTable* bound, std::string* error);

/// The 3-sigma rule for a 2-D position error: NEES d' P^-1 d <= 11.83, the chi-square(2)
/// quantile at 99.73 % (the share of a 1-D Gaussian within 3 sigma). The same rule as the
/// independent scorer (shared/tools/score.py).
constexpr double kNees2d3Sigma = 11.83;

/// Range innovation consistency as the filter computed it (no truth needed).
struct RangeNis {
  /// Ranges the filter tested against its gate (accepted and gated), with the NIS of the test
  /// that decided each: for a range taken after a gate reopen, the NIS after the widening.
  /// Ranges refused before any innovation (no ship fix, numerical failure) are not counted.
  int tested = 0, accepted = 0;
  double mean = 0.0;           ///< mean NIS over the tested ranges (1 when consistent, 1-D)
  double mean_accepted = 0.0;  ///< over the accepted ones only
};

/// Range NIS over a run's innovation rows.
RangeNis rangeNis(const RunResult& run);

/// Accuracy against truth.
struct Metrics {
  int samples = 0;                                     ///< submerged samples scored
  double xy_rmse = 0.0, xy_max = 0.0, xy_final = 0.0;  ///< (m)
  double surge_rmse = 0.0, sway_rmse = 0.0;            ///< over ground (m/s)
  /// Share of samples with truth inside the 3-sigma ellipse (NEES <= kNees2d3Sigma).
  double inside_3sigma = 0.0;
  double nees_mean = 0.0;             ///< mean XY NEES (2 when consistent)
  double range_nis_mean = 0.0;        ///< rangeNis(run).mean, copied here for tables
  double current_error_final = -1.0;  ///< |estimated - true| current at the end (m/s); -1 n/a
  double heading_bias_deg = 0.0;      ///< final estimated compass bias (deg)
  // The vehicle's own DR (vehicle_dr.csv), when present.
  bool has_vehicle_dr = false;
  double vehicle_dr_xy_rmse = 0.0;      ///< vehicle DR against truth (m)
  double diff_to_vehicle_dr_rms = 0.0;  ///< RMS distance of this estimate to the vehicle DR (m)
  /// The same after removing the offset at the first common sample: how differently the two
  /// drift, independent of where each started (m).
  double diff_to_vehicle_dr_aligned_rms = 0.0;
  std::vector<double> t, err;  ///< XY error against time, for the figure (s UTC, m)
  std::vector<double> nees;    ///< XY NEES at the same times (unitless)
};

/// Scores a run against truth.csv. @param surface_depth samples shallower than this are not
/// scored (the vehicle is at the surface with GPS) (m).
bool scoreRun(const Dive& dive, const RunResult& run, double surface_depth, Metrics* m,
              std::string* error);

/// Writes estimate.csv in the documented column order.
bool writeEstimateCsv(const std::string& path, const RunResult& run, std::string* error);

/// Writes state.csv: the estimate's extra states (heading bias, water current, ship) at 1 Hz.
bool writeStateCsv(const std::string& path, const RunResult& run, std::string* error);

/// innovations.csv: t,sensor,accepted,reason,nis,innovation_0,innovation_1,sigma_0,sigma_1.
bool writeInnovationCsv(const std::string& path, const RunResult& run, std::string* error);

/// Writes metrics.json (and summary.md) for one run. Metrics may be null (no truth).
/// bound_rms_m > 0: the bound's RMS for this run (m; BoundTable's filter or smoother column),
/// reported beside the XY RMSE with their ratio.
bool writeMetrics(const std::string& dir, const Dive& dive, const RunResult& run, const Metrics* m,
                  std::string* error, double bound_rms_m = 0.0);

}  // namespace can_tools
