/**
 * @file vehicle_model.h
 * @brief The vehicle model interface used by the frontseat simulator.
 *
 * The simulator only talks to VehicleModel, so the protocol side does not depend on the
 * dynamics. The implementation is CanNavVehicleModel (can_nav_vehicle_model.h); test harnesses
 * (the fuzzer) may plug in their own.
 */
#pragma once

#include <array>

namespace can_sim {
namespace frontseat {

/** Vehicle state. Local tangent plane NED (m), body FRD, Euler Z-Y-X (rad). */
struct VehicleState {
  double north_m = 0.0;      ///< (m) from the simulator origin
  double east_m = 0.0;       ///< (m)
  double depth_m = 0.0;      ///< (m, positive down)
  double roll_rad = 0.0;     ///< starboard-down positive (rad)
  double pitch_rad = 0.0;    ///< nose-up positive (rad)
  double heading_rad = 0.0;  ///< clockwise from north (rad)
  double u_mps = 0.0;        ///< surge speed through the water, FRD x (m/s)
  double v_mps = 0.0;        ///< sway speed through the water, FRD y (m/s)
  double w_mps = 0.0;        ///< heave speed through the water, FRD z (m/s)
  double p_radps = 0.0;      ///< roll rate, FRD (rad/s)
  double q_radps = 0.0;      ///< pitch rate, FRD (rad/s)
  double r_radps = 0.0;      ///< yaw rate, FRD (rad/s)
};

/** Actual actuator inputs to the model. */
struct ActuatorInput {
  /** top, bottom, port, starboard (rad); FORMAT.md signs: + rudder turns to starboard,
   * + elevator pitches nose down. */
  std::array<double, 4> fins_rad{{0, 0, 0, 0}};
  double prop_radps = 0.0;  ///< propeller speed (rad/s, positive ahead)
};

/** A vehicle model the simulator can step. */
class VehicleModel {
 public:
  virtual ~VehicleModel() = default;
  /** @brief Set the state. */
  virtual void reset(const VehicleState& s) = 0;
  /** @brief Advance by @p dt_s (s) under constant @p in. */
  virtual void step(const ActuatorInput& in, double dt_s) = 0;
  /** @return the current state. */
  virtual const VehicleState& state() const = 0;
  /** @return height above the seabed (m), what the altimeter would read. */
  virtual double altitudeM() const = 0;
};

}  // namespace frontseat
}  // namespace can_sim
