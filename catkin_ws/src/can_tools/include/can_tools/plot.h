#pragma once

/// @file
/// A small OpenCV line-plot canvas: axes with round ticks, lines, markers, covariance ellipses,
/// a legend. Enough for the paper's figures without a plotting dependency.

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace can_tools {

class Plot {
 public:
  Plot(int width, int height, const std::string& title, const std::string& xlabel,
       const std::string& ylabel);
  /// Data range. @param equal_aspect one unit is the same length on both axes (maps).
  void setRange(double xmin, double xmax, double ymin, double ymax, bool equal_aspect = false);
  void line(const std::vector<double>& x, const std::vector<double>& y, const cv::Scalar& color,
            int thickness = 2);
  void markers(const std::vector<double>& x, const std::vector<double>& y, const cv::Scalar& color,
               int radius = 2);
  /// The n-sigma ellipse of a 2x2 covariance given in (x, y) plot coordinates.
  void ellipse(double cx, double cy, const Eigen::Matrix2d& cov_xy, double n_sigma,
               const cv::Scalar& color, int thickness = 1);
  void legend(const std::vector<std::pair<std::string, cv::Scalar>>& items);
  void text(const std::string& s, int line);
  bool save(const std::string& path) const;
  const cv::Mat& image() const { return img_; }

 private:
  cv::Point toPixel(double x, double y) const;
  void drawAxes();
  cv::Mat img_;
  std::string title_, xlabel_, ylabel_;
  int left_ = 90, right_ = 30, top_ = 50, bottom_ = 60;
  double xmin_ = 0, xmax_ = 1, ymin_ = 0, ymax_ = 1;
};

/// Lower and upper ends of a set of series, padded by a fraction of the span.
std::pair<double, double> span(const std::vector<std::vector<double>>& series, double pad = 0.05);

}  // namespace can_tools
