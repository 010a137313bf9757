// The HPVCL radius (calibration/horizon_radius.h) on synthetic band images with a known edge.
#include "calibration/horizon_radius.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "models/core/error.h"

namespace omnilrf::calibration {
namespace {

// A gray float image, dark (40) inside `radius` about `centre` and bright (200) outside, with a
// linear ramp one pixel wide centred on the radius (so the mid level lies exactly there).
cv::Mat BandImage(const Eigen::Vector2d& centre, double radius, cv::Size size = {800, 700}) {
  cv::Mat gray(size, CV_32F);
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      const double d = (Eigen::Vector2d(u, v) - centre).norm() - radius;
      gray.at<float>(v, u) = static_cast<float>(40.0 + 160.0 * std::clamp(d + 0.5, 0.0, 1.0));
    }
  }
  return gray;
}

TEST(MeasureBandEdgePx, FindsASubPixelEdgeInEveryDirection) {
  const Eigen::Vector2d centre(401.3, 348.7);
  const cv::Mat gray = BandImage(centre, 300.4);
  for (double degrees = 0.0; degrees < 360.0; degrees += 37.0) {
    const double r = MeasureBandEdgePx(gray, centre, degrees * std::numbers::pi / 180.0,
                                       {.expected_radius_px = 310.0, .window_px = 40.0});
    EXPECT_NEAR(r, 300.4, 0.1) << degrees << " deg";
  }
}

TEST(MeasureBandEdgePx, IsNaNWithoutContrastOrOutsideTheWindow) {
  const cv::Mat flat(400, 400, CV_32F, cv::Scalar(120.0));
  EXPECT_TRUE(std::isnan(MeasureBandEdgePx(flat, {200, 200}, 0.0, {.expected_radius_px = 100})));
  const cv::Mat gray = BandImage({400, 350}, 300.0);
  EXPECT_TRUE(std::isnan(
      MeasureBandEdgePx(gray, {400, 350}, 0.0, {.expected_radius_px = 200, .window_px = 20})));
}

TEST(MeasureHorizonRadius, MedianOverRaysAndTheThesisErrorPixel) {
  const Eigen::Vector2d centre(400.0, 350.0);
  cv::Mat bgr;
  cv::Mat gray8;
  BandImage(centre, 305.25).convertTo(gray8, CV_8U);
  cv::cvtColor(gray8, bgr, cv::COLOR_GRAY2BGR);
  const HorizonRadius h = MeasureHorizonRadius(bgr, centre, 360, {.expected_radius_px = 300.0});
  EXPECT_EQ(h.azimuths, 360);
  EXPECT_GT(h.radii_px.size(), 300u);  // the corners of the image cut some rays
  EXPECT_NEAR(h.radius_px, 305.25, 0.15);
  EXPECT_LT(h.max_abs_difference_px, 0.5);
  EXPECT_NEAR(h.error_percent, 100.0 * h.mean_abs_difference_px / h.radius_px, 1e-12);
}

TEST(MeasureHorizonRadius, RefusesAnImageWithoutEdgeAndBadOptions) {
  const cv::Mat flat(400, 400, CV_8UC3, cv::Scalar(90, 90, 90));
  EXPECT_THROW(MeasureHorizonRadius(flat, {200, 200}, 36, {.expected_radius_px = 100}),
               core::InvalidInput);
  EXPECT_THROW(MeasureHorizonRadius(flat, {200, 200}, 36, {.window_px = -1.0}),
               core::InvalidOptions);
}

}  // namespace
}  // namespace omnilrf::calibration
