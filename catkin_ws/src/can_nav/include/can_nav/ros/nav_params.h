#pragma once

/// @file
/// The can_nav node's parameters: what it reads from its private namespace (the node's own,
/// NodeParams; the filter's under ~nav, core::NavParams; the vehicle model from ~model_file),
/// how it checks them, and the conversion of ~nav from the parameter server to the one YAML
/// parser the offline tools use. Names, units and defaults: README.md and
/// config/can_nav_node_default.yaml.

#include <string>
#include <vector>

#include <ros/ros.h>

#include "can_nav/core/params.h"
#include "can_nav/core/vehicle_model.h"
#include "can_nav/ros/conversions.h"
#include "marine_io/sound_speed.h"

namespace can_nav {
namespace ros_glue {

/// Node parameters beyond the filter's NavParams (private namespace; units in
/// config/can_nav_node_default.yaml).
struct NodeParams {
  Frames frames;                      ///< output frame ids
  bool publish_tf = true;             ///< broadcast map -> base_link with each odometry
  bool origin_from_first_fix = true;  ///< else the origin_* values below
  double origin_latitude = 0.0;       ///< (deg, WGS-84)
  double origin_longitude = 0.0;      ///< (deg, WGS-84)
  double origin_height = 0.0;         ///< (m, ellipsoid)
  double output_period = 0.1;         ///< minimum message time between outputs (s); 0 = every step
  double time_jump_threshold = 10.0;  ///< a stamp this far behind the newest resets (s)
  double idle_flush_timeout = 2.0;    ///< wall time without input before the buffer is flushed (s)
  double diagnostics_period = 1.0;    ///< wall time between /diagnostics and status (s)
  double input_timeout = 5.0;         ///< wall age after which a required input is stale (s)
  int queue_size = 100;               ///< per subscriber
  int max_queue = 10000;        ///< messages waiting for the worker; the oldest are dropped beyond
  bool publish_markers = true;  ///< ~markers (visualization_msgs/MarkerArray, map, ENU)
  double marker_period = 1.0;   ///< wall time between ~markers messages (s)
  int marker_ellipses = 20;     ///< 3-sigma ellipses kept from past range updates
  int marker_range_circles = 10;    ///< range circles kept, accepted and rejected each
  double track_period = 1.0;        ///< message time between kept track points (s)
  double track_min_distance = 0.5;  ///< distance between kept track points (m)
  int track_max_points = 5000;      ///< per track; the oldest points are dropped beyond
  /// The water's sound speed by depth, from ~sound_speed_profile_file (a CSV, marine_io's
  /// format) or ~sound_speed_profile/{depth_m,sound_speed_mps}; empty: the ranges' own speed.
  /// One that cannot be read is a warning (sound_speed_profile_error), not a failure: the
  /// filter then keeps the ranges' speed with the prior of a constant.
  marine_io::SoundSpeedProfile sound_speed_profile;
  std::string sound_speed_profile_error;
  /// Latitude for a profile given as temperature and salinity (deg; depth -> pressure).
  double sound_speed_profile_latitude = 45.0;
  /// The modem's range-rate is its Doppler shift turned into m/s with the range's sound speed,
  /// so the range scale is in it too; false for a d(range)/dt that is not (a dive replayed from
  /// its CSV files).
  bool range_rate_from_doppler = true;
};

/// Empty when the node parameters are usable; otherwise which ones and why.
std::string validateNodeParams(const NodeParams& p);

/// The filter's parameters from the parameter server's ~nav map, through the same YAML parser
/// as the offline tools (a typo'd key fails here exactly as it does for evaluate).
/// @param warnings if not null, gets one line per key read under its old name.
/// @return false with *error saying which key and why.
bool navParamsFromXmlRpc(const XmlRpc::XmlRpcValue& v, core::NavParams* params, std::string* error,
                         std::vector<std::string>* warnings = nullptr);

/// Reads every parameter from pnh (logging each, and whether it was the default, under the
/// logger `name`). @return false with *error saying which parameter and why; the outputs are
/// then partly filled and not to be used.
bool loadNodeParams(const ::ros::NodeHandle& pnh, const std::string& name, NodeParams* node,
                    core::NavParams* nav, core::VehicleModel* model, std::string* error);

}  // namespace ros_glue
}  // namespace can_nav
