// The figures' PNG writer, read back by an independent decoder (OpenCV's imgcodecs, linked into
// this test only).
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "can_tools/png.h"

namespace {
std::string tmpPath(const std::string& name) {
  return std::string(::testing::TempDir()) + "/" + name;
}
}  // namespace

TEST(Png, ColourImageReadsBackPixelForPixel) {
  // Odd sizes and every channel different, so a swapped channel, row or stride shows.
  cv::Mat img(37, 53, CV_8UC3);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x)
      img.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(5 * x), static_cast<uchar>(7 * y),
                                          static_cast<uchar>((x * y) % 251));
  cv::line(img, {0, 0}, {52, 36}, {255, 0, 0}, 2, cv::LINE_AA);
  const std::string path = tmpPath("colour.png");
  std::string err;
  ASSERT_TRUE(can_tools::writePng(path, img, &err)) << err;
  const cv::Mat back = cv::imread(path, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.type(), CV_8UC3);
  ASSERT_EQ(back.size(), img.size());
  EXPECT_EQ(cv::norm(back, img, cv::NORM_INF), 0.0);
}

TEST(Png, GreyImageAndAViewIntoALargerOne) {
  cv::Mat big(40, 40, CV_8UC1);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x) big.at<uchar>(y, x) = static_cast<uchar>(x + 40 * (y % 6));
  const cv::Mat view = big(cv::Rect(3, 5, 17, 11));  // not continuous in memory
  const std::string path = tmpPath("grey.png");
  ASSERT_TRUE(can_tools::writePng(path, view));
  const cv::Mat back = cv::imread(path, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.type(), CV_8UC1);
  EXPECT_EQ(cv::norm(back, view, cv::NORM_INF), 0.0);
}

TEST(Png, RefusesWhatItCannotWrite) {
  std::string err;
  EXPECT_FALSE(can_tools::writePng(tmpPath("f.png"), cv::Mat(4, 4, CV_32FC1, 0.5f), &err));
  EXPECT_NE(err.find("8-bit"), std::string::npos) << err;
  EXPECT_FALSE(can_tools::writePng(tmpPath("e.png"), cv::Mat(), &err));
  EXPECT_FALSE(
      can_tools::writePng("/nonexistent_dir/x.png", cv::Mat(4, 4, CV_8UC3, cv::Scalar(1)), &err));
  EXPECT_NE(err.find("cannot write"), std::string::npos) << err;
}
