// The fitters on the shared real data (../shared/data/README.md): the outer-rim centre of the
// ten OCamCalib VMR images and of the Mei rig, and the intrinsics of the LCCT checkerboards
// beside the Bouguet toolbox's result. Skips when the data folder is absent.
#include <gtest/gtest.h>

#include "tests/support/test_support.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "calibration/intrinsics.h"
#include "calibration/rim_detector.h"
#include "models/camera/image_io.h"

namespace omnilrf::calibration {
namespace {

namespace fs = std::filesystem;

TEST(RealVmrImages, OuterRimCentreIsWithinHalfAPixelOfTheReferenceInEveryImage) {
  OMNILRF_SKIP_WITHOUT_REAL_DATA("omni/ocamcalib-vmr");
  const Eigen::Vector2d reference(516.8, 384.1);
  std::vector<Eigen::Vector2d> centres;
  for (int k = 0; k < 10; ++k) {
    const auto path = omnilrf::testing::RealDataDir() / "omni/ocamcalib-vmr" /
                      ("VMRImage" + std::to_string(k) + ".jpg");
    const RimDetection rim = DetectRim(camera::LoadColorImage(path.string()));
    EXPECT_LT((rim.fit.circle.centre_px - reference).norm(), 0.5) << path;
    EXPECT_NEAR(rim.fit.circle.radius_px, 452.0, 2.0) << path;
    centres.push_back(rim.fit.circle.centre_px);
  }
  Eigen::Vector2d mean = Eigen::Vector2d::Zero(), var = Eigen::Vector2d::Zero();
  for (const auto& c : centres) mean += c / 10.0;
  for (const auto& c : centres) var += (c - mean).cwiseAbs2() / 10.0;
  EXPECT_LE(var.cwiseSqrt().norm(), 0.3);
}

TEST(RealMeiImages, OuterRimCentreIsNearTheCalibratedPrincipalPoint) {
  OMNILRF_SKIP_WITHOUT_REAL_DATA("omni/mei-gsoc2015/omnidir_images");
  // The rim centre sits ~4 px below the unified-model principal point (629.9, 431.9) on this rig
  // (see real-omni-centre); the bound records that, it does not hide it.
  for (int k : {1, 2, 8, 15}) {
    const auto path = omnilrf::testing::RealDataDir() / "omni/mei-gsoc2015/omnidir_images" /
                      (std::to_string(k) + ".jpg");
    const RimDetection rim = DetectRim(camera::LoadColorImage(path.string()));
    EXPECT_LT((rim.fit.circle.centre_px - Eigen::Vector2d(630.0, 432.0)).norm(), 5.0) << path;
    EXPECT_NEAR(rim.fit.circle.centre_px.y(), 436.1, 1.0) << path;
  }
}

TEST(RealLcctCheckerboards, IntrinsicsAreInsideTheBouguetToolboxUncertainty) {
  OMNILRF_SKIP_WITHOUT_REAL_DATA("camera/lcct-checkerboards");
  IntrinsicsOptions options;
  options.board = {.columns = 7, .rows = 5};
  std::vector<std::vector<cv::Point2f>> corners;
  for (int k = 1; k <= 15; ++k) {
    const auto path = omnilrf::testing::RealDataDir() / "camera/lcct-checkerboards" /
                      ("img_target" + std::to_string(k) + ".jpg");
    auto found = DetectCheckerboard(camera::LoadColorImage(path.string()), options.board);
    ASSERT_TRUE(found.has_value()) << path;
    corners.push_back(*found);
  }
  const IntrinsicsResult r = CalibrateIntrinsics(corners, cv::Size(640, 480), options);
  EXPECT_NEAR(r.fx_px, 1588.85, 31.8);
  EXPECT_NEAR(r.fy_px, 1589.14, 29.3);
  EXPECT_NEAR(r.cx_px, 336.85, 49.3);
  EXPECT_NEAR(r.cy_px, 166.22, 40.0);
  EXPECT_LE(r.rms_px, 0.2);
}

}  // namespace
}  // namespace omnilrf::calibration
