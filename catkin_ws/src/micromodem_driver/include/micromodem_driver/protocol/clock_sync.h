/**
 * @file clock_sync.h
 * @brief When each clock was last PPS-synced, and what a clock that lost PPS adds to a range's
 * variance (ROS-free). protocols.md B.2 (clock mode), B.8 item 1.
 *
 * A modem that loses PPS (GPS dropout on the ship, a vehicle's clock free-running after it
 * dives) keeps counting on its own oscillator, so its timing error grows as drift rate x time
 * since the last sync. A one-way travel time carries the error of both clocks: the sender's
 * launch instant and the receiver's arrival time.
 */
#pragma once

#include <optional>
#include <string>

#include "micromodem_driver/protocol/owtt.h"

namespace micromodem_driver {
namespace protocol {

/// Host time of the last observation in which one clock was PPS-synced.
class ClockSyncTracker {
 public:
  /**
   * @brief Record one clock-mode observation.
   * @param pps_synced the clock reported PPS sync
   * @param host_s host UTC (s) when the observation was read
   * @return true when this observation is a loss of sync (synced before, not now)
   */
  bool observe(bool pps_synced, double host_s);

  /// Forget the last sync: the clock was restarted or re-set from something other than PPS,
  /// so the time since the last sync no longer bounds its error.
  void forgetSync() { last_sync_s_.reset(); }

  /// Host UTC (s) of the last synced observation; empty when never seen synced.
  std::optional<double> lastSyncSec() const { return last_sync_s_; }

  /// The last observation said synced (false before any observation).
  bool lastObservedSynced() const { return last_synced_; }

 private:
  std::optional<double> last_sync_s_;
  bool observed_ = false;
  bool last_synced_ = false;
};

/**
 * @brief Range variance one clock adds, or why it cannot time a range.
 *
 * Synced: nothing. Not synced: (c * clock_drift * age)^2, age = @p host_s - last sync
 * (a backward host-clock step counts as age 0). Refused when it never synced
 * (kClockNeverSynced) or when age > max_unsynced_age_s (kClockStale).
 *
 * @param pps_synced clock status at the observation that timed the range
 * @param last_sync_s host UTC (s) of the clock's last synced observation; empty = never
 * @param host_s host UTC (s) of the observation that timed the range
 * @param sound_speed_mps sound speed (m/s)
 * @param p clock_drift (s/s) and max_unsynced_age_s (s)
 * @param variance_m2 set to the added variance (m^2) when the result is kNone
 * @param age_s if given, set to the age (s) of an unsynced clock, 0 for a synced one
 */
OwttError clockRangeVariance(bool pps_synced, std::optional<double> last_sync_s, double host_s,
                             double sound_speed_mps, const OwttParams& p, double* variance_m2,
                             double* age_s = nullptr);

/**
 * @brief Check the clock parameters.
 *
 * Besides signs, the drift allowed before a range is refused must not break the whole-second
 * resolution (resolveTravelTime) of a receiver whose UTC is bad: a candidate is accepted within
 * max_host_error_s (m) of the host estimate, so a wrong whole second passes only when host
 * error and clock error together reach 1 - m. Leaving the host its own m, the two clocks
 * (2 * clock_drift * max_unsynced_age_s, s) must stay below 1 - 2m (0.1 s with m = 0.45).
 * @param error names the parameter when false
 */
bool checkClockParams(const OwttParams& p, std::string* error);

}  // namespace protocol
}  // namespace micromodem_driver
