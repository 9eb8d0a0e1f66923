#include "moos_bridge/core/helm_gate.h"

#include <algorithm>
#include <cmath>

#include "marine_io/heading.h"

namespace moos_bridge {
namespace core {
namespace {
constexpr double kDegToRad = marine_io::kHeadingPi / 180.0;
}  // namespace

std::set<std::string> HelmGate::variables() const {
  return {cfg_.heading_var, cfg_.speed_var, cfg_.depth_var, cfg_.state_var};
}

void HelmGate::onMail(const protocol::MoosMessage& m, double now_s) {
  if (m.key == cfg_.state_var) {
    if (!m.isString()) {
      ++refusals_["wrong_type:" + m.key];
      return;
    }
    state_ = m.text;
    have_state_ = true;
    return;
  }
  Value* slot = nullptr;
  if (m.key == cfg_.heading_var) {
    slot = &heading_;
  } else if (m.key == cfg_.speed_var) {
    slot = &speed_;
  } else if (m.key == cfg_.depth_var) {
    slot = &depth_;
  } else {
    return;
  }
  if (!m.isDouble()) {
    ++refusals_["wrong_type:" + m.key];
    return;
  }
  if (!std::isfinite(m.value)) {
    // Keeping the old value would let it age out normally; a NaN never becomes a set-point.
    ++refusals_["not_finite:" + m.key];
    return;
  }
  slot->v = m.value;
  slot->rx_s = now_s;
  slot->have = true;
  fresh_input_ = true;
}

void HelmGate::setLink(bool up) {
  link_ = up;
  if (!up) {
    heading_ = speed_ = depth_ = Value();
    have_state_ = false;
    state_.clear();
  }
}

double HelmGate::age(const std::string& var, double now_s) const {
  const Value* v = var == cfg_.heading_var ? &heading_
                   : var == cfg_.speed_var ? &speed_
                   : var == cfg_.depth_var ? &depth_
                                           : nullptr;
  if (!v || !v->have) return -1.0;
  return now_s - v->rx_s;
}

std::string HelmGate::closedReason(double now_s) const {
  if (!link_) return "no_link";
  if (!have_state_) return "no_helm_state";
  if (!cfg_.drive_states.count(state_)) return "helm_state";
  const std::pair<const Value*, const char*> vals[] = {
      {&heading_, "heading"}, {&speed_, "speed"}, {&depth_, "depth"}};
  for (const auto& p : vals) {
    if (!p.first->have) return std::string("no_") + p.second;
    const double a = now_s - p.first->rx_s;
    // A receipt in the future means the local clock jumped back: treat it as stale.
    if (a > cfg_.timeout_s || a < -1.0) return std::string("stale_") + p.second;
  }
  return "ok";
}

GateAction HelmGate::evaluate(double now_s) {
  GateAction act;
  reason_ = closedReason(now_s);
  if (reason_ != "ok") {
    fresh_input_ = false;
    if (forwarding_) {
      forwarding_ = false;
      ++releases_;
      act.kind = GateAction::kRelease;
      act.reason = reason_;
    }
    return act;
  }
  if (!fresh_input_ && forwarding_ && now_s - last_forward_s_ < cfg_.forward_period_s &&
      now_s >= last_forward_s_) {
    return act;
  }
  forwarding_ = true;
  fresh_input_ = false;
  last_forward_s_ = now_s;
  ++forwarded_;
  act.kind = GateAction::kForward;
  act.reason = "ok";
  // DESIRED_HEADING is a compass heading in degrees: NED like the set-point, so only the unit
  // and the wrap change here, and nothing else on the way to the UVC.
  act.setpoint.heading_rad = marine_io::wrapTwoPi(heading_.v * kDegToRad);
  act.setpoint.speed_mps = speed_.v;
  act.setpoint.depth_m = depth_.v;
  act.setpoint.stamp_s = std::min({heading_.rx_s, speed_.rx_s, depth_.rx_s});
  return act;
}

}  // namespace core
}  // namespace moos_bridge
