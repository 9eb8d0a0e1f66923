#include "can_sim/core/modem_sim.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "micromodem_driver/protocol/sentences.h"
#include "micromodem_driver/protocol/time_util.h"

namespace can_sim {
namespace modem {

using namespace micromodem_driver::protocol;

namespace {
constexpr double kEarthRadius = 6371008.8;  // m, mean radius; adequate for < 20 km baselines

void toLocal(const NodeState& ref, const NodeState& p, double* n, double* e, double* d) {
  const double lat0 = ref.lat_deg * M_PI / 180.0;
  *n = (p.lat_deg - ref.lat_deg) * M_PI / 180.0 * kEarthRadius;
  *e = (p.lon_deg - ref.lon_deg) * M_PI / 180.0 * kEarthRadius * std::cos(lat0);
  *d = p.depth_m - ref.depth_m;
}

// An unknown rate gets the smallest frame a modem has.
int bytesPerFrame(int rate) {
  const int n = frameBytesForRate(rate);
  return n > 0 ? n : frameBytesForRate(0);
}
}  // namespace

double slantRange(const NodeState& a, const NodeState& b) {
  double n, e, d;
  toLocal(a, b, &n, &e, &d);
  return std::sqrt(n * n + e * e + d * d);
}

double rangeRate(const NodeState& a, const NodeState& b) {
  double n, e, d;
  toLocal(a, b, &n, &e, &d);
  const double r = std::sqrt(n * n + e * e + d * d);
  if (r < 1e-6) return 0.0;
  const double vn = b.vel_north_mps - a.vel_north_mps;
  const double ve = b.vel_east_mps - a.vel_east_mps;
  const double vd = b.vel_down_mps - a.vel_down_mps;
  return (n * vn + e * ve + d * vd) / r;
}

SimCore::SimCore(std::vector<SimModemConfig> modems, ChannelParams channel) : ch_(channel) {
  for (auto& c : modems) {
    Modem m;
    m.cfg = c;
    m.nvram["SRC"] = std::to_string(c.id);
    modems_.push_back(m);
  }
}

void SimCore::emit(std::size_t idx, double due, const std::string& line) {
  out_.push_back(Emitted{idx, due, line});
}

void SimCore::boot(double now) {
  for (std::size_t i = 0; i < modems_.size(); ++i) {
    const double mc = modemClock(i, now);
    emit(i, now, serialize(Rev{true, std::fmod(mc, 86400.0), "INIT", "sim-1.0"}));
    emit(i, now, serialize(Rev{true, std::fmod(mc, 86400.0), "AUV", "0.94.0.0"}));
  }
}

void SimCore::setState(std::size_t idx, const NodeState& s) {
  if (idx < modems_.size()) modems_[idx].state = s;
}

void SimCore::onHostLine(std::size_t idx, const std::string& line, double now) {
  if (idx >= modems_.size()) return;
  Modem& m = modems_[idx];
  ++stats_.host_lines;
  Sentence s;
  std::string err;
  if (!parseLine(line, &s, &err)) {
    ++stats_.host_bad_lines;
    emit(idx, now,
         serialize(
             Err{true, std::fmod(modemClock(idx, now), 86400.0), "NMEA", "3", "bad host line"}));
    return;
  }
  const double mc = modemClock(idx, now);
  if (auto* c = std::get_if<Cfg>(&s)) {
    m.nvram[c->key] = c->value;
    emit(idx, now + 0.02, serialize(Cfg{true, c->key, c->value}));
  } else if (auto* q = std::get_if<Cfq>(&s)) {
    const auto it = m.nvram.find(q->key);
    emit(idx, now + 0.02, serialize(Cfg{true, q->key, it == m.nvram.end() ? "0" : it->second}));
  } else if (std::get_if<Clk>(&s)) {
    // The simulated clock is PPS-disciplined UTC plus the configured offset; setting is a no-op.
    emit(idx, now + 0.05, serialize(Clk{true, std::floor(modemClock(idx, now + 0.05))}));
  } else if (std::get_if<Tms>(&s)) {
    emit(idx, now + 0.05, serialize(TmsReply{0, true, std::floor(mc)}));
  } else if (std::get_if<Tmq>(&s)) {
    emit(idx, now + 0.5, serialize(TmqReply{std::floor(mc), "RTC", "EXT"}));
  } else if (auto* y = std::get_if<Cyc>(&s)) {
    Cyc echo = *y;
    echo.from_modem = true;
    emit(idx, now + 0.02, serialize(echo));
    if (y->src != m.cfg.id) return;  // third-party poll: not modelled
    m.tx = PendingTx{};
    m.tx.active = true;
    m.tx.src = y->src;
    m.tx.dest = y->dest;
    m.tx.rate = y->rate_num;
    m.tx.ack = y->ack;
    m.tx.frames = std::max(1, y->num_frames);
    m.tx.cyc_s = now;
    emit(idx, now + 0.05,
         serialize(
             Drq{std::fmod(mc, 86400.0), y->src, y->dest, y->ack, bytesPerFrame(y->rate_num), 1}));
  } else if (auto* t = std::get_if<Txd>(&s)) {
    Txd echo = *t;
    echo.from_modem = true;
    emit(idx, now + 0.02, serialize(echo));
    if (!m.tx.active) return;
    m.tx.data.push_back(t->data);
    if (static_cast<int>(m.tx.data.size()) < m.tx.frames) {
      emit(idx, now + 0.05,
           serialize(Drq{std::fmod(mc, 86400.0), m.tx.src, m.tx.dest, m.tx.ack,
                         bytesPerFrame(m.tx.rate), static_cast<int>(m.tx.data.size()) + 1}));
      return;
    }
    double at = now + 0.1;
    if (m.cfg.snv) {
      // Next PPS edge after the cycle init, or later if the data came too late for it.
      at = std::floor(m.tx.cyc_s) + 1.0;
      while (at < now + 0.05) at += 1.0;
    }
    at += m.cfg.launch_latency_s;
    launches_.push_back(
        Launch{at, idx, false, m.tx.src, m.tx.dest, m.tx.rate, m.tx.ack, m.tx.frames, m.tx.data});
    m.tx.active = false;
  } else if (auto* p = std::get_if<Mpc>(&s)) {
    if (p->kind != Mpc::Kind::kCommand) return;
    emit(idx, now + 0.02, serialize(Mpc{Mpc::Kind::kEcho, p->src, p->dest}));
    launches_.push_back(Launch{now + 0.1, idx, true, p->src, p->dest, 0, 0, 0, {}});
  } else if (std::get_if<Pdt>(&s)) {
    emit(idx, now + 1.0,
         serialize(Tta{{{false, false, false, false}}, {{0, 0, 0, 0}}, std::fmod(mc, 86400.0)}));
  }
}

namespace {

// The receiver's figures for a clean packet: the simulated channel has no multipath or noise
// floor to vary them, so every $CACST carries these.
constexpr std::pair<int Cst::*, int> kCleanPacketInts[] = {
    {&Cst::mode, 0},        {&Cst::mfd_peak, 1500}, {&Cst::mfd_pow, 25},
    {&Cst::mfd_ratio, 600}, {&Cst::mfd_spl, 150},   {&Cst::agn, 250},
    {&Cst::shift_ain, -2},  {&Cst::shift_ainp, -1}, {&Cst::shift_mfd, 10},
    {&Cst::shift_p2b, 4},   {&Cst::psk_error, 0},   {&Cst::bad_frames_num, 0},
    {&Cst::snr_rss, 190},   {&Cst::dqf, 0},         {&Cst::noise, 40},
    {&Cst::carrier, 25000}, {&Cst::bandwidth, 5000}};
constexpr std::pair<double Cst::*, double> kCleanPacketDoubles[] = {
    {&Cst::snr_in, 15.5}, {&Cst::snr_out, 14.2}, {&Cst::snr_sym, 0.0}, {&Cst::mse, -20.1}};

}  // namespace

std::string SimCore::cstLine(std::size_t rx, double toa_utc, const Launch& l, double dop) const {
  Cst c;
  for (const auto& f : kCleanPacketInts) c.*f.first = f.second;
  for (const auto& f : kCleanPacketDoubles) c.*f.first = f.second;
  c.version_number = modems_[rx].cfg.cst_version >= 6 ? modems_[rx].cfg.cst_version : 0;
  const double toa_modem = modemClock(rx, toa_utc);
  c.toa_has_date = c.version_number >= 6;
  c.toa = c.toa_has_date ? toa_modem : std::fmod(toa_modem, 86400.0);
  c.toa_mode = modems_[rx].cfg.clock_mode;
  c.rate_num = l.rate;
  c.src = l.src;
  c.dest = l.dest;
  c.packet_type = l.rate == 0 ? 1 : 3;
  c.num_frames = l.frames;
  c.dop_valid = true;
  c.dop = std::round(dop * 10.0) / 10.0;  // the modem reports 0.1 m/s resolution
  if (c.dop == 0.0) c.dop = 0.0;          // avoid printing "-0.0"
  if (c.version_number >= 8) {
    c.sequence_number = 0;
    c.data_rate = l.rate;
    c.num_data_frames = l.frames;
    c.num_bad_data_frames = 0;
  }
  return serialize(c);
}

std::mt19937& SimCore::linkRng(int src_id, int rx_id) {
  const auto key = std::make_pair(src_id, rx_id);
  auto it = link_rng_.find(key);
  if (it == link_rng_.end()) {
    std::seed_seq seq{ch_.seed, static_cast<uint32_t>(src_id), static_cast<uint32_t>(rx_id)};
    it = link_rng_.emplace(key, std::mt19937(seq)).first;
  }
  return it->second;
}

void SimCore::launch(const Launch& l) {
  ++stats_.packets_sent;
  const Modem& tx = modems_[l.modem];
  if (!l.ping) {
    Xst x;
    x.version_number = 6;
    x.time = modemClock(l.modem, l.at_s);
    x.toa_mode = tx.cfg.clock_mode;
    x.mode = 0;
    x.probe_length = 200;
    x.bandwidth = 5000;
    x.carrier = 25000;
    x.rate_num = l.rate;
    x.src = l.src;
    x.dest = l.dest;
    x.ack = l.ack;
    x.num_frames_expected = l.frames;
    x.num_frames_sent = static_cast<int>(l.data.size());
    x.packet_type = l.rate == 0 ? 1 : 3;
    x.nbytes = 0;
    for (const auto& f : l.data) x.nbytes += static_cast<int>(f.size());
    emit(l.modem, l.at_s + 0.3, serialize(x));
  }
  for (std::size_t r = 0; r < modems_.size(); ++r) {
    if (r == l.modem || !tx.state.valid || !modems_[r].state.valid) continue;
    std::mt19937& rng = linkRng(tx.cfg.id, modems_[r].cfg.id);
    // Fresh distributions per link: none carries a cached draw from another link's stream.
    std::normal_distribution<double> noise(0.0, ch_.range_noise_sd_m / ch_.sound_speed_mps);
    std::normal_distribution<double> dnoise(0.0, ch_.doppler_noise_sd_mps);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double range = slantRange(tx.state, modems_[r].state);
    if (range > ch_.max_range_m || u(rng) < ch_.loss_probability) {
      ++stats_.packets_lost;
      continue;
    }
    ++stats_.packets_delivered;
    const double tt = std::max(0.0, range / ch_.sound_speed_mps + noise(rng));
    const double toa = l.at_s + tt;
    if (l.ping) {
      if (modems_[r].cfg.id != l.dest) continue;
      emit(r, toa + 0.05, serialize(Mpc{Mpc::Kind::kHeard, l.src, l.dest}));
      const double tat = 0.05;
      emit(l.modem, toa + tat + tt + 0.05, serialize(Mpr{l.dest, l.src, tt}));
      continue;
    }
    // Acoustic convention: positive Doppler while closing (README "Doppler sign").
    const double dop = -rangeRate(tx.state, modems_[r].state) + dnoise(rng);
    const double due = toa + ch_.processing_delay_s;
    emit(r, due, serialize(Cyc{true, 0, l.src, l.dest, l.rate, l.ack, l.frames}));
    for (std::size_t f = 0; f < l.data.size(); ++f) {
      emit(r, due, serialize(Rxd{l.src, l.dest, l.ack, static_cast<int>(f) + 1, l.data[f]}));
    }
    emit(r, due, cstLine(r, toa, l, dop));
  }
}

std::vector<Emitted> SimCore::poll(double now) {
  std::sort(launches_.begin(), launches_.end(),
            [](const Launch& a, const Launch& b) { return a.at_s < b.at_s; });
  std::size_t n = 0;
  while (n < launches_.size() && launches_[n].at_s <= now) launch(launches_[n++]);
  launches_.erase(launches_.begin(), launches_.begin() + static_cast<long>(n));
  std::stable_sort(out_.begin(), out_.end(),
                   [](const Emitted& a, const Emitted& b) { return a.due_s < b.due_s; });
  std::vector<Emitted> due;
  std::size_t k = 0;
  while (k < out_.size() && out_[k].due_s <= now) due.push_back(out_[k++]);
  out_.erase(out_.begin(), out_.begin() + static_cast<long>(k));
  return due;
}

}  // namespace modem
}  // namespace can_sim
