#include "micromodem_driver/protocol/owtt.h"

#include <cmath>

namespace micromodem_driver {
namespace protocol {

ClockStatus decodeClockMode(int raw, ClockModeFormat fmt) {
  ClockStatus c;
  if (raw < 0) return c;
  if (fmt == ClockModeFormat::kLegacy) {
    c.pps_synced = (raw & 0x2) != 0;
    c.utc_good = (raw & 0x1) != 0;
  } else {
    const int rtc = raw & 0x3;
    const int pps = (raw >> 2) & 0x7;
    c.pps_synced = pps == 3;
    c.utc_good = rtc == 2 || rtc == 3;
  }
  return c;
}

const char* owttErrorName(OwttError e) {
  switch (e) {
    case OwttError::kNone:
      return "ok";
    case OwttError::kNotPpsSynced:
      return "receiver clock not PPS-synced";
    case OwttError::kUtcBad:
      return "receiver clock UTC not good";
    case OwttError::kAmbiguous:
      return "whole second ambiguous";
    case OwttError::kOutOfRange:
      return "travel time out of range";
    case OwttError::kNotFinite:
      return "non-finite input";
    case OwttError::kClockNeverSynced:
      return "clock never PPS-synced";
    case OwttError::kClockStale:
      return "clock unsynced for too long";
  }
  return "unknown";
}

OwttError resolveTravelTime(double tol_s, double toa_modem_s, double host_rx_s,
                            const ClockStatus& clock, const OwttParams& p, double* travel_time_s) {
  if (!std::isfinite(tol_s) || !std::isfinite(toa_modem_s) || !std::isfinite(host_rx_s)) {
    return OwttError::kNotFinite;
  }
  if (p.require_pps && !clock.pps_synced) return OwttError::kNotPpsSynced;
  if (p.require_utc_good && !clock.utc_good) return OwttError::kUtcBad;
  double tt = 0.0;
  if (clock.utc_good) {
    tt = toa_modem_s - tol_s;
  } else {
    // Differences of large epochs lose only ~0.1 us in double; fine against 1 m = 0.7 ms.
    const double diff = toa_modem_s - tol_s;
    const double frac = diff - std::floor(diff);
    const double approx = host_rx_s - p.host_rx_latency_s - tol_s;
    const double k = std::round(approx - frac);
    tt = frac + k;
    if (std::fabs(approx - tt) > p.max_host_error_s) return OwttError::kAmbiguous;
  }
  if (!(tt >= p.min_travel_time_s && tt <= p.max_travel_time_s)) return OwttError::kOutOfRange;
  *travel_time_s = tt;
  return OwttError::kNone;
}

double dopplerToRangeRate(double doppler_mps, bool doppler_positive_closing) {
  return doppler_positive_closing ? -doppler_mps : doppler_mps;
}

}  // namespace protocol
}  // namespace micromodem_driver
