#pragma once

/// @file
/// YAML files of the estimator: the vehicle model (written by `identify`, read by `evaluate` and
/// the nodelet) and the filter parameters. Not part of the ROS-free core's dependency set
/// (it needs yaml-cpp), and not ROS either, so offline tools can use it.

#include <string>
#include <vector>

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
/// Keys carry their unit (`sigma_range_m`, `tdma_cycle_s`, ...; CONTRIBUTING.md); a key's old
/// name (`sigma_range`) is still read, and the old one wins when both are set.
/// @param apply_estimator_key when false, the file's `estimator` key is ignored (a caller that
///        already chose the variant, e.g. from its command line, keeps it).
/// @param warnings if not null, gets one line per key read under its old name.
bool loadNavParams(const std::string& path, core::NavParams* params, std::string* error,
                   bool apply_estimator_key = true, std::vector<std::string>* warnings = nullptr);

/// The same from YAML text (e.g. a parameter-server map written out as YAML). @param source
/// names it in error messages (e.g. "~nav").
bool loadNavParamsFromYaml(const std::string& yaml, const std::string& source,
                           core::NavParams* params, std::string* error,
                           bool apply_estimator_key = true,
                           std::vector<std::string>* warnings = nullptr);

/// Names and values of every parameter that differs between a and b; empty when equal.
std::string diffNavParams(const core::NavParams& a, const core::NavParams& b);

}  // namespace can_nav
