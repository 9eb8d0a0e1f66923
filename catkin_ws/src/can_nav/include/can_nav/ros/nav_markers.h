#pragma once

/// @file
/// What the can_nav node draws on ~markers (visualization_msgs/MarkerArray, map frame, ENU):
/// the vehicle and ship tracks, the 3-sigma ellipses after past ranges, the range circles
/// about the ship at launch (accepted and gated apart), and the current vehicle and ship
/// ellipses. Plain state and a builder: tests draw without a roscore.

#include <cstdint>
#include <deque>

#include <visualization_msgs/MarkerArray.h>

#include "can_nav/core/navigator.h"
#include "can_nav/core/viz_geometry.h"
#include "can_nav/ros/nav_params.h"

namespace can_nav {
namespace ros_glue {

class NavMarkers {
 public:
  /// Uses frames.map, marker_ellipses, marker_range_circles and the track_* parameters.
  explicit NavMarkers(const NodeParams& params);

  /// After a filter reset: forget everything; the next build() deletes what rviz shows first.
  void clear();
  /// A range the filter just fused (accepted) or gated, at its TOA (s, UTC), as the filter
  /// believes it right after (Navigator::rangeGeometry).
  void addRange(double time, const core::Navigator::RangeGeometry& g, bool accepted);
  /// Each published estimate extends the tracks (the ship's only once it has a fix).
  void addEstimate(const core::Estimate& est, bool ship_initialized);

  /// Something changed since the last build().
  bool dirty() const { return dirty_; }
  /// The whole set: every message carries everything, so an rviz started late sees it all.
  /// Markers with a non-finite number are left out and counted (nanMarkers()).
  /// @param have_estimate draw the current ellipses and reach the tracks to `est`.
  visualization_msgs::MarkerArray build(const core::Estimate& est, bool have_estimate,
                                        bool ship_initialized);

  uint64_t nanMarkers() const { return nan_markers_; }
  /// Ranges whose launch matched no ship clone: drawn without a circle.
  uint64_t rangesWithoutClone() const { return no_clone_circles_; }

 private:
  // Positions local NED (m), times UTC (s).
  struct EllipseRecord {
    uint64_t seq;
    double time;
    Eigen::Vector2d center_ne;
    double depth;
    Eigen::Matrix2d cov_ne;
  };
  struct CircleRecord {
    uint64_t seq;
    double time;
    Eigen::Vector2d center_ne;
    double depth;
    double radius;
  };

  NodeParams params_;
  core::TrackDecimator vehicle_track_, ship_track_;
  std::deque<EllipseRecord> update_ellipses_;
  std::deque<CircleRecord> accepted_circles_, rejected_circles_;
  uint64_t ellipse_seq_ = 0, circle_seq_ = 0, nan_markers_ = 0, no_clone_circles_ = 0;
  bool dirty_ = false, clear_ = false;
};

}  // namespace ros_glue
}  // namespace can_nav
