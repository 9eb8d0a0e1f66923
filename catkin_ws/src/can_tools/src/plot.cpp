#include "can_tools/plot.h"
#include "can_tools/png.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <Eigen/Eigenvalues>
#include <opencv2/imgproc.hpp>

namespace can_tools {
namespace {

double niceStep(double span, int target_ticks) {
  const double raw = span / std::max(1, target_ticks);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (raw <= m * mag) return m * mag;
  }
  return 10.0 * mag;
}

std::string fmt(double v, double step) {
  char buf[32];
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step)));
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

}  // namespace

Plot::Plot(int width, int height, const std::string& title, const std::string& xlabel,
           const std::string& ylabel)
    : img_(height, width, CV_8UC3, cv::Scalar(255, 255, 255)),
      title_(title),
      xlabel_(xlabel),
      ylabel_(ylabel) {}

void Plot::setRange(double xmin, double xmax, double ymin, double ymax, bool equal_aspect) {
  if (!(xmax > xmin)) xmax = xmin + 1.0;
  if (!(ymax > ymin)) ymax = ymin + 1.0;
  if (equal_aspect) {
    const double w = img_.cols - left_ - right_, h = img_.rows - top_ - bottom_;
    const double sx = (xmax - xmin) / w, sy = (ymax - ymin) / h;
    const double s = std::max(sx, sy);
    const double cx = 0.5 * (xmin + xmax), cy = 0.5 * (ymin + ymax);
    xmin = cx - 0.5 * s * w;
    xmax = cx + 0.5 * s * w;
    ymin = cy - 0.5 * s * h;
    ymax = cy + 0.5 * s * h;
  }
  xmin_ = xmin;
  xmax_ = xmax;
  ymin_ = ymin;
  ymax_ = ymax;
  drawAxes();
}

cv::Point Plot::toPixel(double x, double y) const {
  const double w = img_.cols - left_ - right_, h = img_.rows - top_ - bottom_;
  const double px = left_ + (x - xmin_) / (xmax_ - xmin_) * w;
  const double py = top_ + (1.0 - (y - ymin_) / (ymax_ - ymin_)) * h;
  return cv::Point(static_cast<int>(std::lround(px)), static_cast<int>(std::lround(py)));
}

void Plot::drawAxes() {
  const cv::Scalar grid(225, 225, 225), ink(40, 40, 40);
  const int x0 = left_, x1 = img_.cols - right_, y0 = top_, y1 = img_.rows - bottom_;
  const double xs = niceStep(xmax_ - xmin_, 8), ys = niceStep(ymax_ - ymin_, 6);
  for (double v = std::ceil(xmin_ / xs) * xs; v <= xmax_; v += xs) {
    const int px = toPixel(v, ymin_).x;
    cv::line(img_, {px, y0}, {px, y1}, grid, 1);
    const std::string s = fmt(v, xs);
    cv::putText(img_, s, {px - 4 * static_cast<int>(s.size()), y1 + 20}, cv::FONT_HERSHEY_SIMPLEX,
                0.45, ink, 1, cv::LINE_AA);
  }
  for (double v = std::ceil(ymin_ / ys) * ys; v <= ymax_; v += ys) {
    const int py = toPixel(xmin_, v).y;
    cv::line(img_, {x0, py}, {x1, py}, grid, 1);
    const std::string s = fmt(v, ys);
    cv::putText(img_, s, {x0 - 10 - 8 * static_cast<int>(s.size()), py + 5},
                cv::FONT_HERSHEY_SIMPLEX, 0.45, ink, 1, cv::LINE_AA);
  }
  cv::rectangle(img_, {x0, y0}, {x1, y1}, ink, 1);
  cv::putText(img_, title_, {x0, 32}, cv::FONT_HERSHEY_SIMPLEX, 0.7, ink, 2, cv::LINE_AA);
  cv::putText(img_, xlabel_, {(x0 + x1) / 2 - 4 * static_cast<int>(xlabel_.size()), y1 + 45},
              cv::FONT_HERSHEY_SIMPLEX, 0.55, ink, 1, cv::LINE_AA);
  // Vertical label: draw on a strip and rotate it.
  cv::Mat strip(24, std::max(10, static_cast<int>(ylabel_.size()) * 11), CV_8UC3,
                cv::Scalar(255, 255, 255));
  cv::putText(strip, ylabel_, {2, 17}, cv::FONT_HERSHEY_SIMPLEX, 0.55, ink, 1, cv::LINE_AA);
  cv::Mat rot;
  cv::rotate(strip, rot, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int ry = std::max(0, (y0 + y1) / 2 - rot.rows / 2);
  if (ry + rot.rows <= img_.rows && rot.cols + 4 <= img_.cols)
    rot.copyTo(img_(cv::Rect(4, ry, rot.cols, rot.rows)));
}

void Plot::line(const std::vector<double>& x, const std::vector<double>& y, const cv::Scalar& color,
                int thickness) {
  std::vector<cv::Point> pts;
  pts.reserve(x.size());
  for (size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (std::isfinite(x[i]) && std::isfinite(y[i])) pts.push_back(toPixel(x[i], y[i]));
  }
  if (pts.size() >= 2) cv::polylines(img_, pts, false, color, thickness, cv::LINE_AA);
}

void Plot::markers(const std::vector<double>& x, const std::vector<double>& y,
                   const cv::Scalar& color, int radius) {
  for (size_t i = 0; i < x.size() && i < y.size(); ++i) {
    if (std::isfinite(x[i]) && std::isfinite(y[i]))
      cv::circle(img_, toPixel(x[i], y[i]), radius, color, cv::FILLED, cv::LINE_AA);
  }
}

void Plot::ellipse(double cx, double cy, const Eigen::Matrix2d& cov, double n_sigma,
                   const cv::Scalar& color, int thickness) {
  if (!cov.allFinite()) return;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  const Eigen::Vector2d ev = es.eigenvalues().cwiseMax(0.0);
  const Eigen::Matrix2d vec = es.eigenvectors();
  std::vector<cv::Point> pts;
  for (int k = 0; k <= 48; ++k) {
    const double a = 2.0 * 3.14159265358979 * k / 48.0;
    const Eigen::Vector2d p = vec * Eigen::Vector2d(n_sigma * std::sqrt(ev(0)) * std::cos(a),
                                                    n_sigma * std::sqrt(ev(1)) * std::sin(a));
    pts.push_back(toPixel(cx + p(0), cy + p(1)));
  }
  cv::polylines(img_, pts, true, color, thickness, cv::LINE_AA);
}

void Plot::legend(const std::vector<std::pair<std::string, cv::Scalar>>& items) {
  int y = top_ + 18;
  const int x = img_.cols - right_ - 250;
  cv::rectangle(img_, {x - 8, top_ + 4},
                {img_.cols - right_ - 4, y + 20 * static_cast<int>(items.size()) - 10},
                cv::Scalar(255, 255, 255), cv::FILLED);
  for (const auto& it : items) {
    cv::line(img_, {x, y - 5}, {x + 26, y - 5}, it.second, 3, cv::LINE_AA);
    cv::putText(img_, it.first, {x + 34, y}, cv::FONT_HERSHEY_SIMPLEX, 0.48, cv::Scalar(30, 30, 30),
                1, cv::LINE_AA);
    y += 20;
  }
}

void Plot::text(const std::string& s, int line) {
  cv::putText(img_, s, {left_ + 10, top_ + 20 + 20 * line}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
              cv::Scalar(30, 30, 30), 1, cv::LINE_AA);
}

bool Plot::save(const std::string& path) const {
  return writePng(path, img_);
}

std::pair<double, double> span(const std::vector<std::vector<double>>& series, double pad) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& s : series) {
    for (double v : s) {
      if (!std::isfinite(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (!std::isfinite(lo)) return {0.0, 1.0};
  const double p = std::max(1e-9, (hi - lo) * pad);
  return {lo - p, hi + p};
}

}  // namespace can_tools
