#include "can_nav/core/params.h"

#include <cmath>
#include <sstream>

namespace can_nav {
namespace core {

bool parseVariant(const std::string& name, Variant* v) {
  if (name == "can_dyn")
    *v = Variant::kCanDyn;
  else if (name == "can_kin")
    *v = Variant::kCanKin;
  else if (name == "can_kin_dvl")
    *v = Variant::kCanKinDvl;
  else if (name == "can_dyn_dvl")
    *v = Variant::kCanDynDvl;
  else if (name == "dr")
    *v = Variant::kDr;
  else
    return false;
  return true;
}

std::string variantName(Variant v) {
  switch (v) {
    case Variant::kCanDyn:
      return "can_dyn";
    case Variant::kCanKin:
      return "can_kin";
    case Variant::kCanKinDvl:
      return "can_kin_dvl";
    case Variant::kCanDynDvl:
      return "can_dyn_dvl";
    case Variant::kDr:
      return "dr";
  }
  return "unknown";
}

bool parseCurrentHypothesis(const std::string& name, CurrentHypothesis* h) {
  if (name == "changing") {
    *h = CurrentHypothesis::kChanging;
  } else if (name == "steady") {
    *h = CurrentHypothesis::kSteady;
  } else if (name == "none") {
    *h = CurrentHypothesis::kNone;
  } else {
    return false;
  }
  return true;
}

std::string currentHypothesisName(CurrentHypothesis h) {
  switch (h) {
    case CurrentHypothesis::kChanging:
      return "changing";
    case CurrentHypothesis::kSteady:
      return "steady";
    case CurrentHypothesis::kNone:
      return "none";
  }
  return "unknown";
}

NavParams NavParams::forHypothesis(CurrentHypothesis h) const {
  NavParams p = *this;
  p.current_hypotheses.clear();
  p.current_hypothesis_weights.clear();
  p.estimate_current = (h != CurrentHypothesis::kNone);
  p.estimate_current_rate = (h == CurrentHypothesis::kChanging);
  return p;
}

void NavParams::applyVariant(Variant v) {
  variant = v;
  dynamic_model = (v == Variant::kCanDyn || v == Variant::kCanDynDvl);
  use_dvl = (v == Variant::kCanKinDvl || v == Variant::kCanDynDvl || v == Variant::kDr);
  use_ranges = (v != Variant::kDr);
  use_range_rate = use_ranges;
  // Dead reckoning has nothing that could observe a bias or a current: it is the vehicle's
  // conventional DVL + compass baseline.
  estimate_heading_bias = (v != Variant::kDr);
  // A constant-velocity model cannot tell the current from the velocity through the water.
  estimate_current = dynamic_model;
  estimate_current_rate = estimate_current;
  // Surface fixes are fused, not restarted from (surface_reinit): averaging them places the
  // dive's start better than the last fix alone. Without a DVL nothing measures the surface
  // transient (speeding up, half out of the water), so there they correct position and the
  // vehicle's own motion, never the slow states.
  surface_reinit = false;
  gps_corrects_slow_states = use_dvl;
  // With a DVL the velocity is measured well, but its scale factor is not white noise: it
  // integrates into position along the track, and a position random walk covers it; without it
  // CAN-KIN with a DVL was over-confident (docs/can_nav_smaller_choices.md, "CAN-KIN with a DVL").
  q_position = use_dvl ? 0.08 : 0.01;
  // The model's velocity error is observable only where something measures the velocity: with
  // a DVL it is (can_dyn_dvl); without, from ranges alone, it traded with the current and the
  // compass bias and made can_dyn worse (docs/can_nav_smaller_choices.md).
  estimate_model_error = (v == Variant::kCanDynDvl);
  // Without a DVL only the ranges can tell a current from a bias and a surge error, and on the
  // first legs they cannot: a bank of current hypotheses (see current_hypotheses).
  if (v == Variant::kCanDyn) {
    current_hypotheses = {CurrentHypothesis::kChanging, CurrentHypothesis::kSteady,
                          CurrentHypothesis::kNone};
  } else {
    current_hypotheses.clear();
  }
  current_hypothesis_weights.clear();
  // A range-rate sees the ship's velocity at TOL, which the fixes before TOL alone leave
  // uncertain, more so than the range-rate itself. Fused later, once fixes on both sides of TOL
  // are in, its prediction is sharper and the bank weighs its hypotheses on range-rates that
  // mean something. With a DVL the velocity is measured and the lag changes nothing; can_kin,
  // whose constant-velocity model has only the ranges to hold its velocity, does worse with it
  // (docs/can_nav_range_rate_lag.md).
  range_rate_lag = (v == Variant::kCanDyn) ? 10.0 : 0.0;
  // The wait has a price: for 10 s the estimate lacks what the range-rate knows, and at the
  // dive's start, before the ranges have told the currents apart, that is the one measure of
  // the current there is. A tenth of its information is fused at TOA, the rest after the lag;
  // the bank scores the rest. Linear theory gives the same final estimate for any split
  // (docs/can_nav_range_rate_split.md).
  range_rate_split = (v == Variant::kCanDyn) ? 0.1 : 0.0;
  // Process noise on the body velocity. The paper's 0.05 m/s^2 suits the constant-velocity
  // model. Without a DVL the dynamic model is the velocity sensor: 0.03 m/s^2 surge (the
  // thrust and the current trade along the track) and 0.005 sway and heave, chosen on harder
  // copies of the dives, not on the shared ones alone (docs/can_tools_measured.md); the
  // un-identified prior model wants 0.01 (config/nav_prior_model.yaml).
  if (v == Variant::kCanDyn) {
    q_accel_linear = 0.03;
    q_accel_lateral = 0.005;
  } else {
    q_accel_linear = 0.05;
    q_accel_lateral = -1.0;
  }
}

std::string NavParams::validate() const {
  std::ostringstream why;
  auto positive = [&](double value, const char* name) {
    if (!(value > 0.0) || !std::isfinite(value)) why << name << " must be > 0; ";
  };
  auto non_negative = [&](double value, const char* name) {
    if (!(value >= 0.0) || !std::isfinite(value)) why << name << " must be >= 0; ";
  };
  positive(rk4_step, "rk4_step_s");
  non_negative(q_accel_linear, "q_accel_linear");
  non_negative(q_accel_angular, "q_accel_angular");
  positive(q_position, "q_position");
  positive(q_attitude, "q_attitude");
  non_negative(q_ship_accel, "q_ship_accel");
  if (ship_manoeuvre_detection) {
    non_negative(q_ship_accel_straight, "q_ship_accel_straight");
    non_negative(q_ship_accel_manoeuvre, "q_ship_accel_manoeuvre");
    if (ship_manoeuvre_window < 1) why << "ship_manoeuvre_window must be >= 1; ";
    positive(ship_manoeuvre_gate, "ship_manoeuvre_gate");
    non_negative(ship_manoeuvre_lookback, "ship_manoeuvre_lookback_s");
    non_negative(ship_manoeuvre_hold, "ship_manoeuvre_hold_s");
  }
  positive(q_ship_position, "q_ship_position");
  non_negative(q_heading_bias, "q_heading_bias");
  non_negative(q_current, "q_current");
  if (estimate_current && estimate_current_rate) {
    non_negative(q_current_rate, "q_current_rate");
    positive(init_sigma_current_rate, "init_sigma_current_rate_mps2");
  }
  positive(sigma_sound_speed_constant, "sigma_sound_speed_constant");
  positive(sigma_sound_speed_profile, "sigma_sound_speed_profile");
  if (sigma_sound_speed_constant > 0.2 || sigma_sound_speed_profile > 0.2)
    why << "sigma_sound_speed_* is a fraction of the speed (0.015 = 1.5 %), not m/s; ";
  if (estimate_range_scale) non_negative(q_range_scale, "q_range_scale");
  if (estimate_range_bias) {
    positive(sigma_range_bias, "sigma_range_bias_m");
    non_negative(q_range_bias, "q_range_bias");
  }
  if (clock_second_check) {
    positive(clock_second_sigmas, "clock_second_sigmas");
    if (clock_second_max < 1) why << "clock_second_max must be >= 1; ";
  }
  if (estimate_model_error) {
    positive(model_error_sigma_surge, "model_error_sigma_surge_mps");
    positive(model_error_sigma_sway, "model_error_sigma_sway_mps");
    positive(model_error_tau, "model_error_tau_s");
  }
  positive(sigma_range, "sigma_range_m");
  positive(sigma_range_rate, "sigma_range_rate_mps");
  positive(sigma_depth, "sigma_depth_m");
  positive(sigma_attitude, "sigma_attitude_rad");
  positive(sigma_dvl, "sigma_dvl_mps");
  positive(sigma_ship_gps, "sigma_ship_gps_m");
  positive(sigma_vehicle_gps, "sigma_vehicle_gps_m");
  positive(gate_range, "gate_range");
  positive(gate_range_rate, "gate_range_rate");
  positive(gate_attitude, "gate_attitude");
  positive(gate_dvl, "gate_dvl");
  positive(gate_depth, "gate_depth");
  positive(gate_gps, "gate_gps");
  positive(init_sigma_position, "init_sigma_position_m");
  positive(init_sigma_depth, "init_sigma_depth_m");
  positive(init_sigma_attitude, "init_sigma_attitude_rad");
  positive(init_sigma_surge, "init_sigma_surge_mps");
  positive(init_sigma_sway_heave, "init_sigma_sway_heave_mps");
  positive(init_sigma_rate, "init_sigma_rate_rad_s");
  positive(init_sigma_heading_bias, "init_sigma_heading_bias_rad");
  positive(init_sigma_current, "init_sigma_current_mps");
  positive(init_sigma_ship_position, "init_sigma_ship_position_m");
  positive(init_sigma_ship_velocity, "init_sigma_ship_velocity_mps");
  positive(tdma_cycle, "tdma_cycle_s");
  positive(clone_max_age, "clone_max_age_s");
  positive(clone_match_tolerance, "clone_match_tolerance_s");
  non_negative(range_rate_lag, "range_rate_lag_s");
  if (!(range_rate_split >= 0.0 && range_rate_split < 1.0))
    why << "range_rate_split must be in [0, 1); ";
  if (range_rate_lag >= clone_max_age)
    why << "range_rate_lag_s must be below clone_max_age_s (its clones would be gone); ";
  non_negative(reorder_window, "reorder_window_s");
  non_negative(max_input_delay, "max_input_delay_s");
  positive(checkpoint_period, "checkpoint_period_s");
  for (double s : tol_slots) {
    if (!(s >= 0.0 && s < tdma_cycle)) why << "tol_slots_s must lie in [0, tdma_cycle_s); ";
  }
  if (nis_window < 1) why << "nis_window must be >= 1; ";
  if (!current_hypothesis_weights.empty() &&
      current_hypothesis_weights.size() != current_hypotheses.size())
    why << "current_hypothesis_weights needs one weight per current hypothesis; ";
  for (double w : current_hypothesis_weights) {
    if (!(w > 0.0) || !std::isfinite(w)) why << "current_hypothesis_weights must be > 0; ";
  }
  for (size_t i = 0; i < current_hypotheses.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (current_hypotheses[i] == current_hypotheses[j])
        why << "current_hypotheses lists " << currentHypothesisName(current_hypotheses[i])
            << " twice; ";
    }
  }
  if (!(hypothesis_switch >= 0.0 && hypothesis_switch < 0.5))
    why << "hypothesis_switch must lie in [0, 0.5); ";
  if (range_reject_reopen < 1) why << "range_reject_reopen must be >= 1; ";
  if (gate_reopen < 1) why << "gate_reopen must be >= 1; ";
  return why.str();
}

}  // namespace core
}  // namespace can_nav
