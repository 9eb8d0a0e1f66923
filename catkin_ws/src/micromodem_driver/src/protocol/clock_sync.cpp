#include "micromodem_driver/protocol/clock_sync.h"

#include <cmath>

namespace micromodem_driver {
namespace protocol {

bool ClockSyncTracker::observe(bool pps_synced, double host_s) {
  const bool lost = observed_ && last_synced_ && !pps_synced;
  observed_ = true;
  last_synced_ = pps_synced;
  if (pps_synced && std::isfinite(host_s)) last_sync_s_ = host_s;
  return lost;
}

OwttError clockRangeVariance(bool pps_synced, std::optional<double> last_sync_s, double host_s,
                             double sound_speed_mps, const OwttParams& p, double* variance_m2,
                             double* age_s) {
  if (age_s) *age_s = 0.0;
  if (pps_synced) {
    *variance_m2 = 0.0;
    return OwttError::kNone;
  }
  if (!last_sync_s) return OwttError::kClockNeverSynced;
  if (!std::isfinite(host_s) || !std::isfinite(*last_sync_s)) return OwttError::kNotFinite;
  const double age = std::fmax(0.0, host_s - *last_sync_s);
  if (age_s) *age_s = age;
  if (age > p.max_unsynced_age_s) return OwttError::kClockStale;
  const double sd_m = sound_speed_mps * p.clock_drift * age;
  *variance_m2 = sd_m * sd_m;
  return OwttError::kNone;
}

bool checkClockParams(const OwttParams& p, std::string* error) {
  if (!std::isfinite(p.clock_drift) || p.clock_drift < 0.0) {
    *error = "vehicle/clock_drift must be >= 0 (s/s)";
    return false;
  }
  if (!std::isfinite(p.max_unsynced_age_s) || p.max_unsynced_age_s < 0.0) {
    *error = "vehicle/max_unsynced_age_s must be >= 0";
    return false;
  }
  if (!(2.0 * p.clock_drift * p.max_unsynced_age_s < 1.0 - 2.0 * p.max_host_error_s)) {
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
