#include "calibration/intrinsics.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "models/camera/pinhole_camera.h"

namespace omnilrf::calibration {
namespace {

Eigen::Matrix3d Rotation(double rx, double ry, double rz) {
  return (Eigen::AngleAxisd(rz, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(ry, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rx, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

TEST(CalibrateIntrinsics, RecoversARenderedCameraWithinHalfAPercent) {
  camera::PinholeCamera truth{.fx_px = 700.0,
                              .fy_px = 705.0,
                              .cx_px = 322.0,
                              .cy_px = 236.0,
                              .distortion = {-0.12, 0.05, 0.0, 0.0, 0.0}};
  const camera::CheckerboardSpec board{.inner_columns = 9, .inner_rows = 6, .square_size = 0.03};
  const Eigen::Vector3d centre_offset(-0.12, -0.075, 0.0);
  const double poses[][4] = {{0.3, -0.2, 0.05, 0.55}, {-0.25, 0.3, -0.1, 0.6},
                             {0.1, 0.45, 0.2, 0.65},  {-0.4, -0.1, 0.0, 0.6},
                             {0.2, 0.1, -0.3, 0.5},   {0.0, -0.4, 0.1, 0.7}};
  CheckerboardOptions detect{.columns = 9, .rows = 6, .square_size_mm = 30.0};
  std::vector<std::vector<cv::Point2f>> corners;
  for (const auto& p : poses) {
    const Eigen::Matrix3d r = Rotation(p[0], p[1], p[2]);
    const Eigen::Vector3d t = Eigen::Vector3d(0, 0, p[3]) + r * centre_offset;
    const cv::Mat view = camera::RenderCheckerboard(truth, board, r, t, 3);
    auto found = DetectCheckerboard(view, detect);
    ASSERT_TRUE(found.has_value());
    corners.push_back(*found);
  }
  const IntrinsicsResult r = CalibrateIntrinsics(corners, cv::Size(640, 480), {.board = detect});
  EXPECT_NEAR(r.fx_px, truth.fx_px, 0.005 * truth.fx_px);
  EXPECT_NEAR(r.fy_px, truth.fy_px, 0.005 * truth.fy_px);
  EXPECT_NEAR(r.cx_px, truth.cx_px, 0.005 * truth.cx_px);
  EXPECT_NEAR(r.cy_px, truth.cy_px, 0.005 * truth.cy_px);
  EXPECT_NEAR(r.distortion[0], -0.12, 0.02);
  EXPECT_LT(r.rms_px, 0.2);
}

TEST(DetectCheckerboard, ReturnsNothingForABlankImage) {
  EXPECT_FALSE(DetectCheckerboard(cv::Mat(480, 640, CV_8U, cv::Scalar(128)), {}).has_value());
}

}  // namespace
}  // namespace omnilrf::calibration
