#include "can_tools/bound_figures.h"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>

#include "can_tools/plot.h"
#include "can_tools/png.h"

namespace can_tools {

namespace {

// BGR: filter north/east dark, smoother north/east light.
const cv::Scalar kFilterN(200, 90, 20), kFilterE(40, 40, 220), kSmoothN(230, 180, 120),
    kSmoothE(140, 140, 250), kVehicle(200, 90, 20), kShip(120, 120, 120), kRange(60, 160, 60);

Plot sigmaPlot(const BoundResult& r, const std::string& title, int width, int height) {
  std::vector<double> t, fn, fe, sn, se;
  const double t0 = r.rows.empty() ? 0.0 : r.rows.front().t;
  for (const BoundRow& row : r.rows) {
    t.push_back((row.t - t0) / 60.0);
    fn.push_back(row.sigma_north_m);
    fe.push_back(row.sigma_east_m);
    sn.push_back(row.smoothed_sigma_north_m);
    se.push_back(row.smoothed_sigma_east_m);
  }
  Plot plot(width, height, title, "time (min)", "bound, 1 sigma (m)");
  const auto xr = span({t}, 0.0);
  const auto yr = span({fn, fe, sn, se});
  // A quarter of headroom: the legend sits in the top right corner, over the lines otherwise.
  plot.setRange(xr.first, std::max(xr.second, xr.first + 1e-3), 0.0,
                1.25 * std::max(yr.second, 1e-3));
  plot.line(t, sn, kSmoothN, 2);
  plot.line(t, se, kSmoothE, 2);
  plot.line(t, fn, kFilterN, 2);
  plot.line(t, fe, kFilterE, 2);
  plot.legend({{"filter, north", kFilterN},
               {"filter, east", kFilterE},
               {"smoother, north", kSmoothN},
               {"smoother, east", kSmoothE}});
  return plot;
}

bool save(const cv::Mat& img, const std::string& path, std::string* error) {
  std::string why;
  if (!writePng(path, img, &why)) {
    *error = "cannot write " + path + (why.empty() ? "" : ": " + why);
    return false;
  }
  return true;
}

}  // namespace

bool boundFigure(const BoundResult& result, const std::string& title, const std::string& path,
                 std::string* error) {
  return save(sigmaPlot(result, title, 1100, 600).image(), path, error);
}

bool planFigure(const PlanTracks& tracks, const BoundInput& input, const BoundResult& result,
                const std::string& title, const std::string& path, std::string* error) {
  Plot map(800, 800, "planned tracks", "east (m)", "north (m)");
  const auto xr = span({tracks.vehicle_e, tracks.ship_e});
  const auto yr = span({tracks.vehicle_n, tracks.ship_n});
  map.setRange(xr.first, xr.second, yr.first, yr.second, true);
  map.line(tracks.ship_e, tracks.ship_n, kShip, 2);
  map.line(tracks.vehicle_e, tracks.vehicle_n, kVehicle, 2);
  std::vector<double> rn, re;
  for (const BoundRange& r : input.ranges) {
    rn.push_back(r.ship_north_m);
    re.push_back(r.ship_east_m);
  }
  map.markers(re, rn, kRange, 3);
  map.legend({{"vehicle", kVehicle}, {"ship", kShip}, {"ship at each launch", kRange}});
  const Plot sigma = sigmaPlot(result, title, 1000, 800);
  cv::Mat both;
  cv::hconcat(map.image(), sigma.image(), both);
  return save(both, path, error);
}

}  // namespace can_tools
