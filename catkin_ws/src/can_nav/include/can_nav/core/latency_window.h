#pragma once

/// @file
/// A bounded window of latency samples with percentiles, for diagnostics. ROS-free; the unit is
/// whatever the caller stores (can_nav stores wall seconds).

#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

namespace can_nav {
namespace core {

/// Nearest-rank percentile: the smallest sample such that at least p % of the samples are <= it,
/// i.e. sorted[ceil(p / 100 * n) - 1] (p = 0 gives the minimum).
/// @param samples any order (copied); @param p percent in [0, 100], clamped.
/// @return NaN when samples is empty.
double percentile(std::vector<double> samples, double p);

/// The last `capacity` samples, plus the count of every sample ever added.
class LatencyWindow {
 public:
  explicit LatencyWindow(size_t capacity = 1000) : capacity_(capacity ? capacity : 1) {}
  /// Non-finite samples are ignored.
  void add(double v);
  void clear() { samples_.clear(); }
  /// Over the window; NaN when it is empty.
  double percentile(double p) const;
  double max() const;
  size_t size() const { return samples_.size(); }
  /// Every sample added since construction (not only those in the window).
  uint64_t total() const { return total_; }

 private:
  size_t capacity_;
  std::deque<double> samples_;
  uint64_t total_ = 0;
};

}  // namespace core
}  // namespace can_nav
