#pragma once

/// @file
/// The bound's input from a dive folder and a track (an estimate.csv, or a run of the filter):
/// never truth.csv. Local NED of meta.json's origin; times UTC epoch (s).

#include <string>
#include <vector>

#include "can_tools/bound.h"
#include "can_tools/dataset.h"
#include "can_tools/evaluation.h"

namespace can_tools {

/// The track the bound is linearized along: estimate.csv's columns (velocity over ground, body
/// FRD). var_* are empty when the file has none.
struct BoundTrack {
  std::vector<double> t, north_m, east_m, depth_m, u_mps, v_mps, w_mps;
  std::vector<double> var_north_m2, var_east_m2;
};

/// Reads an estimate.csv (evaluate's format; `smooth` writes the same). @return false with
/// *error naming the file and the line when it is missing or malformed.
bool readBoundTrack(const std::string& path, BoundTrack* track, std::string* error);

/// The track of a run (RunResult::rows).
BoundTrack boundTrackFromRun(const RunResult& run);

/// TOAs of the ranges an estimator accepted, from innovations.csv (rows with sensor `range`
/// and accepted 1). @return false with *error when the file is malformed.
bool readAcceptedRanges(const std::string& innovations_csv, std::vector<double>* toa,
                        std::string* error);

/// The same from a run's innovation rows.
std::vector<double> acceptedRanges(const RunResult& run);

/// The bank's most probable current hypothesis at the end of the dive: from a run's last row,
/// or from the weight_<name> columns of a state.csv (evaluate's). Empty when there is no bank
/// or no weights. @return false with *error when the state.csv is malformed.
std::string mostProbableHypothesis(const RunResult& run);
bool mostProbableHypothesis(const std::string& state_csv, std::string* name, std::string* error);

/// What boundInputFromDive took and left.
struct BoundSelection {
  int ranges_in_dive = 0;  ///< owtt.csv rows
  int ranges_used = 0;     ///< given to the bound
  int ranges_outside = 0;  ///< TOA outside the track's span
  int ranges_refused = 0;  ///< not accepted by the estimator, or outside the gate (see below)
};

/// Builds the bound's input. Ranges: the owtt.csv rows whose TOA is in `accepted` (within
/// 1 ms) when it is given; without it, those within sqrt(gate) sigma of the range the track
/// predicts (sigma: range, ship GPS and the track's own variance along the line of sight).
/// Output rows: each whole second of the track's span when the dive's depth is deeper than
/// surface_depth_m. GPS fixes count only shallower than it, as in the filter.
bool boundInputFromDive(const Dive& dive, const BoundTrack& track,
                        const std::vector<double>* accepted,
                        const can_nav::core::VehicleModel& model,
                        const can_nav::core::NavParams& params, BoundInput* input,
                        BoundSelection* selection, std::string* error);

}  // namespace can_tools
