#pragma once

/// @file
/// Writes a benchmark dive as a bag of the project's topics, stamped with the dive's own times,
/// so that the nodes (and bag-based tools) see what they would see on the vehicle. Topics are
/// ROS conventions (ENU/FLU, REP-103); the conversions are can_nav's own.

#include <map>
#include <string>

#include "can_tools/dataset.h"

namespace can_tools {

/// Topic names in the bag (absolute); the defaults are what can_nav_node subscribes to when it
/// runs in the root namespace.
struct BagTopics {
  std::string actuators = "/actuators";  ///< can_msgs/ActuatorState
  std::string imu = "/imu/data";         ///< sensor_msgs/Imu, orientation only
  std::string depth = "/depth";          ///< can_msgs/Depth
  std::string dvl = "/dvl";              ///< can_msgs/Dvl, FLU
  std::string gps = "/gps/fix";          ///< sensor_msgs/NavSatFix, vehicle GPS at the surface
  std::string ship = "/ship/fix";        ///< sensor_msgs/NavSatFix, ship GPS
  std::string owtt = "/owtt";            ///< can_msgs/OwttRange
};

/// @param dive read with or without its DVL (the DVL topic is written only when present).
/// @param counts messages written per topic.
/// @return false with *error when the bag cannot be written or a time is not representable.
bool writeDiveBag(const Dive& dive, const std::string& path, const BagTopics& topics,
                  std::map<std::string, size_t>* counts, std::string* error);

/// Reads a bag of the project's topics back into a Dive, so that evaluate and identify run on
/// recorded data through the same path as on dive folders. The bag has no meta.json: the local
/// origin is the first vehicle GPS fix (else the first ship fix), the sound speed the first
/// range's, the TDMA slots the defaults. Messages that fail the conversions' checks (NaN, no
/// fix, no bottom lock) are skipped and counted in *skipped.
/// @param truth_dir a dive folder whose truth.csv scores the run, or empty; when given, its
///        meta.json sets the local origin and the TDMA plan.
bool diveFromBag(const std::string& path, const BagTopics& topics, const std::string& truth_dir,
                 Dive* dive, std::map<std::string, size_t>* skipped, std::string* error);

}  // namespace can_tools
