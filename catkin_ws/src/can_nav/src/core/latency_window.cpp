#include "can_nav/core/latency_window.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace can_nav {
namespace core {

double percentile(std::vector<double> samples, double p) {
  if (samples.empty()) return std::numeric_limits<double>::quiet_NaN();
  p = std::min(std::max(p, 0.0), 100.0);
  const size_t n = samples.size();
  size_t rank = static_cast<size_t>(std::ceil(p / 100.0 * static_cast<double>(n) - 1e-9));
  rank = std::min(std::max<size_t>(rank, 1), n);
  std::nth_element(samples.begin(), samples.begin() + (rank - 1), samples.end());
  return samples[rank - 1];
}

void LatencyWindow::add(double v) {
  if (!std::isfinite(v)) return;
  samples_.push_back(v);
  ++total_;
  while (samples_.size() > capacity_) samples_.pop_front();
}

double LatencyWindow::percentile(double p) const {
  return core::percentile(std::vector<double>(samples_.begin(), samples_.end()), p);
}

double LatencyWindow::max() const {
  if (samples_.empty()) return std::numeric_limits<double>::quiet_NaN();
  return *std::max_element(samples_.begin(), samples_.end());
}

}  // namespace core
}  // namespace can_nav
