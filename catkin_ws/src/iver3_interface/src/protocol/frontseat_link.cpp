#include "iver3_interface/protocol/frontseat_link.h"

#include <cmath>
#include <cstdio>
#include <utility>

namespace iver3_interface {
namespace protocol {

FrontseatLink::FrontseatLink(const LinkConfig& cfg, OmpEncoder encoder)
    : cfg_(cfg), encoder_(std::move(encoder)) {}

HelmDecision FrontseatLink::submit(const HelmRequest& req, double now) {
  HelmDecision d = checkHelmRequest(req, nav_, cfg_.limits, now);
  if (!d.accepted) {
    ++counters_.commands_refused;
    event(LinkEvent::Level::kWarn, "refused helm command: " + d.reason);
    return d;
  }
  ++counters_.commands_accepted;
  if (active_dirty_) ++counters_.commands_coalesced;
  HelmRequest r = req;
  if (r.kind == HelmRequest::Kind::kHeadingDepthSpeed && r.max_pitch_rad == 0.0) {
    r.max_pitch_rad = cfg_.limits.default_pitch_rad;
  }
  const int type = r.kind == HelmRequest::Kind::kFinsProp ? 10 : 9;
  for (auto it = pending_.begin(); it != pending_.end();) {
    // A set-point of the other kind must never be retried after this one replaced it.
    it = (it->second.is_setpoint && it->first != type) ? pending_.erase(it) : std::next(it);
  }
  active_ = r;
  active_dirty_ = true;
  return d;
}

void FrontseatLink::sendCommand(SentenceType type, const std::string& line, double) {
  oneshots_.emplace_back(ackTypeOf(type), line);
}

void FrontseatLink::release(const std::string& why) {
  if (!active_) return;
  active_.reset();
  active_dirty_ = false;
  release_reason_ = why;
  for (auto it = pending_.begin(); it != pending_.end();) {
    it = it->second.is_setpoint ? pending_.erase(it) : std::next(it);
  }
  event(LinkEvent::Level::kWarn, "stopped forwarding helm commands: " + why);
}

void FrontseatLink::onParsed(const ParseResult& r, double now) {
  ++counters_.rx_lines;
  if (!r.ok) {
    ++counters_.rx_bad;
    return;
  }
  last_rx_s_ = now;
  if (const Osi* osi = std::get_if<Osi>(&r.data)) {
    last_osi_ = *osi;
    nav_.stamp_s = now;
    nav_.depth_m = osi->depth_m;
    nav_.altitude_m = osi->altitude_m;
    return;
  }
  if (const Ack* ack = std::get_if<Ack>(&r.data)) {
    auto it = pending_.find(ack->msg_type);
    if (ack->status == 0) {
      ++counters_.acks_ok;
      if (it != pending_.end()) pending_.erase(it);
      return;
    }
    ++counters_.acks_error;
    char buf[200];
    std::snprintf(buf, sizeof(buf), "UVC refused %s: error %d (%s)", ackTypeName(ack->msg_type),
                  ack->err_num, ackErrorName(ack->err_num));
    event(LinkEvent::Level::kError, buf);
    if (it != pending_.end()) {
      const bool setpoint = it->second.is_setpoint;
      pending_.erase(it);
      // Re-sending a set-point the UVC has refused (e.g. safety rule engaged) would fight its
      // safety behaviour, so the backseat lets go.
      if (setpoint) release("nack_" + std::to_string(ack->err_num));
    }
  }
}

std::string FrontseatLink::encodeActive() const {
  if (active_->kind == HelmRequest::Kind::kFinsProp) {
    OmpCommand c = encoder_(*active_);
    c.timeout_s = cfg_.omp_timeout_s;
    return serialize(c, cfg_.proto);
  }
  OmsCommand c;
  c.heading_rad = active_->heading_rad;
  c.depth_m = active_->depth_m;
  c.max_pitch_rad = active_->max_pitch_rad;
  c.speed_mps = active_->speed_mps;
  c.timeout_s = cfg_.oms_timeout_s;
  return serialize(c, cfg_.proto);
}

void FrontseatLink::watchdog(double now) {
  if (!active_) return;
  std::string why;
  if (now - active_->stamp_s > cfg_.limits.command_timeout_s) {
    why = "command_stale";
  } else if (cfg_.limits.require_nav) {
    if (auto p = navProblem(nav_, cfg_.limits, now)) why = *p;
  }
  if (!why.empty()) {
    ++counters_.watchdog_trips;
    release("watchdog: " + why);
  }
}

void FrontseatLink::sendTracked(int ack_type, const std::string& line, bool setpoint, double now,
                                std::vector<std::string>* out) {
  out->push_back(line);
  if (ack_type == 0) return;
  auto it = pending_.find(ack_type);
  if (it != pending_.end() && it->second.line == line) {
    // Keep-alive of an unchanged set-point: keep the original send time so a UVC that never
    // answers is still noticed.
    return;
  }
  pending_[ack_type] = Pending{line, now, 0, setpoint};
}

std::vector<std::string> FrontseatLink::tick(double now) {
  std::vector<std::string> out;
  watchdog(now);
  // Polls run on a fixed grid so that tick jitter does not lower the rate; after a stall (or a
  // clock step backwards) the grid restarts instead of bursting.
  if (!next_poll_s_ || now >= *next_poll_s_ - 1e-6 ||
      now < *next_poll_s_ - 2 * cfg_.poll_period_s) {
    out.push_back(serialize(cfg_.osd, cfg_.proto));
    next_poll_s_ =
        (next_poll_s_ && now < *next_poll_s_ + cfg_.poll_period_s && now >= *next_poll_s_ - 1e-6)
            ? *next_poll_s_ + cfg_.poll_period_s
            : now + cfg_.poll_period_s;
    ++counters_.polls_sent;
  }
  for (const auto& o : oneshots_) sendTracked(o.first, o.second, false, now, &out);
  oneshots_.clear();

  // ACK timeouts and retries.
  bool give_up_setpoint = false;
  for (auto it = pending_.begin(); it != pending_.end();) {
    Pending& p = it->second;
    if (now - p.sent_s < cfg_.ack_timeout_s || (p.is_setpoint && active_dirty_)) {
      ++it;
      continue;
    }
    ++counters_.ack_timeouts;
    if (p.retries < cfg_.max_retries) {
      ++p.retries;
      ++counters_.retries;
      p.sent_s = now;
      out.push_back(p.line);
      if (p.is_setpoint) last_cmd_sent_s_ = now;
      event(LinkEvent::Level::kWarn, std::string("no ACK for ") + ackTypeName(it->first) +
                                         ", retry " + std::to_string(p.retries));
      ++it;
      continue;
    }
    give_up_setpoint = give_up_setpoint || p.is_setpoint;
    event(LinkEvent::Level::kError, std::string("no ACK for ") + ackTypeName(it->first) +
                                        " after " + std::to_string(p.retries) + " retries");
    it = pending_.erase(it);
  }
  // Released after the loop: release() edits pending_, which the loop is iterating.
  if (give_up_setpoint) {
    ++counters_.watchdog_trips;
    release("watchdog: no_ack");
  }

  if (active_) {
    const bool rate_ok = !last_cmd_sent_s_ ||
                         now - *last_cmd_sent_s_ >= cfg_.min_command_interval_s ||
                         now < *last_cmd_sent_s_;
    const bool keepalive_due = !last_cmd_sent_s_ || now - *last_cmd_sent_s_ >= cfg_.resend_period_s;
    if ((active_dirty_ && rate_ok) || (!active_dirty_ && keepalive_due)) {
      const int type = active_->kind == HelmRequest::Kind::kFinsProp ? 10 : 9;
      sendTracked(type, encodeActive(), true, now, &out);
      last_cmd_sent_s_ = now;
      active_dirty_ = false;
      ++counters_.commands_sent;
    }
  }
  return out;
}

std::vector<LinkEvent> FrontseatLink::takeEvents() {
  std::vector<LinkEvent> e;
  e.swap(events_);
  return e;
}

std::optional<double> FrontseatLink::secondsSinceRx(double now) const {
  if (!last_rx_s_) return std::nullopt;
  return now - *last_rx_s_;
}

bool FrontseatLink::silent(double now) const {
  return !last_rx_s_ || now - *last_rx_s_ > cfg_.silence_timeout_s;
}

}  // namespace protocol
}  // namespace iver3_interface
