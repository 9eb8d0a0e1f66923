#pragma once

/// @file
/// Layout of the filter state, eq. (1), with this project's optional states:
///   [ vehicle (12) | current c_n c_e (2, optional) | heading bias (1, optional) |
///     model velocity error du dv (2, optional) | current rate dc_n dc_e (2, optional) |
///     range scale (1, optional) | range bias (1, optional) | ship n e v_n v_e (4) |
///     clone 1 (4) | ... | clone k (4) ]
/// Units: m, rad, m/s, rad/s; world NED, body FRD. The vehicle's delayed state at TOA is the
/// current state, because measurements are processed in time order (TOA = now); the ship
/// needs clones at TOL (delayed-state augmentation, Webster et al. 2012). A range-rate fused
/// after its TOA (NavParams::range_rate_lag) also clones the vehicle's horizontal position and
/// velocity over ground at TOA.

#include <cstdint>
#include <vector>

#include "can_nav/core/process_model.h"

namespace can_nav {
namespace core {

/// Offsets of the model velocity error block: the vehicle's velocity through the water minus
/// the one its velocity source (the dynamic model) predicts, body FRD surge and sway (m/s).
enum ModelErrorIndex : int { kErrU = 0, kErrV, kModelErrorDim };

/// Ship block offsets.
enum ShipIndex : int { kShipN = 0, kShipE, kShipVn, kShipVe, kShipDim };

/// Index bookkeeping for the state vector.
struct StateLayout {
  bool has_current = false;
  bool has_bias = false;
  bool has_model_error = false;
  /// The model error's frame: false, body surge and sway (so a pitched vehicle's surge error
  /// also moves its depth); true, level (along the heading and across it, in the horizontal
  /// plane: depth never sees it). See NavParams::model_error_level.
  bool model_error_level = false;
  bool has_current_rate = false;  ///< only with has_current
  /// The ranges' scale error s: a range measures (1 + s) times the distance (a sound speed
  /// that is wrong by -s c), and a range-rate (1 + s) times the range's rate of change.
  bool has_range_scale = false;
  /// The ranges' constant error b (m): a range reads (1 + s) times the distance plus b, as a
  /// fixed clock offset between the two modems, or a launch latency nobody measured, makes it.
  bool has_range_bias = false;
  /// Size of the vehicle block that the process model propagates (12 or 14 with current).
  int vehicleBlock() const { return has_current ? kVehicleWithCurrentDim : kVehicleDim; }
  /// Index of c_n (c_e follows), or -1.
  int current() const { return has_current ? kCurrentN : -1; }
  /// Index of the heading bias, or -1.
  int bias() const { return has_bias ? vehicleBlock() : -1; }
  /// Index of the model velocity error's surge component (sway follows), or -1.
  int modelError() const { return has_model_error ? vehicleBlock() + (has_bias ? 1 : 0) : -1; }
  /// Index of the current's rate of change d c_n / dt (d c_e / dt follows), or -1.
  int currentRate() const {
    return has_current_rate
               ? vehicleBlock() + (has_bias ? 1 : 0) + (has_model_error ? kModelErrorDim : 0)
               : -1;
  }
  /// Index of the range scale s (dimensionless), or -1.
  int rangeScale() const { return has_range_scale ? afterCurrentRate() : -1; }
  /// Index of the range bias b (m), or -1.
  int rangeBias() const {
    return has_range_bias ? afterCurrentRate() + (has_range_scale ? 1 : 0) : -1;
  }
  /// Index of the ship block.
  int ship() const {
    return afterCurrentRate() + (has_range_scale ? 1 : 0) + (has_range_bias ? 1 : 0);
  }
  /// Size of the state without clones.
  int base() const { return ship() + kShipDim; }
  /// Index of clone i (0-based, in creation order).
  int clone(int i) const { return base() + kShipDim * i; }

 private:
  int afterCurrentRate() const {
    return vehicleBlock() + (has_bias ? 1 : 0) + (has_model_error ? kModelErrorDim : 0) +
           (has_current_rate ? 2 : 0);
  }
};

/// What a clone block holds. Both kinds are kShipDim long, so every clone has the same layout.
enum class CloneKind {
  kShip,     ///< the ship block [n e v_n v_e] at a time of launch (m, m/s, NED)
  kVehicle,  ///< the vehicle's [n e] and horizontal velocity over ground [v_n v_e] at a TOA
};

/// A clone: a block of kShipDim states frozen at `time`, correlated with the rest through P.
struct CloneInfo {
  double time = 0.0;  ///< the TOL (ship) or TOA (vehicle) it was taken at (s, UTC)
  CloneKind kind = CloneKind::kShip;
  uint64_t id = 0;  ///< unique within a Navigator: what a deferred range-rate refers to
};

}  // namespace core
}  // namespace can_nav
