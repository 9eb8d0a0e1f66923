/**
 * @file fleet_tracker.h
 * @brief The ship side of the status uplink: decodes every received packet, keeps each
 * vehicle's last report and its link counters, and says which vehicles are stale. ROS-free.
 */
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "can_fleet/core/status_packet.h"

namespace can_fleet {
namespace core {

/// A vehicle of the fleet: its name (namespace) and modem id.
struct VehicleId {
  std::string name;
  int modem_id = 0;
};

/**
 * @brief Parse "auv1:2,auv2:3" (name:modem_id, comma separated; blanks around items ignored).
 * Names are non-empty, of [A-Za-z0-9_] starting with a letter (a ROS name and a MOOS NAME);
 * ids are 0-255 (the modems' address range); both are unique.
 * @return false with the reason in @p error
 */
bool parseVehicleList(const std::string& text, std::vector<VehicleId>* out, std::string* error);

/// One vehicle's state as the ship knows it.
struct VehicleTrack {
  VehicleId id;
  bool received = false;   ///< a report decoded at least once
  StatusReport last;       ///< the last accepted report (time resolved against its reception)
  double last_rx_s = 0.0;  ///< receiver time of the last accepted report (s)
  uint64_t packets_ok = 0;
  uint64_t packets_bad = 0;            ///< from this vehicle's modem id but refused by the decoder
  uint64_t duplicates = 0;             ///< the same sequence number as the last accepted: dropped
  uint64_t missed_cycles = 0;          ///< cycles with no accepted report between two accepted ones
  uint32_t ranges_used_since = 0;      ///< between the last two accepted reports
  uint32_t ranges_rejected_since = 0;  ///< between the last two accepted reports
  uint64_t ranges_used_total = 0;      ///< summed over accepted reports since the first
  uint64_t ranges_rejected_total = 0;
  std::map<std::string, uint64_t> bad_reasons;  ///< statusErrorName -> count
};

/// What became of one received packet.
struct UplinkOutcome {
  enum Kind { kAccepted, kForeign, kMalformed, kDuplicate } kind = kForeign;
  StatusError error = StatusError::kNone;  ///< kMalformed: why
  int vehicle = -1;                        ///< index into vehicles(), -1 when foreign
};

class FleetTracker {
 public:
  /**
   * @param cycle_s the TDMA cycle (s): a vehicle reports once per cycle
   * @param stale_cycles cycles without a report after which a vehicle is stale
   * @param start_s receiver time (s) the tracker starts at: a vehicle never heard from is stale
   *        stale_cycles cycles after it
   */
  FleetTracker(std::vector<VehicleId> vehicles, double cycle_s, int stale_cycles, double start_s);

  /**
   * @brief One packet received from modem @p src at receiver UTC time @p rx_s (s).
   * Foreign (an unknown src) and malformed packets are counted and change nothing else.
   */
  UplinkOutcome onUplink(int src, const uint8_t* data, std::size_t n, double rx_s);

  const std::vector<VehicleTrack>& vehicles() const { return tracks_; }
  /// Whether vehicle @p i has had no accepted report for more than stale_cycles cycles.
  bool stale(std::size_t i, double now_s) const;
  /// Seconds since vehicle @p i's last accepted report was received (s), -1 when never.
  double rxAge(std::size_t i, double now_s) const;
  /// Dropped packets by reason: "foreign_src", "duplicate" and statusErrorName()s.
  const std::map<std::string, uint64_t>& dropped() const { return dropped_; }
  uint64_t foreign() const { return foreign_; }
  double staleAfterS() const { return cycle_s_ * stale_cycles_; }

 private:
  std::vector<VehicleTrack> tracks_;
  double cycle_s_;
  int stale_cycles_;
  double start_s_;
  uint64_t foreign_ = 0;
  std::map<std::string, uint64_t> dropped_;
};

}  // namespace core
}  // namespace can_fleet
