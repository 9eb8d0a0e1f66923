#include "can_fleet/core/status_builder.h"

#include <algorithm>
#include <cmath>

#include "can_fleet/core/ellipse.h"

namespace can_fleet {
namespace core {

bool StatusBuilder::setEstimate(const NavEstimate& e) {
  if (!std::isfinite(e.time_s) || e.time_s < 0.0 || !std::isfinite(e.east_m) ||
      !std::isfinite(e.north_m)) {
    ++counters_.bad_estimates;
    return false;
  }
  estimate_ = e;
  have_estimate_ = true;
  Ellipse unused;
  ellipse_ok_ = e.covariance_valid &&
                ellipseFromCovariance(e.var_east_m2, e.cov_en_m2, e.var_north_m2, &unused);
  if (e.covariance_valid && !ellipse_ok_) ++counters_.bad_covariances;
  return true;
}

void StatusBuilder::setHealth(const NavHealth& h) {
  health_ = h;
  have_health_ = true;
}

void StatusBuilder::setFrontseat(const FrontseatState& f) {
  frontseat_ = f;
  have_frontseat_ = true;
}

StatusReport StatusBuilder::next(double now_s) {
  StatusReport r;
  r.time_s = now_s;
  if (have_estimate_) {
    const NavEstimate& e = estimate_;
    r.time_s = e.time_s;
    r.position_valid = true;
    r.east_m = e.east_m;
    r.north_m = e.north_m;
    r.depth_valid = std::isfinite(e.depth_m);
    r.depth_m = e.depth_m;
    r.heading_valid = e.heading_valid && std::isfinite(e.heading_rad);
    r.heading_rad = e.heading_rad;
    r.speed_valid = e.speed_valid && std::isfinite(e.speed_mps);
    r.speed_mps = e.speed_mps;
    Ellipse el;
    if (ellipse_ok_ && ellipseFromCovariance(e.var_east_m2, e.cov_en_m2, e.var_north_m2, &el)) {
      r.ellipse_valid = true;
      r.sigma_major_m = el.major_m;
      r.sigma_minor_m = el.minor_m;
      r.orientation_rad = el.orientation_rad;
    }
  }
  if (have_health_) {
    r.estimator = estimatorFromName(health_.estimator);
    r.initialized = health_.initialized;
    r.diverged = health_.diverged;
    r.ranges_used = static_cast<uint32_t>(health_.ranges_used & 0xFFu);
    r.ranges_rejected = static_cast<uint32_t>(health_.ranges_rejected & 0xFFu);
  }
  if (have_frontseat_) {
    r.helm = helmModeFromCode(frontseat_.mode);
    r.fault = faultFromCode(frontseat_.error);
    r.backseat_commanding = frontseat_.backseat_commanding;
    // Anything not a number or below 0 is "not reported" (the message's convention is -1).
    if (std::isfinite(frontseat_.battery_percent) && frontseat_.battery_percent >= 0.0) {
      r.battery_percent = static_cast<int>(std::lround(std::min(frontseat_.battery_percent, 1e6)));
    }
  }
  r.seq = seq_++;
  ++counters_.reports;
  return r;
}

}  // namespace core
}  // namespace can_fleet
