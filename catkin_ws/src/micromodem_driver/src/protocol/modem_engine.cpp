#include "micromodem_driver/protocol/modem_engine.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "micromodem_driver/protocol/time_util.h"

namespace micromodem_driver {
namespace protocol {

namespace {
constexpr double kMinSoundSpeed = 1300.0;  // m/s; fresh cold water is ~1400, nothing is below
constexpr double kMaxSoundSpeed = 1700.0;

std::string fmt(const char* f, double a, double b = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof(buf), f, a, b);
  return buf;
}
}  // namespace

ModemEngine::ModemEngine(EngineParams p, EngineOutput out)
    : p_(std::move(p)), out_(std::move(out)), sound_speed_(p_.sound_speed_mps) {
  if (!setSoundSpeed(p_.sound_speed_mps)) sound_speed_ = 1500.0;
}

bool ModemEngine::setSoundSpeed(double c) {
  if (!std::isfinite(c) || c < kMinSoundSpeed || c > kMaxSoundSpeed) return false;
  sound_speed_ = c;
  return true;
}

std::vector<std::string> ModemEngine::startupLines() const {
  std::vector<std::string> lines;
  for (const auto& kv : p_.nvram) lines.push_back(serialize(Cfg{false, kv.first, kv.second}));
  lines.push_back(keepAliveLine());
  return lines;
}

std::string ModemEngine::clockSetLine(double next_second_s) const {
  if (p_.mm2) return serialize(Tms{next_second_s, 0});
  return serialize(Clk{false, next_second_s});
}

std::string ModemEngine::keepAliveLine() const {
  if (p_.mm2) return serialize(Tmq{0});
  return serialize(Cfq{"SRC"});
}

void ModemEngine::onClockSetSent() {
  if (!own_clock_.lastObservedSynced()) {
    own_clock_.forgetSync();
    stats_.clock_last_sync_s = 0.0;
  }
}

// Every $CAXST (own), $CACST and $CATOA reports this modem's clock mode.
void ModemEngine::observeOwnClock(int raw_mode, double host_s) {
  own_clock_mode_ = raw_mode;
  stats_.last_clock_mode = raw_mode;
  const ClockStatus cs = decodeClockMode(raw_mode, p_.clock_format);
  if (own_clock_.observe(cs.pps_synced, host_s) && out_.status) {
    out_.status("warn", fmt("modem clock lost PPS sync (mode %.0f); ranges are inflated for drift",
                            raw_mode));
  }
  if (own_clock_.lastSyncSec()) stats_.clock_last_sync_s = *own_clock_.lastSyncSec();
}

void ModemEngine::send(const std::string& line) {
  ++stats_.tx_lines;
  if (out_.send) out_.send(line);
}

void ModemEngine::onLine(const std::string& line, double host_s) {
  ++stats_.rx_lines;
  NmeaSentence ns;
  using marine_io::FrameError;
  const FrameError fe = parseNmea(line, &ns, p_.require_checksum, p_.max_line_length);
  if (fe == FrameError::kEmpty) return;
  if (fe == FrameError::kChecksumMismatch) {
    ++stats_.checksum_errors;
    return;
  }
  if (fe != FrameError::kOk) {
    ++stats_.frame_errors;
    return;
  }
  Sentence s;
  std::string detail;
  const SentenceError pe = parseSentence(ns, &s, &detail);
  if (pe != SentenceError::kOk) {
    ++stats_.parse_errors;
    ++stats_.parse_error_reasons[sentenceErrorName(pe)];
    if (p_.role == Role::kShip && ns.id() == "CARXD") ++stats_.uplink_bad;
    if (out_.status)
      out_.status("warn", std::string("parse error ") + sentenceErrorName(pe) + ": " + detail);
    return;
  }
  handle(s, host_s);
}

void ModemEngine::handle(const Sentence& s, double host_s) {
  if (const auto* r = std::get_if<Rxd>(&s)) {
    onRxd(*r, host_s);
  } else if (const auto* c = std::get_if<Cst>(&s)) {
    onCst(*c, host_s);
  } else if (const auto* d = std::get_if<Drq>(&s)) {
    onDrq(*d, host_s);
  } else if (const auto* y = std::get_if<Cyc>(&s)) {
    if (y->from_modem && y->src != p_.modem_id) rx_cyc_ = std::make_pair(*y, host_s);
  } else if (const auto* x = std::get_if<Xst>(&s)) {
    if (x->src == p_.modem_id) {
      observeOwnClock(x->toa_mode, host_s);
      if (predicted_tol_ && p_.role == Role::kShip) {
        stats_.last_xst_tol_error_s = x->time - *predicted_tol_;
        if (std::fabs(stats_.last_xst_tol_error_s) > p_.tol_check_tolerance_s) {
          ++stats_.tol_mismatch;
          if (out_.status) {
            out_.status("warn", fmt("CAXST time differs from the TOL sent by %.6f s",
                                    stats_.last_xst_tol_error_s));
          }
        }
        predicted_tol_.reset();
      }
    }
  } else if (const auto* m = std::get_if<Msg>(&s)) {
    if (m->msg_type == "BAD_CRC" || m->msg_type == "Bad CRC") ++stats_.modem_bad_crc;
    if (m->msg_type == "PACKET_TIMEOUT") ++stats_.packet_timeouts;
  } else if (std::get_if<Err>(&s)) {
    ++stats_.modem_errors;
  } else if (const auto* v = std::get_if<Rev>(&s)) {
    if (v->ident == "INIT") {
      ++stats_.reboots;
      // A restarted modem clock does not descend from the last sync.
      own_clock_.forgetSync();
      stats_.clock_last_sync_s = 0.0;
      if (out_.status) out_.status("warn", "modem rebooted ($CAREV,INIT)");
    } else if (v->ident == "AUV") {
      stats_.firmware = v->version;
    }
  } else if (const auto* k = std::get_if<Clk>(&s)) {
    if (k->from_modem) stats_.modem_clock_skew_s = k->time - std::floor(host_s);
  } else if (const auto* q = std::get_if<TmqReply>(&s)) {
    // goby: the MM2 answers about half a second after the second it reports.
    stats_.modem_clock_skew_s = q->time + 0.5 - host_s;
  } else if (const auto* t = std::get_if<Toa>(&s)) {
    observeOwnClock(t->toa_mode, host_s);
  } else if (std::get_if<Unknown>(&s)) {
    ++stats_.unknown_sentences;
  }
}

void ModemEngine::onSlot(const Slot& slot, const SlotEvent& ev, double host_s) {
  if (slot.src != p_.modem_id) return;
  if (slot.type == SlotType::kCanDownlink && p_.role == Role::kShip) {
    Cyc c;
    c.src = p_.modem_id;
    c.dest = slot.dest;
    c.rate_num = slot.rate;
    c.num_frames = 1;
    // SNV=1 launches on a PPS edge after the cycle init; which edge is configurable (B.8 item 2).
    // max() guards the scheduler's microsecond tolerance just before a whole-second start.
    predicted_tol_ =
        std::floor(std::max(host_s, ev.start_s)) + p_.snv_launch_delay_s + p_.tol_offset_s;
    send(serialize(c));
  } else if (slot.type == SlotType::kAuvStatus && p_.role == Role::kVehicle) {
    Cyc c;
    c.src = p_.modem_id;
    c.dest = slot.dest;
    c.rate_num = slot.rate;
    c.num_frames = 1;
    send(serialize(c));
  } else if (slot.type == SlotType::kTwttPing) {
    send(serialize(Mpc{Mpc::Kind::kCommand, p_.modem_id, slot.dest}));
  }
}

void ModemEngine::onDrq(const Drq& d, double host_s) {
  if (d.src != p_.modem_id) return;
  Txd t;
  t.src = d.src;
  t.dest = d.dest;
  t.ack = 0;
  if (p_.role == Role::kShip && predicted_tol_) {
    uint8_t flags = kFlagDepthValid;
    const bool fix_ok = fix_.valid && std::fabs(host_s - fix_.stamp_s) <= p_.max_fix_age_s;
    if (fix_ok) flags |= kFlagPositionValid;
    const ClockStatus cs = decodeClockMode(own_clock_mode_, p_.clock_format);
    if (cs.pps_synced) flags |= kFlagPpsSynced;
    if (cs.utc_good) flags |= kFlagUtcGood;
    const CanPacket pkt = makeCanPacket(
        static_cast<uint8_t>(p_.modem_id), seq_++, *predicted_tol_, fix_ok ? fix_.lat_deg : 0.0,
        fix_ok ? fix_.lon_deg : 0.0, p_.transducer_depth_m, flags,
        static_cast<uint8_t>(own_clock_mode_ < 0 ? 0 : own_clock_mode_));
    t.data = encodeCanPacket(pkt);
    if (static_cast<int>(t.data.size()) > d.num_bytes && d.num_bytes > 0) {
      if (out_.status)
        out_.status("error", "modem frame too small for a CAN packet; use rate >= 1");
      t.data.clear();
    } else {
      ++stats_.can_tx;
    }
  }
  // The vehicle's only transmission is its status slot's.
  if (p_.role == Role::kVehicle) t.data = uplinkFrameData(d, host_s);
  send(serialize(t));
}

std::vector<uint8_t> ModemEngine::uplinkFrameData(const Drq& d, double host_s) {
  // Whatever cannot go answers the DRQ with an empty frame: the modem still expects one.
  if (!uplink_ || uplink_->data.empty()) {
    ++stats_.uplink_none;
    return {};
  }
  const double age_s = host_s - uplink_->stamp_s;
  if (!(age_s <= p_.uplink_max_age_s)) {
    ++stats_.uplink_stale;
    return {};
  }
  if (d.num_bytes > 0 && static_cast<int>(uplink_->data.size()) > d.num_bytes) {
    ++stats_.uplink_too_big;
    if (out_.status) {
      out_.status("warn", fmt("status payload of %.0f bytes does not fit the %.0f-byte frame",
                              static_cast<double>(uplink_->data.size()), d.num_bytes));
    }
    return {};
  }
  ++stats_.uplink_tx;
  return uplink_->data;
}

void ModemEngine::onUplinkRxd(const Rxd& r, double host_s) {
  if (r.dest != p_.modem_id && r.dest != 0) return;
  if (p_.uplink_accepted_src.count(r.src) == 0) {
    ++stats_.uplink_foreign;
    return;
  }
  UplinkFrame f;
  f.src = r.src;
  f.dest = r.dest;
  // The $CACYC the modem prints ahead of the packet it is receiving names its rate.
  if (rx_cyc_ && rx_cyc_->first.src == r.src &&
      std::fabs(host_s - rx_cyc_->second) <= p_.pair_timeout_s) {
    f.rate = rx_cyc_->first.rate_num;
  }
  const int max_bytes = f.rate >= 0 ? frameBytesForRate(f.rate) : frameBytesForRate(3);
  if (static_cast<int>(r.data.size()) > max_bytes) {
    ++stats_.uplink_bad;
    return;
  }
  if (r.data.empty()) {
    ++stats_.uplink_empty;
    return;
  }
  f.data = r.data;
  f.host_s = host_s;
  ++stats_.uplink_rx;
  if (out_.uplink) out_.uplink(f);
}

void ModemEngine::onRxd(const Rxd& r, double host_s) {
  if (p_.role == Role::kShip) {
    onUplinkRxd(r, host_s);
    return;
  }
  if (r.dest != p_.modem_id && r.dest != 0) return;
  if (p_.accepted_src.count(r.src) == 0) {
    ++stats_.can_wrong_src;
    return;
  }
  CanPacket pkt;
  const CanError e = decodeCanPacket(r.data, &pkt);
  if (e == CanError::kCrc) {
    ++stats_.can_crc_errors;
    return;
  }
  if (e != CanError::kNone) {
    ++stats_.can_other_errors;
    if (out_.status) out_.status("warn", std::string("CAN packet rejected: ") + canErrorName(e));
    return;
  }
  if (pkt.src != r.src) {
    ++stats_.can_wrong_src;
    return;
  }
  // The sender's own reading of its clock mode (the flag), not ours of its raw byte: the two
  // modems may run firmware with different clock-mode formats.
  const bool sender_synced = (pkt.flags & kFlagPpsSynced) != 0;
  ClockSyncTracker& sc = sender_clocks_[pkt.src];
  if (sc.observe(sender_synced, host_s) && out_.status) {
    out_.status("warn",
                fmt("sender %.0f clock lost PPS sync; ranges are inflated for drift", pkt.src));
  }
  if (sc.lastSyncSec()) stats_.sender_clock_last_sync_s[pkt.src] = *sc.lastSyncSec();
  if (p_.require_sender_sync && !sender_synced) {
    ++stats_.rejected_clock;
    return;
  }
  ++stats_.can_rx;
  pending_pkt_ = PendingPacket{pkt, r.dest, host_s, sc.lastSyncSec()};
  tryPair();
}

void ModemEngine::onCst(const Cst& c, double host_s) {
  observeOwnClock(c.toa_mode, host_s);
  if (c.mode == 1) ++stats_.modem_bad_crc;
  if (c.mode == 2) ++stats_.packet_timeouts;
  if (p_.role != Role::kVehicle || c.mode != 0) return;
  pending_cst_ = PendingCst{c, host_s, own_clock_.lastSyncSec()};
  tryPair();
}

void ModemEngine::tryPair() {
  if (!pending_pkt_ || !pending_cst_) return;
  const PendingPacket pp = *pending_pkt_;
  const PendingCst pc = *pending_cst_;
  if (pc.cst.src != pp.pkt.src) return;
  if (std::fabs(pc.host_s - pp.host_s) > p_.pair_timeout_s) {
    // Keep whichever is newer; the older one has lost its partner.
    ++stats_.rejected_other;
    if (pc.host_s > pp.host_s) {
      pending_pkt_.reset();
    } else {
      pending_cst_.reset();
    }
    return;
  }
  pending_pkt_.reset();
  pending_cst_.reset();
  const double toa_modem =
      pc.cst.toa_has_date ? pc.cst.toa : resolveTimeOfDay(pc.cst.toa, pc.host_s);
  const ClockStatus clock = decodeClockMode(pc.cst.toa_mode, p_.clock_format);
  const bool sender_synced = (pp.pkt.flags & kFlagPpsSynced) != 0;
  // Clocks first, so a clock that cannot time the range is counted as such, not as the
  // ambiguous or out-of-range travel time it may produce. Each clock's age is taken at the
  // line that reported it. The strict require_pps keeps its own reason and counter.
  double var_rx = 0.0, var_tx = 0.0, tt = 0.0;
  const char* which = "";  // which clock, for the status line
  OwttError oe = OwttError::kNone;
  if (p_.owtt.require_pps && !clock.pps_synced) {
    oe = OwttError::kNotPpsSynced;  // its name says "receiver" already
  } else {
    which = "receiver ";
    oe = clockRangeVariance(clock.pps_synced, pc.receiver_last_sync_s, pc.host_s, sound_speed_,
                            p_.owtt, &var_rx);
  }
  if (oe == OwttError::kNone) {
    which = "sender ";
    oe = clockRangeVariance(sender_synced, pp.sender_last_sync_s, pp.host_s, sound_speed_, p_.owtt,
                            &var_tx);
  }
  if (oe == OwttError::kNone) {
    which = "";
    oe = resolveTravelTime(pp.pkt.tolSec(), toa_modem, pc.host_s, clock, p_.owtt, &tt);
  }
  if (oe != OwttError::kNone) {
    if (oe == OwttError::kNotPpsSynced || oe == OwttError::kUtcBad) {
      ++stats_.rejected_clock;
    } else if (oe == OwttError::kClockNeverSynced) {
      ++stats_.rejected_clock_never_synced;
    } else if (oe == OwttError::kClockStale) {
      ++stats_.rejected_clock_stale;
    } else {
      ++stats_.rejected_other;
    }
    if (out_.status) {
      out_.status("warn", std::string("ping rejected: ") + which + owttErrorName(oe));
    }
    return;
  }
  OwttResult r;
  r.tol_s = pp.pkt.tolSec();
  r.toa_s = r.tol_s + tt;
  r.src = pp.pkt.src;
  r.dest = pp.dest;
  r.travel_time_s = tt;
  r.sound_speed_mps = sound_speed_;
  r.range_m = tt * sound_speed_;
  // The two clocks' errors are independent: their variances add.
  r.clock_degraded = !clock.pps_synced || !sender_synced;
  r.clock_variance = var_rx + var_tx;
  const double base_sigma_m =
      r.clock_degraded && p_.range_sigma_m == 0.0 ? p_.unsynced_range_sigma_m : p_.range_sigma_m;
  r.range_variance = base_sigma_m * base_sigma_m + r.clock_variance;
  r.range_rate_valid = pc.cst.dop_valid && std::fabs(pc.cst.dop) <= p_.max_abs_doppler_mps;
  // "+ 0.0" turns a -0.0 from negating a zero Doppler into +0.0.
  r.range_rate_mps =
      r.range_rate_valid ? dopplerToRangeRate(pc.cst.dop, p_.doppler_positive_closing) + 0.0 : 0.0;
  r.range_rate_variance = p_.range_rate_sigma_mps * p_.range_rate_sigma_mps;
  r.ship_position_valid = (pp.pkt.flags & kFlagPositionValid) != 0;
  r.ship_lat_deg = pp.pkt.latDeg();
  r.ship_lon_deg = pp.pkt.lonDeg();
  r.ship_depth_m = pp.pkt.depthM();
  r.clock_mode = pc.cst.toa_mode;
  r.seq = pp.pkt.seq;
  ++stats_.ranges;
  if (r.clock_degraded) ++stats_.ranges_clock_degraded;
  stats_.last_toa_host_s = pc.host_s;
  if (out_.range) out_.range(r);
}

}  // namespace protocol
}  // namespace micromodem_driver
