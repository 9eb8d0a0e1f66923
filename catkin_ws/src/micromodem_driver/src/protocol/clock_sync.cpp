#include "micromodem_driver/protocol/clock_sync.h"

#include <cmath>

namespace micromodem_driver {
namespace protocol {

bool ClockSyncTracker::observe(bool pps_synced, double host_sec) {
  const bool lost = observed_ && last_synced_ && !pps_synced;
  observed_ = true;
  last_synced_ = pps_synced;
  if (pps_synced && std::isfinite(host_sec)) last_sync_sec_ = host_sec;
  return lost;
}

OwttError clockRangeVariance(bool pps_synced, std::optional<double> last_sync_sec, double host_sec,
                             double sound_speed_mps, const OwttParams& p, double* variance_m2,
                             double* age_sec) {
  if (age_sec) *age_sec = 0.0;
  if (pps_synced) {
    *variance_m2 = 0.0;
    return OwttError::kNone;
  }
  if (!last_sync_sec) return OwttError::kClockNeverSynced;
  if (!std::isfinite(host_sec) || !std::isfinite(*last_sync_sec)) return OwttError::kNotFinite;
  const double age = std::fmax(0.0, host_sec - *last_sync_sec);
  if (age_sec) *age_sec = age;
  if (age > p.max_unsynced_age_sec) return OwttError::kClockStale;
  const double sd_m = sound_speed_mps * p.clock_drift * age;
  *variance_m2 = sd_m * sd_m;
  return OwttError::kNone;
}

bool checkClockParams(const OwttParams& p, std::string* error) {
  if (!std::isfinite(p.clock_drift) || p.clock_drift < 0.0) {
    *error = "vehicle/clock_drift must be >= 0 (s/s)";
    return false;
  }
  if (!std::isfinite(p.max_unsynced_age_sec) || p.max_unsynced_age_sec < 0.0) {
    *error = "vehicle/max_unsynced_age_s must be >= 0";
    return false;
  }
  if (!(2.0 * p.clock_drift * p.max_unsynced_age_sec < 1.0 - 2.0 * p.max_host_error_sec)) {
    *error =
        "vehicle/clock_drift x vehicle/max_unsynced_age_s too large: two clocks drifting that "
        "long (2 x drift x age) must stay below 1 - 2 x vehicle/max_host_error_s, or the whole "
        "second of a receiver with bad UTC can be resolved wrongly";
    return false;
  }
  return true;
}

}  // namespace protocol
}  // namespace micromodem_driver
