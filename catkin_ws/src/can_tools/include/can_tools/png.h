#pragma once

/// @file
/// A PNG writer for the figures. OpenCV's imgcodecs would do it, but linking it pulls GDAL and
/// some 120 libraries into every tool that draws a figure, which cost evaluate 0.1-0.15 s of
/// start-up per run (measured), more than a whole dive's filtering with one filter needs.

#include <string>

#include <opencv2/core.hpp>

namespace can_tools {

/// Writes an 8-bit BGR (CV_8UC3) or grey (CV_8UC1) image as a PNG file (zlib-compressed,
/// no filter). @return false with *error set when the image type is unsupported or the file
/// cannot be written.
bool writePng(const std::string& path, const cv::Mat& image, std::string* error = nullptr);

}  // namespace can_tools
