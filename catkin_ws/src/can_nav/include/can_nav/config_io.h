#pragma once

/// @file
/// YAML files of the estimator: the vehicle model (written by `identify`, read by `evaluate` and
/// the nodelet) and the filter parameters. Not part of the ROS-free core's dependency set
/// (it needs yaml-cpp), and not ROS either, so offline tools can use it.

#include <string>

#include "can_nav/core/params.h"
#include "can_nav/core/vehicle_model.h"

namespace can_nav {

/// Reads a model file. Every coefficient is required; a missing or malformed key fails with
/// its name in *error. @return false on failure, *model unchanged.
bool loadVehicleModel(const std::string& path, core::VehicleModel* model, std::string* error);

/// Writes a model file, with units on every key. @param comment a header line (e.g. provenance).
bool saveVehicleModel(const std::string& path, const core::VehicleModel& model,
                      const std::string& comment, std::string* error);

/// Overlays the keys of a parameter file on *params (keys are NavParams field names, plus
/// `estimator`). An unknown key is an error, so a typo cannot silently fall back to a default.
/// The keys may also sit under a single top-level `nav:` map (the launch-overlay form).
/// @param apply_estimator_key when false, the file's `estimator` key is ignored (a caller that
///        already chose the variant, e.g. from its command line, keeps it).
bool loadNavParams(const std::string& path, core::NavParams* params, std::string* error,
                   bool apply_estimator_key = true);

/// The same from YAML text (e.g. a parameter-server map written out as YAML). @param source
/// names it in error messages (e.g. "~nav").
bool loadNavParamsFromYaml(const std::string& yaml, const std::string& source,
                           core::NavParams* params, std::string* error,
                           bool apply_estimator_key = true);

/// Names and values of every parameter that differs between a and b; empty when equal.
std::string diffNavParams(const core::NavParams& a, const core::NavParams& b);

}  // namespace can_nav
