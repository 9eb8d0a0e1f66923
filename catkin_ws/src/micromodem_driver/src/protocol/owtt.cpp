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

OwttError resolveTravelTime(double tol_sec, double toa_modem_sec, double host_rx_sec,
                            const ClockStatus& clock, const OwttParams& p,
                            double* travel_time_sec) {
  if (!std::isfinite(tol_sec) || !std::isfinite(toa_modem_sec) || !std::isfinite(host_rx_sec)) {
    return OwttError::kNotFinite;
  }
  if (p.require_pps && !clock.pps_synced) return OwttError::kNotPpsSynced;
  if (p.require_utc_good && !clock.utc_good) return OwttError::kUtcBad;
  double tt = 0.0;
  if (clock.utc_good) {
    tt = toa_modem_sec - tol_sec;
  } else {
    // Differences of large epochs lose only ~0.1 us in double; fine against 1 m = 0.7 ms.
    const double diff = toa_modem_sec - tol_sec;
    const double frac = diff - std::floor(diff);
    const double approx = host_rx_sec - p.host_rx_latency_sec - tol_sec;
    const double k = std::round(approx - frac);
    tt = frac + k;
    if (std::fabs(approx - tt) > p.max_host_error_sec) return OwttError::kAmbiguous;
  }
  if (!(tt >= p.min_travel_time_sec && tt <= p.max_travel_time_sec)) return OwttError::kOutOfRange;
  *travel_time_sec = tt;
  return OwttError::kNone;
}

double soundSpeedMackenzie(double t, double s, double d) {
  return 1448.96 + 4.591 * t - 5.304e-2 * t * t + 2.374e-4 * t * t * t + 1.340 * (s - 35.0) +
         1.630e-2 * d + 1.675e-7 * d * d - 1.025e-2 * t * (s - 35.0) - 7.139e-13 * t * d * d * d;
}

double soundSpeedUnesco(double s, double t, double p0) {
  const double p = p0 / 10.0;  // the fit is in bar
  const double sr = std::sqrt(std::fabs(s));
  const double d = 1.727e-3 - 7.9836e-6 * p;
  const double b1 = 7.3637e-5 + 1.7945e-7 * t;
  const double b0 = -1.922e-2 - 4.42e-5 * t;
  const double b = b0 + b1 * p;
  const double a3 = (-3.389e-13 * t + 6.649e-12) * t + 1.100e-10;
  const double a2 = ((7.988e-12 * t - 1.6002e-10) * t + 9.1041e-9) * t - 3.9064e-7;
  const double a1 =
      (((-2.0122e-10 * t + 1.0507e-8) * t - 6.4885e-8) * t - 1.2580e-5) * t + 9.4742e-5;
  const double a0 = (((-3.21e-8 * t + 2.006e-6) * t + 7.164e-5) * t - 1.262e-2) * t + 1.389;
  const double a = ((a3 * p + a2) * p + a1) * p + a0;
  const double c3 = (-2.3643e-12 * t + 3.8504e-10) * t - 9.7729e-9;
  const double c2 =
      (((1.0405e-12 * t - 2.5335e-10) * t + 2.5974e-8) * t - 1.7107e-6) * t + 3.1260e-5;
  const double c1 =
      (((-6.1185e-10 * t + 1.3621e-7) * t - 8.1788e-6) * t + 6.8982e-4) * t + 0.153563;
  const double c0 =
      ((((3.1464e-9 * t - 1.47800e-6) * t + 3.3420e-4) * t - 5.80852e-2) * t + 5.03711) * t +
      1402.388;
  const double c = ((c3 * p + c2) * p + c1) * p + c0;
  return c + (a + b * sr + d * s) * s;
}

double depthToPressureDbar(double depth_m, double lat_deg) {
  const double sl = std::sin(lat_deg * M_PI / 180.0);
  const double c1 = (5.92 + 5.25 * sl * sl) * 1e-3;
  const double disc = (1.0 - c1) * (1.0 - c1) - 8.84e-6 * depth_m;
  return ((1.0 - c1) - std::sqrt(std::fmax(disc, 0.0))) / 4.42e-6;
}

double soundSpeedUnescoDepth(double t90_c, double s_psu, double depth_m, double lat_deg) {
  return soundSpeedUnesco(s_psu, 1.00024 * t90_c, depthToPressureDbar(depth_m, lat_deg));
}

double dopplerToRangeRate(double doppler_mps, bool doppler_positive_closing) {
  return doppler_positive_closing ? -doppler_mps : doppler_mps;
}

}  // namespace protocol
}  // namespace micromodem_driver
