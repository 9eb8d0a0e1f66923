/**
 * @file status_builder.h
 * @brief The vehicle side of the status uplink: keeps the latest estimate, filter health and
 * frontseat state, and turns them into the next StatusReport. ROS-free.
 */
#pragma once

#include <cstdint>
#include <string>

#include "can_fleet/core/status_packet.h"

namespace can_fleet {
namespace core {

/// The navigation estimate, in the map frame (ENU at the shared origin).
struct NavEstimate {
  double time_s = 0.0;                 ///< UTC epoch time it refers to (s)
  double east_m = 0.0, north_m = 0.0;  ///< m
  double depth_m = 0.0;                ///< positive down (m)
  bool covariance_valid = false;
  double var_east_m2 = 0.0, cov_en_m2 = 0.0, var_north_m2 = 0.0;  ///< horizontal, ENU (m^2)
  bool heading_valid = false;
  double heading_rad = 0.0;  ///< NED, clockwise from north (rad)
  bool speed_valid = false;
  double speed_mps = 0.0;  ///< horizontal speed over ground (m/s)
};

/// The filter's health (can_msgs/NavStatus).
struct NavHealth {
  std::string estimator;  ///< "can_dyn", ..., "dr"
  bool initialized = false;
  bool diverged = false;
  uint64_t ranges_used = 0;  ///< since the filter started
  uint64_t ranges_rejected = 0;
};

/// The frontseat's state (iver3_interface/FrontseatStatus).
struct FrontseatState {
  std::string mode;               ///< UVC mode code (protocols.md A.4)
  std::string error;              ///< UVC error/safety code
  double battery_percent = -1.0;  ///< (%), negative when not reported
  bool backseat_commanding = false;
};

/// Counters of inputs the builder refused.
struct BuilderCounters {
  uint64_t reports = 0;
  uint64_t bad_estimates = 0;    ///< a non-finite position or time: ignored
  uint64_t bad_covariances = 0;  ///< not finite or not PSD: the estimate is kept without it
};

class StatusBuilder {
 public:
  /// @return false (estimate not kept, counted) when its time or position is not finite.
  bool setEstimate(const NavEstimate& e);
  void setHealth(const NavHealth& h);
  void setFrontseat(const FrontseatState& f);

  /**
   * @brief The next report: the latest of each input, its sequence number incremented.
   * @param now_s UTC epoch time (s): the report's time when no estimate came yet
   */
  StatusReport next(double now_s);

  const BuilderCounters& counters() const { return counters_; }
  bool haveEstimate() const { return have_estimate_; }

 private:
  NavEstimate estimate_;
  bool have_estimate_ = false;
  bool ellipse_ok_ = false;
  NavHealth health_;
  bool have_health_ = false;
  FrontseatState frontseat_;
  bool have_frontseat_ = false;
  uint8_t seq_ = 0;
  BuilderCounters counters_;
};

}  // namespace core
}  // namespace can_fleet
