#include "can_sim/core/can_nav_vehicle_model.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "can_nav/config_io.h"
#include "can_nav/core/process_model.h"
#include "can_nav/core/vehicle_model.h"
#include "iver3_interface/core/conversions.h"

namespace can_sim {
namespace frontseat {

namespace cc = can_nav::core;

std::unique_ptr<CanNavVehicleModel> CanNavVehicleModel::create(const cc::VehicleModel& model,
                                                               const CanNavModelOptions& opt,
                                                               std::string* error) {
  const std::string why = model.validate();
  if (!why.empty()) {
    *error = "unusable vehicle model: " + why;
    return nullptr;
  }
  if (!(opt.water_depth_m > 0) || !std::isfinite(opt.water_depth_m) ||
      !std::isfinite(opt.current_n_mps) || !std::isfinite(opt.current_e_mps) ||
      !(opt.max_step_s > 0) || !std::isfinite(opt.max_step_s)) {
    *error = "bad simulation options (water_depth_m > 0, finite current, max_step_s > 0)";
    return nullptr;
  }
  // can_nav feeds VehicleInput::fin[j] to geometry.fins[j], in whatever order the model file
  // lists them; matching by name keeps a reordered file from silently swapping rudder and
  // elevator.
  static const char* kNames[4] = {"top", "bottom", "port", "starboard"};
  std::unique_ptr<CanNavVehicleModel> m(new CanNavVehicleModel());
  const auto& fins = model.geometry.fins;
  if (fins.size() != 4) {
    *error = "the vehicle model needs exactly 4 fins (top, bottom, port, starboard), it has " +
             std::to_string(fins.size());
    return nullptr;
  }
  std::array<bool, 4> used{{false, false, false, false}};
  for (std::size_t j = 0; j < 4; ++j) {
    int src = -1;
    for (int i = 0; i < 4; ++i) {
      if (fins[j].name == kNames[i]) src = i;
    }
    if (src < 0 || used[src]) {
      *error = "vehicle model fin '" + fins[j].name +
               "': fins must be named top, bottom, port and starboard, each once";
      return nullptr;
    }
    used[src] = true;
    m->fin_source_[j] = src;
  }
  m->opt_ = opt;
  // Always with the current states: a zero current costs nothing and keeps one code path.
  m->process_ = cc::makeDynamicModel(model, true, opt.max_step_s);
  m->reset(VehicleState());
  return m;
}

std::unique_ptr<CanNavVehicleModel> CanNavVehicleModel::fromFile(const std::string& path,
                                                                 const CanNavModelOptions& opt,
                                                                 std::string* error) {
  cc::VehicleModel model;
  std::string err;
  if (!can_nav::loadVehicleModel(path, &model, &err)) {
    *error = "cannot load vehicle model: " + err;
    return nullptr;
  }
  auto m = create(model, opt, &err);
  if (!m) *error = path + ": " + err;
  return m;
}

CanNavVehicleModel::~CanNavVehicleModel() = default;

void CanNavVehicleModel::reset(const VehicleState& s) {
  x_ = {{s.north_m, s.east_m, s.depth_m, s.roll_rad, s.pitch_rad, s.heading_rad, s.u_mps, s.v_mps,
         s.w_mps, s.p_radps, s.q_radps, s.r_radps, opt_.current_n_mps, opt_.current_e_mps}};
  syncState();
}

void CanNavVehicleModel::step(const ActuatorInput& in, double dt_s) {
  if (!(dt_s > 0) || !std::isfinite(dt_s)) return;
  // The one conversion from the simulator's actuators to can_nav's input. Units already agree
  // (fin angles rad, propeller rad/s, + ahead) and so do the signs: both follow FORMAT.md
  // (+rudder turns to starboard, +elevator pitches nose down), because the model file's
  // per-fin `sign` maps that convention onto each fin's geometry. Only the order may differ.
  cc::VehicleInput vin;
  for (int j = 0; j < 4; ++j) {
    const double a = in.fins_rad[fin_source_[j]];
    vin.fin[j] = std::isfinite(a) ? a : 0.0;
  }
  vin.prop_speed = std::isfinite(in.prop_radps) ? in.prop_radps : 0.0;
  Eigen::Map<Eigen::VectorXd> x(x_.data(), static_cast<Eigen::Index>(x_.size()));
  process_->propagate(vin, dt_s, x, nullptr);
  if (x_[cc::kPosD] < 0) {
    // No surface hydrodynamics in can_nav: the vehicle skims the surface instead of flying.
    x_[cc::kPosD] = 0.0;
  } else if (x_[cc::kPosD] > opt_.water_depth_m) {
    x_[cc::kPosD] = opt_.water_depth_m;
    for (int i = cc::kVelU; i <= cc::kVelW; ++i) x_[i] = 0.0;
  }
  syncState();
}

void CanNavVehicleModel::syncState() {
  s_.north_m = x_[cc::kPosN];
  s_.east_m = x_[cc::kPosE];
  s_.depth_m = x_[cc::kPosD];
  s_.roll_rad = x_[cc::kRoll];
  s_.pitch_rad = x_[cc::kPitch];
  // NED yaw is the compass heading; the simulator reports it in [0, 2 pi).
  s_.heading_rad = iver3_interface::wrapTwoPi(x_[cc::kYaw]);
  s_.u_mps = x_[cc::kVelU];
  s_.v_mps = x_[cc::kVelV];
  s_.w_mps = x_[cc::kVelW];
  s_.p_radps = x_[cc::kRateP];
  s_.q_radps = x_[cc::kRateQ];
  s_.r_radps = x_[cc::kRateR];
}

double CanNavVehicleModel::altitudeM() const {
  return std::max(0.0, opt_.water_depth_m - s_.depth_m);
}

}  // namespace frontseat
}  // namespace can_sim
