/**
 * @file can_nav_vehicle_model.h
 * @brief The simulator's vehicle: can_nav's CAN-DYN 6-DOF dynamic model.
 *
 * Wraps can_nav::core::makeDynamicModel (M nu_dot + C nu + D nu + g = tau, RK4) so that the
 * frontseat simulator flies the same dynamics the estimator predicts with. The state is the
 * process model's vehicle block with a water current, [n e d roll pitch yaw u v w p q r c_n c_e]
 * (position local NED from the simulator origin, attitude Z-Y-X Euler, velocity relative to the
 * water in body FRD; m, rad, m/s, rad/s).
 *
 * can_nav models the vehicle in unbounded water; the surface and a flat seabed are added here
 * as kinematic constraints (see step()).
 */
#pragma once

#include <array>
#include <memory>
#include <string>

#include "can_sim/core/vehicle_model.h"

namespace can_nav {
namespace core {
struct VehicleModel;
class ProcessModel;
}  // namespace core
}  // namespace can_nav

namespace can_sim {
namespace frontseat {

/** Simulation settings that are not part of the vehicle model file. */
struct CanNavModelOptions {
  double water_depth_m = 30.0;  ///< flat seabed, depth below the surface (m)
  double current_n_mps = 0.0;   ///< constant water current toward north, NED (m/s)
  double current_e_mps = 0.0;   ///< constant water current toward east, NED (m/s)
  double max_step_s = 0.01;     ///< longest RK4 step (s), > 0
};

/** The can_nav dynamic model behind the simulator's VehicleModel interface. */
class CanNavVehicleModel : public VehicleModel {
 public:
  /**
   * @brief Build from an in-memory can_nav model.
   * @param model must pass can_nav's validate() and have exactly four fins named top, bottom,
   *        port and starboard (any order in the file; they are matched to ActuatorInput by name).
   * @param opt simulation settings (water depth > 0, finite current, max_step_s > 0).
   * @param error why not, when null is returned.
   * @return the model at rest at the origin, or null.
   */
  static std::unique_ptr<CanNavVehicleModel> create(const can_nav::core::VehicleModel& model,
                                                    const CanNavModelOptions& opt,
                                                    std::string* error);
  /**
   * @brief Load a can_nav vehicle model file (e.g. can_nav/config/remus_prior_model.yaml).
   * @return null with @p error (file name and reason) when the file is missing, malformed or
   *         the model is unusable.
   */
  static std::unique_ptr<CanNavVehicleModel> fromFile(const std::string& path,
                                                      const CanNavModelOptions& opt,
                                                      std::string* error);
  ~CanNavVehicleModel() override;

  /** @brief Set the full state; the current comes from the options. */
  void reset(const VehicleState& s) override;
  /**
   * @brief Integrate over @p dt_s (s) with @p in held constant. Afterwards the depth is clamped
   * to [0, water_depth_m]; on the seabed the body velocity is zeroed (grounded).
   */
  void step(const ActuatorInput& in, double dt_s) override;
  const VehicleState& state() const override { return s_; }
  double altitudeM() const override;
  const CanNavModelOptions& options() const { return opt_; }

 private:
  CanNavVehicleModel() = default;
  void syncState();

  std::unique_ptr<can_nav::core::ProcessModel> process_;
  /** For each fin of the can_nav model, its index in ActuatorInput::fins_rad. */
  std::array<int, 4> fin_source_{{0, 1, 2, 3}};
  std::array<double, 14> x_{};
  VehicleState s_;
  CanNavModelOptions opt_;
};

}  // namespace frontseat
}  // namespace can_sim
