/**
 * @file owtt.h
 * @brief Clock modes, one-way travel time with whole-second ambiguity resolution and Doppler to
 * range-rate (ROS-free). protocols.md B.2, B.8; modeling_notes.md section 5.
 */
#pragma once

#include <cstdint>
#include <string>

namespace micromodem_driver {
namespace protocol {

/// How to read the clock-mode field (`toa_mode`) of `$CACST`/`$CAXST`/`$CATOA`.
enum class ClockModeFormat {
  kLegacy,    ///< MM1 and MM2 before 2.0.26038: 0..3 (bit 1 = PPS synced, bit 0 = clock good)
  kBitfield,  ///< MM2 >= 2.0.26038: bits 0-1 RTC source, bits 2-4 PPS source
};

/// Interpreted clock mode.
struct ClockStatus {
  bool pps_synced = false;  ///< fractional second of the modem clock is on the PPS grid
  bool utc_good = false;    ///< whole seconds of the modem clock are UTC
};

/// Decode a raw clock-mode value; goby's mapping is used for the bit field (PPS source 3 = EXT).
ClockStatus decodeClockMode(int raw, ClockModeFormat fmt);

/// Parameters for travel-time resolution.
struct OwttParams {
  double min_travel_time_s = 0.0;  ///< reject below this (s)
  double max_travel_time_s = 7.0;  ///< reject above this (s); ~10 km at 1500 m/s
  /// Reject when the receiver clock is not PPS-synced (the strict mode). When false, a range
  /// from a clock that lost PPS is kept with its variance inflated by the drift since its last
  /// sync (clock_sync.h), and refused past max_unsynced_age_s or when it never synced.
  bool require_pps = false;
  bool require_utc_good = false;   ///< reject when the receiver clock's whole second is bad
  double host_rx_latency_s = 0.1;  ///< typical delay from TOA to the host reading $CACST (s)
  double max_host_error_s = 0.45;  ///< reject when host and modem disagree by more than this
  /// Rate error of a clock that lost PPS (s/s, dimensionless), taken as one standard deviation.
  /// 1e-6: a temperature-compensated crystal (TCXO) is specified to about +-1 ppm over
  /// temperature; an oven-controlled or atomic clock is 1e-8 or better.
  double clock_drift = 1e-6;
  /// Refuse ranges from a clock last PPS-synced longer ago than this (s). 600 s: at 1e-6 the
  /// clock term (0.9 m SD at 1500 m/s) has grown to about the 1 m range SD, and a constant-rate
  /// drift model is a guess that gets worse with time (the crystal warms or cools on a dive).
  double max_unsynced_age_s = 600.0;
};

/// Why a TOA/TOL pair did not give a travel time.
enum class OwttError {
  kNone = 0,
  kNotPpsSynced,      ///< receiver clock mode says no PPS
  kUtcBad,            ///< require_utc_good and the receiver's UTC is not good
  kAmbiguous,         ///< the host-clock estimate is too far from a whole-second candidate
  kOutOfRange,        ///< travel time outside [min, max]
  kNotFinite,         ///< NaN or Inf input
  kClockNeverSynced,  ///< a clock is not PPS-synced and was never seen synced
  kClockStale,        ///< a clock is not PPS-synced and its last sync is too old
};

/// Stable name of an OwttError.
const char* owttErrorName(OwttError e);

/**
 * @brief Travel time from TOL and TOA, resolving the whole-second ambiguity (protocols.md B.8).
 *
 * The fractional second of (TOA - TOL) is trusted whenever the receiver is PPS-synced. The
 * whole second comes from the modem TOA when its UTC is good; otherwise from the host receive
 * time minus the expected reporting latency, which only has to be right to within half a
 * second.
 *
 * @param tol_s time of launch, UTC epoch (s), from the CAN packet
 * @param toa_modem_s TOA as printed by the receiving modem, epoch (s) on the modem clock
 * @param host_rx_s host UTC time (s) when the line carrying the TOA was read
 * @param clock receiver clock status at TOA
 * @param p limits
 * @param travel_time_s result (s)
 */
OwttError resolveTravelTime(double tol_s, double toa_modem_s, double host_rx_s,
                            const ClockStatus& clock, const OwttParams& p, double* travel_time_s);

// The sound-speed equations (Mackenzie, UNESCO) are marine_io's (marine_io/sound_speed.h).

/**
 * @brief Modem Doppler (m/s) to range-rate (m/s, positive when the range is opening).
 *
 * The modem's sign is undocumented (protocols.md B.8 item 7). The default assumption
 * `doppler_positive_closing = true` follows the acoustic convention: a positive Doppler shift
 * (higher received frequency) means the source and receiver approach, so the range shrinks.
 * @param doppler_mps `dop` field of `$CACST` (m/s)
 */
double dopplerToRangeRate(double doppler_mps, bool doppler_positive_closing);

}  // namespace protocol
}  // namespace micromodem_driver
