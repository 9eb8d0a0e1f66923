#pragma once

/// @file
/// The paper's figures as PNG: XY track with 3-sigma ellipses, XY error against time, and
/// velocity against the DVL. Truth and DVL are read here, after the run, for plotting only.

#include <string>
#include <vector>

#include "can_tools/evaluation.h"

namespace can_tools {

/// XY track (east right, north up): truth, estimate, 3-sigma ellipses at acoustic updates,
/// the ship, and the vehicle's own DR when the dive has it. `other` (may be null): a second
/// run's track overlaid (smooth draws the filtered run under the smoothed one).
bool trackFigure(const Dive& dive, const RunResult& run, const std::string& path,
                 std::string* error, const RunResult* other = nullptr);

/// One XY error curve per run, against time since the first sample (min).
struct ErrorSeries {
  std::string label;
  std::vector<double> t, err;
};
bool errorFigure(const std::vector<ErrorSeries>& series, const std::string& title,
                 const std::string& path, std::string* error);

/// Estimated surge and sway over ground against the DVL (skipped when the dive has no DVL).
bool velocityFigure(const Dive& dive, const RunResult& run, const std::string& path,
                    std::string* error);

/// Consistency against time, on a log10 axis so that gated outliers (NIS in the thousands) do
/// not flatten the rest: XY NEES with the 3-sigma line (11.83) and its expected value (2) when
/// metrics (from truth) are given; range NIS of every range the filter tested, accepted and
/// gated marked apart, with its expected value (1). Values are clipped to [1e-2, 1e4].
bool consistencyFigure(const RunResult& run, const Metrics* metrics, const std::string& title,
                       const std::string& path, std::string* error);

}  // namespace can_tools
