/**
 * @file modem_engine.h
 * @brief Protocol state of one modem, ship or vehicle role (ROS-free).
 *
 * Lines from the modem go in through onLine(); slot starts through onSlot(). Everything the
 * engine wants done comes out through the Output callbacks, on the caller's thread. The engine
 * is not thread-safe; the glue serialises calls with a mutex.
 */
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "micromodem_driver/protocol/can_packet.h"
#include "micromodem_driver/protocol/clock_sync.h"
#include "micromodem_driver/protocol/nmea.h"
#include "micromodem_driver/protocol/owtt.h"
#include "micromodem_driver/protocol/sentences.h"
#include "micromodem_driver/protocol/tdma.h"

namespace micromodem_driver {
namespace protocol {

/// Which end of the link this modem is.
enum class Role { kShip, kVehicle };

/// Engine parameters (the glue fills these from ROS parameters).
struct EngineParams {
  Role role = Role::kVehicle;
  int modem_id = 2;                                                ///< own acoustic id (NVRAM SRC)
  bool require_checksum = true;                                    ///< reject lines without `*hh`
  std::size_t max_line_length = marine_io::kDefaultMaxLineLength;  ///< bytes
  ClockModeFormat clock_format = ClockModeFormat::kLegacy;
  bool mm2 = false;  ///< MM2: $CCTMS/$CCTMQ instead of $CCCLK/$CCCFQ
  std::vector<std::pair<std::string, std::string>> nvram;  ///< $CCCFG sent at start-up

  // Ship role.
  double snv_launch_delay_s = 1.0;      ///< TOL = floor(time $CCCYC sent) + this (s) [uncertain]
  double tol_offset_s = 0.0;            ///< fixed extra launch latency (s) [uncertain]
  double tol_check_tolerance_s = 0.01;  ///< $CAXST vs predicted TOL before counting a mismatch
  double transducer_depth_m = 1.0;      ///< ship transducer depth, positive down (m)
  double max_fix_age_s = 2.0;           ///< older GPS fixes are sent flagged invalid (s)
  /// Vehicles whose data packets are status uplinks; others are counted foreign and dropped.
  std::set<int> uplink_accepted_src;

  // Vehicle role.
  std::set<int> accepted_src;  ///< CAN packets from other ids are dropped; empty = none
  OwttParams owtt;  ///< travel-time limits and the clock model (require_pps, clock_drift, ...)
  /// Drop packets whose sender flags lack PPS sync (the sender's strict mode). When false, a
  /// sender that lost PPS is treated like the receiver: inflated, or refused when too old.
  bool require_sender_sync = false;
  bool doppler_positive_closing = true;  ///< sign of the modem's Doppler, see README
  double max_abs_doppler_mps = 3.0;      ///< |dop| above this marks range-rate invalid (m/s)
  double range_sigma_m = 0.0;            ///< published range SD (m); 0 = estimator default
  double range_rate_sigma_mps = 0.0;     ///< published range-rate SD (m/s); 0 = estimator default
  double pair_timeout_s = 3.0;           ///< max gap between $CARXD and its $CACST (s)
  double sound_speed_mps = 1500.0;       ///< initial sound speed (m/s)
  /// A status payload older than this at its slot is not sent (s); one cycle by default.
  double uplink_max_age_s = 30.0;

  /// Base range SD (m) under the clock term of a range from an unsynced clock when
  /// range_sigma_m is 0: "estimator default" (variance 0) cannot be added to. Keep it equal to
  /// the estimator's (can_nav sigma_range_m, 1 m).
  double unsynced_range_sigma_m = 1.0;
};

/// One OWTT range ready to publish.
struct OwttResult {
  double tol_s = 0.0;  ///< UTC epoch (s)
  double toa_s = 0.0;  ///< UTC epoch (s)
  int src = 0;
  int dest = 0;
  double travel_time_s = 0.0;
  double sound_speed_mps = 0.0;
  double range_m = 0.0;
  double range_variance = 0.0;  ///< m^2; 0 = estimator default (synced clocks, range_sigma_m 0)
  double clock_variance = 0.0;  ///< m^2, the clocks' drift share of range_variance (0 if synced)
  bool clock_degraded = false;  ///< a clock was not PPS-synced; range_variance is inflated
  double range_rate_mps = 0.0;  ///< positive opening
  double range_rate_variance = 0.0;
  bool range_rate_valid = false;
  double ship_lat_deg = 0.0;
  double ship_lon_deg = 0.0;
  double ship_depth_m = 0.0;
  bool ship_position_valid = false;
  int clock_mode = 0;  ///< raw receiver clock mode
  uint16_t seq = 0;
};

/// Latest ship GPS fix, from the glue.
struct ShipFix {
  bool valid = false;
  double stamp_s = 0.0;  ///< UTC epoch (s)
  double lat_deg = 0.0;
  double lon_deg = 0.0;
};

/// The vehicle's latest status payload, from the glue (opaque bytes: can_fleet encodes them).
struct UplinkPayload {
  std::vector<uint8_t> data;
  double stamp_s = 0.0;  ///< host UTC (s) the payload was made
};

/// One data frame the ship heard from a vehicle (the payload is not decoded here).
struct UplinkFrame {
  int src = 0;
  int dest = 0;
  int rate = -1;  ///< from the $CACYC announcing the packet, -1 when none did
  std::vector<uint8_t> data;
  double host_s = 0.0;  ///< host UTC (s) the frame was read
};

/// Everything counted; published as diagnostics.
struct EngineStats {
  uint64_t rx_lines = 0;
  uint64_t tx_lines = 0;
  uint64_t frame_errors = 0;  ///< non-checksum framing failures
  uint64_t checksum_errors = 0;
  uint64_t parse_errors = 0;  ///< typed parse failures, all reasons
  /// typed parse failures per sentenceErrorName() (diagnostics `parse_error/<reason>`)
  std::map<std::string, uint64_t> parse_error_reasons;
  uint64_t unknown_sentences = 0;
  uint64_t can_tx = 0;
  uint64_t can_rx = 0;  ///< valid CAN packets decoded
  uint64_t can_crc_errors = 0;
  uint64_t can_other_errors = 0;  ///< size/magic/version/range
  uint64_t can_wrong_src = 0;
  uint64_t modem_bad_crc = 0;  ///< $CAMSG,BAD_CRC and $CACST mode 1
  uint64_t packet_timeouts = 0;
  uint64_t ranges = 0;
  uint64_t rejected_clock = 0;  ///< strict: require_pps, require_utc_good, require_sender_sync
  uint64_t rejected_other = 0;  ///< ambiguous / out of range / unpaired
  uint64_t tol_mismatch = 0;    ///< ship: $CAXST time != predicted TOL
  uint64_t modem_errors = 0;    ///< $CAERR
  uint64_t reboots = 0;         ///< $CAREV,INIT
  // Status uplink, vehicle: what went into its slot's frame.
  uint64_t uplink_tx = 0;       ///< payloads sent
  uint64_t uplink_none = 0;     ///< slots with no payload queued yet (an empty frame went)
  uint64_t uplink_stale = 0;    ///< payload older than uplink_max_age_s (an empty frame went)
  uint64_t uplink_too_big = 0;  ///< payload larger than the slot's frame (an empty frame went)
  // Status uplink, ship: data packets heard.
  uint64_t uplink_rx = 0;       ///< frames from accepted vehicles, handed out
  uint64_t uplink_empty = 0;    ///< empty frames from accepted vehicles (nothing to report)
  uint64_t uplink_foreign = 0;  ///< frames from ids not in uplink_accepted_src, dropped
  uint64_t uplink_bad = 0;      ///< $CARXD that does not parse or overflows its rate's frame
  int last_clock_mode = -1;
  double last_toa_host_s = 0.0;  ///< host time of the last TOA used (0 = never)
  double last_xst_tol_error_s = 0.0;
  double modem_clock_skew_s = 0.0;  ///< modem minus host, from the last clock reply
  std::string firmware;

  // Clock faults (clock_sync.h), either clock: this modem's or the sender's.
  uint64_t rejected_clock_never_synced = 0;  ///< a clock not synced and never seen synced
  uint64_t rejected_clock_stale = 0;         ///< unsynced longer than owtt.max_unsynced_age_s
  uint64_t ranges_clock_degraded = 0;        ///< ranges published with a clock-inflated variance
  double clock_last_sync_s = 0.0;  ///< host UTC (s) this modem was last seen synced; 0 = never
  /// sender id -> host UTC (s) of its last packet flagged PPS-synced (vehicle)
  std::map<int, double> sender_clock_last_sync_s;
};

/// Callbacks the engine uses.
struct EngineOutput {
  std::function<void(const std::string&)> send;  ///< write one line (no CR/LF) to the modem
  std::function<void(const OwttResult&)> range;  ///< publish a range
  std::function<void(const std::string& level, const std::string&)> status;  ///< log/status
  std::function<void(const UplinkFrame&)> uplink = nullptr;  ///< ship: a vehicle's data frame
};

/// The protocol state machine of one modem.
class ModemEngine {
 public:
  ModemEngine(EngineParams p, EngineOutput out);

  /// Lines to send once the port is open: NVRAM config and a keep-alive query.
  std::vector<std::string> startupLines() const;

  /// Clock-set line carrying @p next_second_s (a whole UTC second).
  std::string clockSetLine(double next_second_s) const;

  /// Keep-alive query line.
  std::string keepAliveLine() const;

  /**
   * @brief Tell the engine a clock-set line was written to the modem.
   *
   * A modem last seen without PPS takes the set from the host's timing, not from the PPS grid,
   * so its last sync no longer bounds its error and is forgotten (ranges timed by it are then
   * refused until it syncs again). A synced modem applies the set on a PPS edge: kept.
   */
  void onClockSetSent();

  /**
   * @brief Handle one raw line from the modem.
   * @param line text without CR/LF
   * @param host_s host UTC epoch (s) when the line was read (log time in replay)
   */
  void onLine(const std::string& line, double host_s);

  /// Handle a slot start; @p host_s is the current host UTC time (s).
  void onSlot(const Slot& slot, const SlotEvent& ev, double host_s);

  /// Vehicle: the payload its next status slots send while it is fresh.
  void setUplinkPayload(const UplinkPayload& p) { uplink_ = p; }

  /// Update the ship GPS fix.
  void setShipFix(const ShipFix& f) { fix_ = f; }

  /// Update the sound speed (m/s); non-finite or implausible values are ignored.
  bool setSoundSpeed(double c_mps);
  double soundSpeed() const { return sound_speed_; }

  const EngineStats& stats() const { return stats_; }
  const EngineParams& params() const { return p_; }

 private:
  void send(const std::string& line);
  void handle(const Sentence& s, double host_s);
  void onRxd(const Rxd& r, double host_s);
  void onCst(const Cst& c, double host_s);
  void tryPair();
  void onDrq(const Drq& d, double host_s);
  std::vector<uint8_t> uplinkFrameData(const Drq& d, double host_s);
  void onUplinkRxd(const Rxd& r, double host_s);

  void observeOwnClock(int raw_mode, double host_s);

  // Each keeps its clock's last sync as of the line itself: a later line must not change the
  // age of the clock that timed this one.
  struct PendingPacket {
    CanPacket pkt;
    int dest = 0;
    double host_s = 0.0;
    std::optional<double> sender_last_sync_s;
  };
  struct PendingCst {
    Cst cst;
    double host_s = 0.0;
    std::optional<double> receiver_last_sync_s;
  };

  EngineParams p_;
  EngineOutput out_;
  double sound_speed_;
  ShipFix fix_;
  EngineStats stats_;
  uint16_t seq_ = 0;
  std::optional<PendingPacket> pending_pkt_;
  std::optional<PendingCst> pending_cst_;
  std::optional<double> predicted_tol_;           // ship: TOL of the packet in flight
  std::optional<UplinkPayload> uplink_;           // vehicle: latest status payload
  std::optional<std::pair<Cyc, double>> rx_cyc_;  // ship: last packet announced, host time
  int own_clock_mode_ = -1;  // last clock mode of this modem ($CAXST/$CACST/$CATOA)
  ClockSyncTracker own_clock_;
  std::map<int, ClockSyncTracker> sender_clocks_;  // by sender id
};

}  // namespace protocol
}  // namespace micromodem_driver
