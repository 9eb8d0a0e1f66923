/**
 * @file frontseat_sim.h
 * @brief UVC side of the Remote Helm protocol, for tests and demos without hardware.
 *
 * Answers $OSD polls with the requested sentences, ACKs every command (with the documented
 * error codes for bad values), runs its own heading/depth/speed autopilot and a waypoint
 * mission, and steps a VehicleModel. ROS-free; PtySimServer (frontseat_pty_server.h) puts it
 * on a pty.
 */
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "can_sim/core/vehicle_model.h"
#include "iver3_interface/core/conversions.h"
#include "iver3_interface/protocol/messages.h"
#include "marine_io/heading.h"

namespace can_sim {
namespace frontseat {

// The simulated UVC speaks the driver's own protocol library, with the driver's calibration.
namespace protocol = iver3_interface::protocol;
using iver3_interface::Calibration;
using iver3_interface::kDegToRad;
using iver3_interface::kRadToDeg;
using marine_io::wrapPi;
using marine_io::wrapTwoPi;

/** A mission waypoint. */
struct SimWaypoint {
  double lat_deg = 0.0;    ///< (deg)
  double lon_deg = 0.0;    ///< (deg)
  double depth_m = 0.0;    ///< (m, positive down)
  double speed_mps = 1.0;  ///< (m/s)
};

/** Simulator configuration. */
struct SimConfig {
  protocol::ProtocolOptions proto;
  double origin_lat_deg = 41.5;                  ///< position of north = east = 0 (deg)
  double origin_lon_deg = -70.6;                 ///< (deg)
  std::string mission_name = "sim_mission.mis";  ///< the only mission $OMSTART accepts
  std::vector<SimWaypoint> mission;
  double waypoint_radius_m = 8.0;  ///< waypoint reached inside this radius (m)
  double max_depth_m = 40.0;       ///< UVC safety: deeper set-points are refused, deeper
                                   ///< depth stops the vehicle ("Sed")
  double magdec_rad = -0.2530727;  ///< magnetic declination, east positive (rad): reported in
                                   ///< $OSI, and the $C compass heading is magnetic
  Calibration calibration;         ///< counts <-> angles, same file as the driver
  // Autopilot gains, checked against can_nav's shipped REMUS prior (test_can_nav_model.cpp).
  double heading_kp = 1.0;  ///< rudder per heading error (rad/rad)
  double heading_kd = 1.5;  ///< rudder per yaw rate (rad/(rad/s))
  double depth_kp = 0.15;   ///< pitch set-point per depth error (rad/m)
  double pitch_kp = 1.5;    ///< elevator per pitch error (rad/rad)
  double pitch_kd = 0.8;    ///< elevator per pitch rate (rad/(rad/s))
  /** Prop per speed set-point ((rad/s)/(m/s)): the steady map of can_nav's shipped REMUS prior
   * (thrust and drag are both quadratic, so prop = 62.8 u exactly for that model). */
  double speed_ff = 62.8;
  double speed_kp = 40.0;  ///< prop per speed error ((rad/s)/(m/s))
  /** Prop per integrated speed error ((rad/s)/m): removes the offset when a model file's thrust
   * or drag differs from the feed-forward. */
  double speed_ki = 10.0;
  double speed_i_max_radps = 40.0;      ///< bound of the integral's contribution (rad/s)
  double default_max_pitch_rad = 0.35;  ///< mission max pitch (rad)
};

/** Counters. */
struct SimCounters {
  uint64_t lines = 0;      ///< every line handled
  uint64_t bad_lines = 0;  ///< not parsed, or a UVC-side sentence sent to the UVC
  /** Lines that parsed, by sentence: polls are kOsd, set-points kOms and kOmp. */
  std::map<protocol::SentenceType, uint64_t> received;
  uint64_t acks_ok = 0;     ///< ACKs sent with status 0
  uint64_t acks_error = 0;  ///< ACKs sent with an error
};

/** The frontseat. */
class FrontseatSim {
 public:
  FrontseatSim(const SimConfig& cfg, std::unique_ptr<VehicleModel> model);

  /**
   * @brief Handle one received line.
   * @param now_s UTC epoch (s).
   * @return framed reply lines without a line end (the pty server adds CR LF).
   */
  std::vector<std::string> handleLine(const std::string& line, double now_s);

  /** @brief Run autopilot and model for @p dt_s (s), ending at @p now_s. */
  void step(double dt_s, double now_s);

  const VehicleState& state() const { return model_->state(); }
  /** Current mode code ("S", "N", "A", "W"). */
  const std::string& mode() const { return mode_; }
  /** Current error code ("N", "Sed"). */
  const std::string& error() const { return error_; }
  const SimCounters& counters() const { return counters_; }
  /** The configuration the simulator was built with. */
  const SimConfig& config() const { return cfg_; }
  /** Actuators applied in the last step. */
  const ActuatorInput& actuators() const { return act_; }
  std::size_t waypointIndex() const { return wp_; }
  bool missionRunning() const { return mission_running_; }
  /** @return lat/lon (deg) of the current position. */
  std::pair<double, double> latLon() const;
  /** @brief Place the vehicle. */
  void reset(const VehicleState& s) { model_->reset(s); }

 private:
  struct Goal {
    double heading_rad = 0.0;
    double depth_m = 0.0;
    double speed_mps = 0.0;
    double max_pitch_rad = 0.35;
  };
  std::string ack(int type, int status, int err);
  ActuatorInput autopilot(const Goal& g, double dt_s);
  void toNorthEast(double lat, double lon, double* n, double* e) const;
  protocol::Osi makeOsi() const;

  SimConfig cfg_;
  std::unique_ptr<VehicleModel> model_;
  std::string mode_ = "S";
  std::string error_ = "N";
  bool mission_running_ = false;
  std::vector<SimWaypoint> waypoints_;
  std::size_t wp_ = 0;
  Goal oms_goal_;
  double backseat_until_s_ = 0.0;  // OMS/OMP timeout
  ActuatorInput omp_input_;
  ActuatorInput act_;
  double speed_integral_radps_ = 0.0;  // speed loop integral, already scaled by speed_ki
  double now_s_ = 0.0;
  SimCounters counters_;
};

}  // namespace frontseat
}  // namespace can_sim
