#pragma once

/// @file
/// The bound's figures (PNG): the filter's and the smoother's sigma against time, and in the
/// planning mode the planned tracks beside it.

#include <string>

#include "can_tools/bound.h"
#include "can_tools/bound_plan.h"

namespace can_tools {

/// Per-axis sigma (m) of the filtering and smoothing bounds against minutes since the first row.
bool boundFigure(const BoundResult& result, const std::string& title, const std::string& path,
                 std::string* error);

/// The planned tracks (east right, north up; ship ranges marked) beside boundFigure's plot.
bool planFigure(const PlanTracks& tracks, const BoundInput& input, const BoundResult& result,
                const std::string& title, const std::string& path, std::string* error);

}  // namespace can_tools
