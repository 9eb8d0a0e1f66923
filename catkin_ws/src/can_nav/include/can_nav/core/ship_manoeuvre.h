#pragma once

/// @file
/// Tells the ship's straight runs from its manoeuvres (turns, starts, stops) from its position
/// fixes alone, so that the navigator can hold the ship stiff where it runs straight and let it
/// go where it turns. A survey ship on a line keeps its velocity within about 0.1 m/s over
/// 10 s; in a turn it changes it by 1-2 m/s in 15-30 s. One noise level for both (the paper's
/// 0.1 m/s^2/sqrt(Hz)) is loose on the lines, where the range-rates need the ship's velocity,
/// and still tight in the turns.
///
/// How: a constant-velocity Kalman filter with the straight-run noise follows the fixes. When
/// the NIS of the last `window` fixes sums above `gate` (a chi-square test with 2 x window
/// degrees of freedom), a manoeuvre has begun. A gentle turn fails that test only some seconds
/// after it starts, so the manoeuvre is dated `lookback` before the failing fix; the navigator
/// re-filters from there. The filter's velocity is then widened so that it follows the turn,
/// and the test runs again on fresh fixes; the manoeuvre ends once `hold` seconds pass without
/// a failure. A gap of more than `hold` between fixes counts as a manoeuvre too. ROS-free.
/// Positions in a local NED frame (m), times in UTC epoch seconds.

#include <cstdint>
#include <deque>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace can_nav {
namespace core {

class ShipManoeuvreDetector {
 public:
  struct Config {
    double q_straight = 0.03;          ///< ship acceleration on a straight run (m/s^2 / sqrt(Hz))
    double q_manoeuvre = 0.4;          ///< in a manoeuvre (m/s^2 / sqrt(Hz)); widens on a failure
    double sigma_fix = 1.5;            ///< fix noise per axis (m)
    int window = 5;                    ///< fixes in the test
    double gate = 29.6;                ///< chi-square bound on their summed NIS (10 dof: 0.1 %)
    double lookback = 10.0;            ///< a manoeuvre starts this long before the failing fix (s)
    double hold = 10.0;                ///< it ends after this long without a failure (s)
    double init_sigma_velocity = 1.0;  ///< the first fix's velocity prior (m/s)
  };
  /// [start, end] of a manoeuvre (s, UTC); end is +infinity while it lasts.
  using Interval = std::pair<double, double>;

  explicit ShipManoeuvreDetector(const Config& config);

  /// Feeds one fix (n, e in m). A fix not after the last one, or not finite, is ignored
  /// (counted). @return true when this fix begins a manoeuvre (intervals().back() is it, and
  /// *changed_from, when given, the time (s, UTC) from which the ship was straight and is now
  /// manoeuvring: what a filter re-filters from).
  bool addFix(double t, double n, double e, double* changed_from = nullptr);

  /// Every manoeuvre so far, oldest first and apart. The first fix starts none: the filter's ship
  /// starts with a velocity prior wide enough for any motion, and the first window of fixes
  /// tests it like any other.
  const std::vector<Interval>& intervals() const { return intervals_; }
  bool inManoeuvre() const { return in_manoeuvre_; }
  /// True when [t0, t1] (s, UTC) overlaps a manoeuvre, or reaches beyond `hold` after the
  /// newest fix (or there is none yet): a ship not seen for that long may be doing anything.
  bool overlaps(double t0, double t1) const;
  uint64_t ignoredFixes() const { return ignored_; }

 private:
  Config config_;
  bool started_ = false;
  bool in_manoeuvre_ = false;
  double last_t_ = 0.0, last_failure_ = 0.0;
  Eigen::Vector4d x_ = Eigen::Vector4d::Zero();  ///< n, e, v_n, v_e (m, m/s)
  Eigen::Matrix4d P_ = Eigen::Matrix4d::Zero();
  std::deque<std::pair<double, double>> window_;  ///< (time, NIS) of the last fixes
  std::vector<Interval> intervals_;
  uint64_t ignored_ = 0;
};

}  // namespace core
}  // namespace can_nav
