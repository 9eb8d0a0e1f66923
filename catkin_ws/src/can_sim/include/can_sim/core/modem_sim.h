/**
 * @file sim_core.h
 * @brief Virtual Micro-Modems and the acoustic channel between them (ROS-free, no I/O).
 *
 * Time is passed in explicitly (UTC epoch s), so the same core runs in real time behind ptys
 * (modem_sim node) and instantly in tests (sim_emit, gtests).
 */
#pragma once

#include <cstdint>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace can_sim {
namespace modem {

/// Position and velocity of one modem.
struct NodeState {
  bool valid = false;
  double lat_deg = 0.0;  ///< WGS-84
  double lon_deg = 0.0;  ///< WGS-84
  double depth_m = 0.0;  ///< positive down
  double vel_north_mps = 0.0;
  double vel_east_mps = 0.0;
  double vel_down_mps = 0.0;
};

/// Acoustic channel parameters.
struct ChannelParams {
  double sound_speed_mps = 1500.0;
  double range_noise_sd_m = 1.0;  ///< TOA noise, expressed as range SD (m)
  double loss_probability = 0.0;  ///< per packet and receiver, 0-1
  double max_range_m = 10000.0;   ///< beyond this nothing is heard
  double doppler_noise_sd_mps = 0.0;
  double processing_delay_s = 0.15;  ///< TOA to the modem printing $CACST (s)
  /// Each link (sender id, receiver id) draws its noise and losses from its own generator,
  /// seeded from this and the two ids: adding a modem changes no other link's draws.
  uint32_t seed = 1;
};

/// Slant range (m) between two nodes in a local tangent plane at their mean latitude.
double slantRange(const NodeState& a, const NodeState& b);

/// Rate of change of the slant range (m/s), positive when opening.
double rangeRate(const NodeState& a, const NodeState& b);

/// Per-modem simulator configuration.
struct SimModemConfig {
  int id = 1;
  std::string link;               ///< pty symlink path (used by the pty layer only)
  int clock_mode = 3;             ///< reported clock mode (legacy 0-3 or MM2 bit field)
  double clock_offset_s = 0.0;    ///< whole-second error of the modem clock vs UTC (s)
  int cst_version = 6;            ///< 0 or >= 6
  bool snv = true;                ///< launch data packets on the next PPS edge
  double launch_latency_s = 0.0;  ///< fixed delay after the PPS edge (s)
};

/// One line a virtual modem prints to its host.
struct Emitted {
  std::size_t modem = 0;  ///< index into the configs
  double due_s = 0.0;     ///< UTC epoch (s)
  std::string line;       ///< without CR/LF
};

/// Counters.
struct SimStats {
  uint64_t host_lines = 0;
  uint64_t host_bad_lines = 0;
  uint64_t packets_sent = 0;
  uint64_t packets_delivered = 0;
  uint64_t packets_lost = 0;
};

/// The modems and the channel.
class SimCore {
 public:
  SimCore(std::vector<SimModemConfig> modems, ChannelParams channel);

  /// Boot banner ($CAREV) of every modem at @p now_s.
  void boot(double now_s);

  /// A line the host wrote to modem @p idx at @p now_s.
  void onHostLine(std::size_t idx, const std::string& line, double now_s);

  /// Update the position of modem @p idx.
  void setState(std::size_t idx, const NodeState& s);

  /// Advance to @p now_s: run due launches; return every line due by then, in time order.
  std::vector<Emitted> poll(double now_s);

  std::size_t size() const { return modems_.size(); }
  const SimModemConfig& config(std::size_t i) const { return modems_[i].cfg; }
  const SimStats& stats() const { return stats_; }

 private:
  struct PendingTx {
    bool active = false;
    int src = 0, dest = 0, rate = 1, ack = 0, frames = 1;
    double cyc_s = 0.0;
    std::vector<std::vector<uint8_t>> data;
  };
  struct Modem {
    SimModemConfig cfg;
    NodeState state;
    PendingTx tx;
    std::map<std::string, std::string> nvram;
  };
  struct Launch {
    double at_s;
    std::size_t modem;
    bool ping;
    int src, dest, rate, ack, frames;
    std::vector<std::vector<uint8_t>> data;
  };

  void emit(std::size_t idx, double due, const std::string& line);
  void launch(const Launch& l);
  double modemClock(std::size_t idx, double utc) const {
    return utc + modems_[idx].cfg.clock_offset_s;
  }
  std::string cstLine(std::size_t rx, double toa_utc, const Launch& l, double dop) const;
  std::mt19937& linkRng(int src_id, int rx_id);

  std::vector<Modem> modems_;
  ChannelParams ch_;
  std::map<std::pair<int, int>, std::mt19937> link_rng_;  // by (sender id, receiver id)
  std::vector<Emitted> out_;
  std::vector<Launch> launches_;
  SimStats stats_;
};

}  // namespace modem
}  // namespace can_sim
