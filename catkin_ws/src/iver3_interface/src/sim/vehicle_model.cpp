#include "iver3_interface/sim/vehicle_model.h"

#include <algorithm>
#include <cmath>

namespace iver3_interface {
namespace sim {

void SimpleVehicleModel::step(const ActuatorInput& in, double dt) {
  if (!(dt > 0) || !std::isfinite(dt)) return;
  // Sub-steps keep the explicit Euler integration stable for any caller step.
  const int n = std::max(1, static_cast<int>(std::ceil(dt / 0.01)));
  const double h = dt / n;
  const double rudder = 0.5 * (in.fins_rad[0] + in.fins_rad[1]);
  const double elevator = 0.5 * (in.fins_rad[2] + in.fins_rad[3]);
  for (int i = 0; i < n; ++i) {
    const double u_ss = p_.speed_per_prop * in.prop_radps;
    s_.u_mps += h * (u_ss - s_.u_mps) / p_.tau_surge_s;
    const double r_ss = p_.yaw_gain * rudder * s_.u_mps;
    s_.r_radps += h * (r_ss - s_.r_radps) / p_.tau_yaw_s;
    // Positive elevator pitches the nose down (FORMAT.md).
    const double q_ss = -p_.pitch_gain * elevator * s_.u_mps - p_.pitch_restoring * s_.pitch_rad;
    s_.q_radps += h * (q_ss - s_.q_radps) / p_.tau_pitch_s;
    s_.heading_rad = std::fmod(s_.heading_rad + h * s_.r_radps, 2.0 * M_PI);
    if (s_.heading_rad < 0) s_.heading_rad += 2.0 * M_PI;
    s_.pitch_rad = std::clamp(s_.pitch_rad + h * s_.q_radps, -p_.max_pitch_rad, p_.max_pitch_rad);
    const double horiz = s_.u_mps * std::cos(s_.pitch_rad);
    s_.north_m += h * horiz * std::cos(s_.heading_rad);
    s_.east_m += h * horiz * std::sin(s_.heading_rad);
    s_.depth_m += h * (-s_.u_mps * std::sin(s_.pitch_rad) - p_.buoyancy_rise_mps);
    if (s_.depth_m < 0) s_.depth_m = 0;
    if (s_.depth_m > p_.water_depth_m) {
      // Grounded: the seabed stops the vehicle.
      s_.depth_m = p_.water_depth_m;
      s_.u_mps = std::min(s_.u_mps, 0.0);
    }
  }
  s_.roll_rad = 0.0;
}

double SimpleVehicleModel::altitudeM() const {
  return std::max(0.0, p_.water_depth_m - s_.depth_m);
}

}  // namespace sim
}  // namespace iver3_interface
