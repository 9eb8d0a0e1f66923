/**
 * @file vehicle_model.h
 * @brief The vehicle model interface used by the frontseat simulator, and a simple model.
 *
 * The simulator only talks to VehicleModel, so a full 6-DOF model (the can_nav dynamic model,
 * once it exists) can be dropped in without touching the protocol side. SimpleVehicleModel is
 * a deliberately small stand-in written for this package: first-order surge, yaw and pitch
 * responses and kinematic position/depth integration. It is NOT the can_nav model.
 */
#pragma once

#include <array>

namespace iver3_interface {
namespace sim {

/** Vehicle state. Local tangent plane NED (m), body FRD, Euler Z-Y-X (rad). */
struct VehicleState {
  double north_m = 0.0;      ///< (m) from the simulator origin
  double east_m = 0.0;       ///< (m)
  double depth_m = 0.0;      ///< (m, positive down)
  double roll_rad = 0.0;     ///< starboard-down positive (rad)
  double pitch_rad = 0.0;    ///< nose-up positive (rad)
  double heading_rad = 0.0;  ///< clockwise from north (rad)
  double u_mps = 0.0;        ///< surge speed through the water (m/s)
  double r_radps = 0.0;      ///< yaw rate, FRD (rad/s)
  double q_radps = 0.0;      ///< pitch rate, FRD (rad/s)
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

/** Parameters of SimpleVehicleModel (placeholders tuned to Iver3-like behaviour). */
struct SimpleModelParams {
  double speed_per_prop = 1.5 / 125.66;  ///< steady surge per prop speed ((m/s)/(rad/s))
  double tau_surge_s = 3.0;              ///< surge time constant (s)
  double yaw_gain = 1.2;                 ///< steady yaw rate per (rudder rad * m/s) (1/m)
  double tau_yaw_s = 0.8;                ///< yaw-rate time constant (s)
  double pitch_gain = 1.0;               ///< steady pitch rate per (elevator rad * m/s) (1/m)
  double pitch_restoring = 0.6;          ///< metacentric pitch restoring rate (1/s)
  double tau_pitch_s = 0.6;              ///< pitch-rate time constant (s)
  double max_pitch_rad = 0.6;            ///< hard limit of the pitch state (rad)
  double buoyancy_rise_mps = 0.02;       ///< rise rate from positive buoyancy (m/s)
  double water_depth_m = 30.0;           ///< flat seabed depth (m)
};

/** Small first-order model; see file comment. */
class SimpleVehicleModel : public VehicleModel {
 public:
  explicit SimpleVehicleModel(const SimpleModelParams& p = SimpleModelParams()) : p_(p) {}
  void reset(const VehicleState& s) override { s_ = s; }
  void step(const ActuatorInput& in, double dt_s) override;
  const VehicleState& state() const override { return s_; }
  double altitudeM() const override;
  const SimpleModelParams& params() const { return p_; }

 private:
  SimpleModelParams p_;
  VehicleState s_;
};

}  // namespace sim
}  // namespace iver3_interface
