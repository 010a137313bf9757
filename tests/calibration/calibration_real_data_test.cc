// The fitters on the shared real data (../shared/data/README.md): the outer-rim centre of the
// ten OCamCalib VMR images and of the Mei rig, and the intrinsics of the LCCT checkerboards
// beside the Bouguet toolbox's result; `calibrate rig` on VMR. Skips when the data folder is
// absent.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/test_support.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "calibration/intrinsics.h"
#include "calibration/rig.h"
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

namespace omnilrf::calibration {
namespace {

// `omnilrf calibrate rig` on VMR's reference corners: every view used or its rejection named, the
// keys of --json, the models' RMS beside the data README's figures (cv::omnidir with its skew
// free 0.333 px, OCamCalib 0.355 px), and the rig file's "camera" readable.
TEST(RealVmrCalibrateRig, EveryModelFitsEveryViewAndTheBestBeatsScaramuzzaAndMatchesCvOmnidir) {
  OMNILRF_SKIP_WITHOUT_REAL_DATA("omni/ocamcalib-vmr");
  const auto dir = omnilrf::testing::ScratchDir("real_vmr_calibrate_rig");
  const auto vmr = omnilrf::testing::RealDataDir() / "omni/ocamcalib-vmr";
  const auto run = omnilrf::testing::RunOmnilrf(
      "calibrate rig --images '" + vmr.string() + "' --corners '" +
          (vmr / "VMRImage_corners.csv").string() + "' --board 6x7 --square-mm 30 --out '" +
          (dir / "rig.json").string() + "' --json '" + (dir / "camera.json").string() + "'",
      dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto camera = nlohmann::json::parse(omnilrf::testing::Slurp(dir / "camera.json"));
  for (const char* key : {"model", "rms_px", "views_used", "views_rejected", "principal_point_px",
                          "principal_point_sigma_px", "parameters", "parameter_sigma"}) {
    EXPECT_TRUE(camera.contains(key)) << key;
  }
  EXPECT_EQ(camera["views_used"].get<int>() + camera["views_rejected"].size(), 10u);
  EXPECT_EQ(camera["model"], "unified");
  EXPECT_LT(camera["rms_px"].get<double>(), 0.334);
  EXPECT_NEAR(camera["principal_point_px"][0].get<double>(), 515.6, 0.5);
  EXPECT_NEAR(camera["principal_point_px"][1].get<double>(), 385.3, 0.5);
  EXPECT_LT(camera["principal_point_sigma_px"][0].get<double>(), 1.0);
  const Rig rig = ParseRig("rig.json", omnilrf::testing::Slurp(dir / "rig.json"));
  ASSERT_TRUE(rig.camera && rig.centre);
  EXPECT_EQ(rig.camera->parameters.size(), 10u);
  EXPECT_THAT(run.out, ::testing::HasSubstr("scaramuzza: RMS 0.35"));
}

}  // namespace
}  // namespace omnilrf::calibration
