#pragma once

/// @file
/// Identification of the CAN-DYN model parameters from DVL data (Ceres).
///
/// Cost: multiple shooting. The submerged DVL record is cut into short segments; each segment
/// gets its own free initial body velocity, and the model (the filter's own bodyAcceleration)
/// is integrated with RK4 from it, driven by the logged actuators and the measured attitude.
/// Residuals are the predicted body velocity over ground minus the DVL (no numerical
/// differentiation of the DVL), plus body rates against AHRS-derived rates, under a Huber loss.
/// A constant water current is estimated alongside, because the DVL measures over ground and the
/// model needs the velocity through the water. Known quantities stay fixed, physical ones are
/// bounded, and weakly identifiable ones carry priors (reference/modeling_notes.md §3).
///
/// Several dives of one vehicle fit one parameter set together: each dive keeps its own
/// constant current, its own segments and its own held-out tail, so a dive at constant depth
/// and an undulating one constrain the same coefficients without mixing their currents.

#include <array>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "can_nav/core/vehicle_model.h"
#include "can_tools/dataset.h"

namespace can_tools {

/// Time series the identification needs, from a dive folder (or, later, a bag). SI, FRD/NED.
struct IdentificationData {
  std::string name;                  ///< for reports and errors (the dive's meta.json name)
  std::vector<double> dvl_t;         ///< (s, UTC)
  std::vector<Eigen::Vector3d> dvl;  ///< over ground, body FRD (m/s)
  std::vector<double> ahrs_t;
  std::vector<Eigen::Vector3d> attitude;  ///< roll, pitch, heading (rad)
  std::vector<double> act_t;
  std::vector<can_nav::core::VehicleInput> inputs;
  std::vector<double> depth_t, depth;  ///< (s), (m, down)
};

/// Builds the data from a dive read with its DVL. @return false (with why) on unusable data.
bool identificationDataFromDive(const Dive& dive, IdentificationData* data, std::string* error);

struct IdentifyOptions {
  /// Multiple-shooting segment length (s). Long against the slowest velocity mode the filter
  /// relies on: sway near zero sideslip, where the quadratic drag vanishes, decays in 10-20 s,
  /// so in a 10 s segment its free initial state carried the steady sway the filter integrates
  /// without a DVL; 30 s is also one TDMA cycle, the horizon over which the filter's velocity
  /// comes from the model alone. Measured in can_tools/README.md ("Segment length").
  double segment_s = 30.0;
  /// Least segmented fit data a dive must give (s): the 10 segments of 10 s required before.
  double min_fit_s = 100.0;
  double step_s = 0.1;           ///< RK4 step inside a segment (s)
  double fit_fraction = 0.75;    ///< first part of the dive used to fit; the rest is held out
  double min_depth_m = 1.0;      ///< segments only while this deep (m)
  double max_gap_s = 1.0;        ///< a DVL gap longer than this ends a segment (s)
  double sigma_dvl = 0.014;      ///< (m/s)
  double sigma_rate = 0.02;      ///< AHRS-derived body rates (rad/s)
  double huber_sigmas = 2.5;     ///< robust loss scale, in units of sigma
  bool linear_drag = true;       ///< identify sway/heave/yaw/pitch linear drag
  bool thrust_advance = true;    ///< identify the speed-dependent thrust term
  bool estimate_current = true;  ///< a constant water current (n, e)
  /// Prior standard deviation (unitless) of the propeller's operating point r = J / J0 at the
  /// dive's cruise speed and propeller speed (centred as prop_diameter_m says). At one propeller
  /// speed and no current the data fix only the total speed damping (drag slope plus thrust
  /// loss), not the split between them, and the split decides how much an along-track current
  /// changes the speed over ground. <= 0: no such prior.
  double sigma_advance_ratio = 0.05;
  /// Where that prior is centred: with the propeller diameter known (> 0, m), at
  /// r = wake * u / (n D) / J0 for the cruise surge u and propeller speed n (rev/s); otherwise
  /// at the prior model's own r. J0 is the zero-thrust advance ratio (Wageningen B-series at
  /// pitch ratio 1: about 1.07) and wake the advance-speed factor (REMUS: 0.944, Allen 2000).
  double prop_diameter_m = 0.0;
  double prop_j0 = 1.07;
  double prop_wake = 0.944;
  int max_iterations = 30;
  /// Stop the solver after this long per dive (s): the cap is this times the number of dives,
  /// because the cost of one iteration grows with the number of segments.
  double max_solver_s = 45.0;
  int threads = 2;
  bool verbose = true;  ///< progress on stderr
};

struct ParameterReport {
  std::string name;
  bool free = false;
  double prior = 0.0, value = 0.0, sigma = 0.0;  ///< sigma < 0 when not available
  double lower = 0.0, upper = 0.0;
};

/// What the fit says about one dive of a (multi-dive) identification.
struct DiveIdentification {
  std::string name;
  int segments = 0;
  int dvl_samples = 0;        ///< DVL samples inside the segments
  double fit_begin_t = 0.0;   ///< first DVL sample (s, UTC)
  double fit_end_t = 0.0;     ///< fit data before, held-out after (s, UTC)
  double fit_dvl_rmse = 0.0;  ///< in-sample velocity RMSE of this dive's segments (m/s)
  Eigen::Vector2d current = Eigen::Vector2d::Zero();  ///< its constant water current (m/s, n e)
  /// 1-sigma of the current from the covariance (m/s, n e); negative when not available.
  Eigen::Vector2d current_sigma = Eigen::Vector2d::Constant(-1.0);
};

struct IdentifyResult {
  can_nav::core::VehicleModel model;
  Eigen::Vector2d current = Eigen::Vector2d::Zero();  ///< the first dive's (m/s, n e)
  std::vector<DiveIdentification> dives;              ///< one per input dive, in input order
  std::vector<ParameterReport> params;
  std::vector<std::string> correlated;  ///< "a ~ b (rho = 0.97)" for |rho| > 0.95
  /// Covariance of the free coefficients (units of the coefficients, squared), marginal over
  /// the segments' initial states and the currents; rows and columns in the order of
  /// covariance_index (coefficient indices, ascending). Empty when not available.
  Eigen::MatrixXd covariance;
  std::vector<int> covariance_index;
  int segments = 0, iterations = 0;  ///< segments of all dives
  double fit_end_t = 0.0;            ///< the first dive's: fit before, held-out after (s, UTC)
  double initial_cost = 0.0, final_cost = 0.0;
  double fit_dvl_rmse = 0.0;  ///< in-sample velocity RMSE over all dives (m/s)
  /// Cruise point pooled over all dives (median DVL surge, m/s; median propeller speed, rad/s)
  /// and the propeller's r = k u / (beta w) there for the prior and the identified model (0
  /// without a thrust loss).
  double cruise_surge = 0.0, cruise_prop_speed = 0.0;
  double advance_ratio_prior = 0.0, advance_ratio = 0.0;
  double wall_s = 0.0;
  std::string solver_report;
};

/// The prior identify starts from without a vehicle file: can_nav's REMUS-class prior, with the
/// propeller's advance speed through the water, as for a real propeller (and the benchmark
/// dives' simulator since lawnmower_current_a was regenerated: at a fixed 780 rpm its vehicle
/// makes about 1.30 m/s through the water up-current and down-current alike).
can_nav::core::VehicleModel defaultIdentificationPrior();

/// Runs the identification on several dives of one vehicle: one parameter set, one constant
/// current per dive. @param prior starting point and prior (geometry, masses).
/// @return false with *error (naming the dive when one is unusable) on failure.
bool identify(const std::vector<IdentificationData>& dives,
              const can_nav::core::VehicleModel& prior, const IdentifyOptions& opt,
              IdentifyResult* result, std::string* error);

/// One dive: identify({data}, ...).
bool identify(const IdentificationData& data, const can_nav::core::VehicleModel& prior,
              const IdentifyOptions& opt, IdentifyResult* result, std::string* error);

}  // namespace can_tools
