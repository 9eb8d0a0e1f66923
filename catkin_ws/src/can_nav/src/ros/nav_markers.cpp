#include "can_nav/ros/nav_markers.h"

#include <vector>

namespace can_nav {
namespace ros_glue {
namespace {

// Marker look (rviz). Widths in metres: the survey is a few hundred metres across.
constexpr int kEllipseSegments = 48;
constexpr int kCircleSegments = 120;
const Rgba kVehicleTrack{0.10f, 0.45f, 1.00f, 1.0f};
const Rgba kShipTrack{0.55f, 0.55f, 0.55f, 1.0f};
const Rgba kUpdateEllipse{0.85f, 0.20f, 0.85f, 0.8f};
const Rgba kCurrentEllipse{1.00f, 0.10f, 1.00f, 1.0f};
const Rgba kShipEllipse{1.00f, 0.55f, 0.00f, 1.0f};
const Rgba kAcceptedRange{0.20f, 0.80f, 0.30f, 0.7f};
const Rgba kRejectedRange{1.00f, 0.10f, 0.10f, 0.9f};

// The ship's position for the tracks (NED, on the surface).
Eigen::Vector3d shipPoint(const core::Estimate& est) {
  return Eigen::Vector3d(est.ship(0), est.ship(1), 0.0);
}

}  // namespace

NavMarkers::NavMarkers(const NodeParams& params)
    : params_(params),
      vehicle_track_(params.track_period, params.track_min_distance,
                     static_cast<size_t>(params.track_max_points)),
      ship_track_(vehicle_track_) {}

void NavMarkers::clear() {
  vehicle_track_.clear();
  ship_track_.clear();
  update_ellipses_.clear();
  accepted_circles_.clear();
  rejected_circles_.clear();
  clear_ = dirty_ = true;
}

void NavMarkers::addRange(double time, const core::Navigator::RangeGeometry& g, bool accepted) {
  if (!g.have_ship) {
    ++no_clone_circles_;
  } else {
    std::deque<CircleRecord>& circles = accepted ? accepted_circles_ : rejected_circles_;
    circles.push_back(
        CircleRecord{circle_seq_++, time, g.ship_ne, g.vehicle_depth, g.horizontal_range});
    while (circles.size() > static_cast<size_t>(params_.marker_range_circles)) circles.pop_front();
  }
  if (accepted) {
    update_ellipses_.push_back(
        EllipseRecord{ellipse_seq_++, time, g.position_ne, g.vehicle_depth, g.position_cov});
    while (update_ellipses_.size() > static_cast<size_t>(params_.marker_ellipses))
      update_ellipses_.pop_front();
  }
  dirty_ = true;
}

void NavMarkers::addEstimate(const core::Estimate& est, bool ship_initialized) {
  vehicle_track_.add(est.time, est.position);
  // Before its first fix the ship sits on the vehicle with a wide prior; a track from there
  // would draw a line that is no ship's path.
  if (ship_initialized) ship_track_.add(est.time, shipPoint(est));
  dirty_ = true;
}

visualization_msgs::MarkerArray NavMarkers::build(const core::Estimate& est, bool have_estimate,
                                                  bool ship_initialized) {
  dirty_ = false;
  visualization_msgs::MarkerArray array;
  if (clear_) {
    // After a reset: drop what the old filter drew before drawing the new one.
    visualization_msgs::Marker clear;
    clear.header.frame_id = params_.frames.map;
    clear.action = visualization_msgs::Marker::DELETEALL;
    clear.pose.orientation.w = 1.0;
    array.markers.push_back(clear);
    clear_ = false;
  }
  auto style = [this](const char* ns, int id, const Rgba& color, double width) {
    MarkerStyle st;
    st.ns = ns;
    st.id = id;
    st.color = color;
    st.width = width;
    st.frame_id = params_.frames.map;
    return st;
  };
  // A marker that fails to convert had a non-finite number in it: skip it, never send NaN.
  auto keep = [this, &array](bool ok, visualization_msgs::Marker* m) {
    if (ok && isFinite(*m)) {
      array.markers.push_back(*m);
    } else {
      ++nan_markers_;
    }
  };
  visualization_msgs::Marker m;
  auto track = [&](const core::TrackDecimator& t, const Eigen::Vector3d& now, const char* ns,
                   const Rgba& color, double width) {
    std::vector<Eigen::Vector3d> pts(t.points().begin(), t.points().end());
    if (have_estimate) pts.push_back(now);  // the line reaches the vehicle, not the last kept point
    if (pts.size() >= 2) keep(toLineStrip(pts, est.time, style(ns, 0, color, width), &m), &m);
  };
  track(vehicle_track_, est.position, "vehicle_track", kVehicleTrack, 1.5);
  if (ship_initialized) track(ship_track_, shipPoint(est), "ship_track", kShipTrack, 1.0);
  const int n_ellipses = params_.marker_ellipses;
  for (const EllipseRecord& e : update_ellipses_)
    keep(toEllipseMarker(
             e.center_ne, e.depth, e.cov_ne, e.time,
             style("update_ellipses", static_cast<int>(e.seq % n_ellipses), kUpdateEllipse, 0.8),
             kEllipseSegments, &m),
         &m);
  const int n_circles = params_.marker_range_circles;
  auto circles = [&](const std::deque<CircleRecord>& kept, const char* ns, const Rgba& color,
                     double width) {
    for (const CircleRecord& c : kept)
      keep(toCircleMarker(c.center_ne, c.depth, c.radius, c.time,
                          style(ns, static_cast<int>(c.seq % n_circles), color, width),
                          kCircleSegments, &m),
           &m);
  };
  circles(accepted_circles_, "ranges_accepted", kAcceptedRange, 0.8);
  circles(rejected_circles_, "ranges_rejected", kRejectedRange, 1.0);
  if (have_estimate) {
    keep(toEllipseMarker(est.position.head<2>(), est.position(2),
                         est.position_cov.topLeftCorner<2, 2>(), est.time,
                         style("vehicle_ellipse", 0, kCurrentEllipse, 1.0), kEllipseSegments, &m),
         &m);
    if (ship_initialized)
      keep(toEllipseMarker(est.ship.head<2>(), 0.0, est.ship_position_cov, est.time,
                           style("ship_ellipse", 0, kShipEllipse, 1.0), kEllipseSegments, &m),
           &m);
  }
  return array;
}

}  // namespace ros_glue
}  // namespace can_nav
