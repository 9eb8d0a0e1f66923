#pragma once

/// @file
/// The simulated ship of sim.launch: a constant-speed track through waypoints, and the GPS that
/// sees it with white noise. ROS-free (standard library and can_nav's GeographicLib frame).
/// Time is seconds since the track started; positions are local NED (m) about a geodetic origin.

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "can_nav/core/local_frame.h"

namespace can_sim {
namespace ship {

/// A track of the ship. Units on every field.
struct ShipTrackParams {
  double origin_lat_deg = 0.0;  ///< geodetic origin of the waypoints' NED frame (deg, WGS-84)
  double origin_lon_deg = 0.0;  ///< (deg, WGS-84)
  /// Waypoints (north, east) (m) from the origin, flown in order at constant speed.
  std::vector<std::pair<double, double>> waypoints_ne;
  double speed_mps = 1.5;  ///< speed over ground along the track (m/s), > 0
  /// true: after the last waypoint the ship heads back to the first (a closed circuit);
  /// false: it stops at the last waypoint and stays there.
  bool loop = true;
  double transducer_depth_m = 1.0;  ///< modem transducer depth (m, positive down), >= 0
};

/// Where the ship is at one time.
struct ShipSample {
  double north_m = 0.0, east_m = 0.0;              ///< local NED position (m)
  double vel_north_mps = 0.0, vel_east_mps = 0.0;  ///< NED velocity over ground (m/s)
  double lat_deg = 0.0, lon_deg = 0.0;             ///< the same position, WGS-84 (deg)
};

/// Piecewise-linear constant-speed track. The heading changes instantly at a waypoint (the
/// filter's ship model is constant velocity with process noise, so corners are a realistic
/// test of it).
class ShipTrack {
 public:
  /// @return false with *error when the parameters cannot describe a track: fewer than two
  ///         waypoints, a non-finite value, speed <= 0, zero total length, origin out of range.
  static bool validate(const ShipTrackParams& p, std::string* error);

  /// @param p must pass validate() (the constructor does not check it again).
  explicit ShipTrack(const ShipTrackParams& p);

  /// Position and velocity @p elapsed_s seconds after the start (s). Before the start the ship
  /// waits at the first waypoint.
  ShipSample at(double elapsed_s) const;

  /// Length of one pass (m): through every waypoint, plus the closing leg when looping.
  double length() const { return cumulative_.back(); }

  const ShipTrackParams& params() const { return p_; }
  /// The waypoints' local NED frame.
  const can_nav::core::LocalFrame& frame() const { return frame_; }

 private:
  ShipTrackParams p_;
  std::vector<std::pair<double, double>> points_;  // the waypoints, closed when looping
  std::vector<double> cumulative_;                 // distance along the track at each point (m)
  can_nav::core::LocalFrame frame_;
};

/// A GPS receiver on the ship: independent Gaussian noise per horizontal axis, seeded so that a
/// run can be repeated.
class NoisyGps {
 public:
  /// @param sigma_m 1-sigma horizontal noise per axis (m), >= 0. @param seed generator seed.
  NoisyGps(double sigma_m, uint32_t seed) : sigma_m_(sigma_m), gen_(seed), normal_(0.0, 1.0) {}

  /// The true position plus noise, in the track's frame; lat/lon follow from the noisy NED.
  ShipSample measure(const ShipSample& truth, const can_nav::core::LocalFrame& frame);

  double sigma() const { return sigma_m_; }

 private:
  double sigma_m_;
  std::mt19937 gen_;
  std::normal_distribution<double> normal_;
};

}  // namespace ship
}  // namespace can_sim
