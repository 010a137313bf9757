#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "models/camera/image_io.h"
#include "models/camera/image_ops.h"
#include "models/camera/pinhole_camera.h"
#include "models/core/error.h"

namespace omnilrf::camera {
namespace {

TEST(EqualizeHistogram, SpreadsADarkImageOverTheFullRange) {
  cv::Mat dark(100, 256, CV_8U);
  for (int r = 0; r < dark.rows; ++r) {
    for (int c = 0; c < dark.cols; ++c)
      dark.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>(c / 8);
  }
  const cv::Mat eq = EqualizeHistogram(dark);
  double lo = 0, hi = 0;
  cv::minMaxLoc(eq, &lo, &hi);
  EXPECT_EQ(hi, 255.0);
  EXPECT_LT(lo, 10.0);
  const std::vector<double> t = EqualizationTransfer(dark);  // Eq. 4.3: a CDF
  EXPECT_DOUBLE_EQ(t.back(), 1.0);
  for (size_t k = 1; k < t.size(); ++k) EXPECT_GE(t[k], t[k - 1]);
  EXPECT_THROW(EqualizeHistogram(cv::Mat()), core::InvalidInput);
}

TEST(UnwrapPanorama, MapsARadialLineToOneColumnAtItsAzimuth) {
  cv::Mat omni(768, 1024, CV_8U, cv::Scalar(0));
  const Eigen::Vector2d c(530.0, 394.0);
  const double azimuth = 90.0;  // straight down in the image
  cv::line(omni, cv::Point(530, 394 + 70), cv::Point(530, 394 + 370), cv::Scalar(255), 3);
  const PanoramaOptions options{.centre_px = c};
  const cv::Mat pano = UnwrapPanorama(omni, options);
  ASSERT_EQ(pano.cols, 721);
  ASSERT_EQ(pano.rows, 350);
  const int column = static_cast<int>(std::lround(azimuth * (options.width_px - 1) / 360.0));
  EXPECT_GT(pano.at<std::uint8_t>(200, column), 200);
  EXPECT_EQ(pano.at<std::uint8_t>(200, column + 20), 0);
  EXPECT_DOUBLE_EQ(PanoramaColumnAzimuthDegrees(180.0, options), 90.0);
  EXPECT_DOUBLE_EQ(PanoramaRowRadiusPx(0.0, options), options.max_radius_px);
}

TEST(DetectVerticalLines, FindsAStepEdgeAtItsColumn) {
  cv::Mat pano(350, 721, CV_8U, cv::Scalar(60));
  pano(cv::Rect(300, 0, 421, 350)).setTo(cv::Scalar(180));
  const auto result = DetectVerticalLines(pano, PanoramaOptions{}, {.equalize = false});
  ASSERT_EQ(result.lines.size(), 1u);
  EXPECT_NEAR(result.lines[0].column_px, 299.5, 1.0);
  EXPECT_NEAR(result.lines[0].azimuth_degrees, 299.5 * 0.5, 0.5);
}

TEST(PinholeCamera, UnprojectInvertsProjectWithDistortion) {
  const PinholeCamera camera{.distortion = {-0.2, 0.05, 0.001, -0.002, 0.0}};
  for (double x = -0.4; x <= 0.4; x += 0.2) {
    for (double y = -0.3; y <= 0.3; y += 0.15) {
      const auto pixel = camera.Project({x, y, 1.0});
      ASSERT_TRUE(pixel.has_value());
      const Eigen::Vector2d back = camera.Unproject(*pixel);
      EXPECT_NEAR(back.x(), x, 1e-9);
      EXPECT_NEAR(back.y(), y, 1e-9);
    }
  }
  EXPECT_FALSE(camera.Project({0.0, 0.0, -1.0}).has_value());
}

TEST(LoadColorImage, MissingFileAndNonImageAreDataErrors) {
  EXPECT_THROW(LoadColorImage("/nonexistent/image.jpg"), core::DataError);
  EXPECT_THROW(LoadColorImage(OMNILRF_SOURCE_DIR "/CMakeLists.txt"), core::DataError);
}

}  // namespace
}  // namespace omnilrf::camera
