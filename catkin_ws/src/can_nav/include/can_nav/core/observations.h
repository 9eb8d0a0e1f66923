#pragma once

/// @file
/// Observation models h(x) and their Jacobians H = dh/dx over the full state (see state.h).
/// Frames: world NED, body FRD; units m, rad, m/s. Jacobians come from automatic
/// differentiation over the few states each model touches; tests compare them with numerical
/// differences.

#include <vector>

#include <Eigen/Core>

#include "can_nav/core/state.h"

namespace can_nav {
namespace core {

/// A predicted measurement and its Jacobian.
struct Prediction {
  Eigen::VectorXd h;      ///< predicted measurement
  Eigen::MatrixXd H;      ///< dh/dx, rows = measurement size, cols = state size
  std::vector<int> cols;  ///< the only columns of H that can be non-zero (ascending, unique)
};

/// OWTT range, eq. (37)-(41): the 3-D distance between the vehicle now (TOA) and the ship clone
/// taken at TOL, times (1 + s) with the range-scale state s (StateLayout::has_range_scale). @param
/// clone_index index of the clone's first state (StateLayout::clone).
/// @param ship_depth ship transducer depth, positive down (m).
/// @param vehicle_offset a constant added to the vehicle's position (m, NED): for a range fused
///        after its TOA, where the vehicle was then relative to where it is now.
Prediction predictRange(const Eigen::VectorXd& x, const StateLayout& layout, int clone_index,
                        double ship_depth,
                        const Eigen::Vector3d& vehicle_offset = Eigen::Vector3d::Zero());

/// Range-rate, eq. (42)-(46): d(range)/dt = (dp . dv) / |dp|, positive when opening. dv is the
/// vehicle's world velocity over ground (R (nu + [du dv 0]) + current) minus the ship clone's;
/// times (1 + s) with the range-scale state, as the range.
/// @param scaled false for a range-rate that is not a Doppler shift turned into m/s with the
///        ranges' sound speed (then the scale state does not touch it).
Prediction predictRangeRate(const Eigen::VectorXd& x, const StateLayout& layout, int clone_index,
                            double ship_depth, bool scaled = true);

/// The vehicle's motion now, as a vehicle clone holds it and a deferred range-rate needs it:
/// rows [n e v_n v_e d v_d], position (m) and velocity over ground (m/s), world NED. The first
/// four are a CloneKind::kVehicle block.
Prediction predictVehicleMotion(const Eigen::VectorXd& x, const StateLayout& layout);

/// Range-rate (m/s, positive when opening) from a vehicle clone taken at TOA and a ship clone
/// taken at TOL, both kShipDim blocks [n e v_n v_e]. The vertical part is taken as known:
/// @param vertical_offset vehicle depth at TOA minus ship transducer depth (m, down).
/// @param vertical_velocity vehicle's velocity over ground, down, at TOA (m/s); the ship's is 0.
/// @param scale_index the range-scale state's index (StateLayout::rangeScale), or -1 for none.
Prediction predictClonedRangeRate(const Eigen::VectorXd& x, int vehicle_clone_index,
                                  int ship_clone_index, double vertical_offset,
                                  double vertical_velocity, int scale_index = -1);

/// Depth, positive down (m).
Prediction predictDepth(const Eigen::VectorXd& x, const StateLayout& layout);

/// Attitude sensor [roll, pitch, heading] (rad). heading = yaw + bias when the bias is estimated.
Prediction predictAttitude(const Eigen::VectorXd& x, const StateLayout& layout);

/// DVL bottom-track velocity over ground, body FRD (m/s): nu + [du dv 0] + R^T [c_n c_e 0]
/// (the model velocity error only when estimated).
Prediction predictDvl(const Eigen::VectorXd& x, const StateLayout& layout);

/// Covariance of [velocity over ground u v w, rates p q r] (body FRD; m^2/s^2, rad^2/s^2):
/// P propagated through predictDvl's model (water velocity plus the current) and the rates.
Eigen::Matrix<double, 6, 6> twistCovariance(const Eigen::VectorXd& x, const Eigen::MatrixXd& P,
                                            const StateLayout& layout);
/// The same from predictDvl(x, layout) already evaluated (`ground_velocity`).
Eigen::Matrix<double, 6, 6> twistCovariance(const Prediction& ground_velocity,
                                            const Eigen::MatrixXd& P);

/// Horizontal position [n e] (m) of the vehicle.
Prediction predictVehiclePosition(const Eigen::VectorXd& x, const StateLayout& layout);

/// Horizontal position [n e] (m) of the ship block starting at ship_index (current or a clone).
Prediction predictShipPosition(const Eigen::VectorXd& x, const StateLayout& layout, int ship_index);

/// Body-frame velocity over ground (m/s, FRD) of the vehicle: nu + [du dv 0] + R^T [c_n c_e 0].
Eigen::Vector3d groundVelocityBody(const Eigen::VectorXd& x, const StateLayout& layout);

}  // namespace core
}  // namespace can_nav
