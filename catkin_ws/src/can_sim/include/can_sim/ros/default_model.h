/**
 * @file default_model.h
 * @brief The frontseat simulator's default vehicle model file, shared by both executables.
 */
#pragma once

#include <ros/package.h>

#include <string>

namespace can_sim {
namespace frontseat {

/**
 * @brief can_nav's shipped prior model (`config/remus_prior_model.yaml`), looked up at run time
 * so that the default works from devel, install or another machine.
 * @return the path, or "" with @p error when can_nav is not found (the workspace not sourced).
 */
inline std::string defaultVehicleModelFile(std::string* error) {
  const std::string can_nav = ros::package::getPath("can_nav");
  if (can_nav.empty()) {
    *error = "package can_nav not found (is the workspace sourced?); pass --model FILE";
    return "";
  }
  return can_nav + "/config/remus_prior_model.yaml";
}

}  // namespace frontseat
}  // namespace can_sim
