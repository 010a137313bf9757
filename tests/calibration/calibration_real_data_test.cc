// The fitters on the shared real data (../shared/data/README.md): the outer-rim centre of the
// ten OCamCalib VMR images and of the Mei rig, and the intrinsics of the LCCT checkerboards
// beside the Bouguet toolbox's result; `calibrate rig` on VMR, on the reference corners and on
// those refined on the images. Skips when the data folder is absent.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/test_support.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "calibration/corner_refinement.h"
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

// `omnilrf calibrate rig --no-refine-corners` on VMR's reference corners as they are: every view
// used or its rejection named, the keys of --json, the models' RMS beside the data README's figures
// (cv::omnidir with its skew free 0.333 px, OCamCalib 0.355 px), and the rig file's "camera"
// readable. With every term kept (--term-significance 0: cv::omnidir's parameters and the skew),
// as cv::omnidir fits them; by default the radial terms are held at 0 (the corners do not need
// them) for a rise of the RMS the test calls insignificant.
TEST(RealVmrCalibrateRig, EveryModelFitsEveryViewAndTheBestBeatsScaramuzzaAndMatchesCvOmnidir) {
  OMNILRF_REQUIRE_PROGRAM();
  OMNILRF_SKIP_WITHOUT_REAL_DATA("omni/ocamcalib-vmr");
  const auto dir = omnilrf::testing::ScratchDir("real_vmr_calibrate_rig");
  const auto vmr = omnilrf::testing::RealDataDir() / "omni/ocamcalib-vmr";
  const auto run = omnilrf::testing::RunOmnilrf(
      "calibrate rig --images '" + vmr.string() + "' --corners '" +
          (vmr / "VMRImage_corners.csv").string() +
          "' --no-refine-corners --term-significance 0 --board 6x7 --square-mm 30 --out '" +
          (dir / "rig.json").string() + "' --json '" + (dir / "camera.json").string() + "'",
      dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto held =
      omnilrf::testing::RunOmnilrf("calibrate rig --images '" + vmr.string() + "' --corners '" +
                                       (vmr / "VMRImage_corners.csv").string() +
                                       "' --no-refine-corners --board 6x7 --square-mm 30 "
                                       "--lrf-below-viewpoint-m 0.9 --out '" +
                                       (dir / "rig-held.json").string() + "' --json '" +
                                       (dir / "camera-held.json").string() + "'",
                                   dir);
  ASSERT_EQ(held.exit_code, 0) << held.err;
  const auto camera_held = nlohmann::json::parse(omnilrf::testing::Slurp(dir / "camera-held.json"));
  ASSERT_EQ(camera_held["held_terms"].size(), 1u);
  EXPECT_EQ(camera_held["held_terms"][0]["group"], "radial distortion");
  EXPECT_LT(camera_held["held_terms"][0]["statistic"].get<double>(),
            camera_held["held_terms"][0]["threshold"].get<double>());
  EXPECT_LT(camera_held["rms_px"].get<double>(), 0.336);
  // The mirror's shape from xi, and the distance -> pixel quartic the camera implies.
  EXPECT_GT(camera_held["mirror_shape"]["a_over_b"].get<double>(), 0.0);
  const Rig held_rig = ParseRig("rig-held.json", omnilrf::testing::Slurp(dir / "rig-held.json"));
  ASSERT_TRUE(held_rig.distance_pixel.has_value());
  EXPECT_EQ(held_rig.distance_pixel->degree, 4);
  EXPECT_LT(held_rig.distance_pixel->max_abs_residual_px, 1.5);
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

namespace omnilrf::calibration {
namespace {

// The saddle-point refinement (corner_refinement.h) on VMR's reference corners: each image's
// corners move by tenths of a pixel, none is left at its seed.
TEST(RealVmrImages, RefinementMovesEveryReferenceCornerByTenthsOfAPixel) {
  OMNILRF_SKIP_WITHOUT_REAL_DATA("omni/ocamcalib-vmr");
  const auto vmr = omnilrf::testing::RealDataDir() / "omni/ocamcalib-vmr";
  std::vector<cv::Point2f> seeds;
  std::ifstream csv(vmr / "VMRImage_corners.csv");
  std::string line;
  std::getline(csv, line);  // header: view,image,corner,u_matlab1,v_matlab1,u0_opencv,v0_opencv,...
  while (std::getline(csv, line)) {
    std::vector<std::string> fields;
    std::stringstream row(line);
    for (std::string field; std::getline(row, field, ',');) fields.push_back(field);
    if (fields.size() > 6 && fields[1] == "VMRImage0.jpg") {
      seeds.emplace_back(std::stof(fields[5]), std::stof(fields[6]));
    }
  }
  ASSERT_EQ(seeds.size(), 42u);
  const RefinedCorners refined =
      RefineCorners(camera::LoadColorImage((vmr / "VMRImage0.jpg").string()), seeds);
  EXPECT_EQ(refined.kept_seeds, 0);
  EXPECT_GT(refined.mean_shift_px, 0.02);
  EXPECT_LT(refined.mean_shift_px, 0.5);
}

// `calibrate rig` on VMR (corners refined by default; --no-refine-corners takes the table's as they
// are): the corners refined on the images lower the RMS of the
// whole set below both references (cv::omnidir 0.333 px, OCamCalib 0.355 px on the reference
// corners) and of nearly every view, with every view used; the centre stays within its σ-scale
// of the reference-corner result.
TEST(RealVmrCalibrateRig, RefinedCornersLowerTheRmsOfTheSetAndOfItsViewsBelowTheReferences) {
  OMNILRF_REQUIRE_PROGRAM();
  OMNILRF_SKIP_WITHOUT_REAL_DATA("omni/ocamcalib-vmr");
  const auto dir = omnilrf::testing::ScratchDir("real_vmr_calibrate_rig_refined");
  const auto vmr = omnilrf::testing::RealDataDir() / "omni/ocamcalib-vmr";
  nlohmann::json cameras[2];
  for (const bool refine : {false, true}) {
    const auto json = dir / (refine ? "refined.json" : "reference.json");
    const auto run = omnilrf::testing::RunOmnilrf(
        "calibrate rig --images '" + vmr.string() + "' --corners '" +
            (vmr / "VMRImage_corners.csv").string() + "' --board 6x7 --model unified --out '" +
            (dir / "rig.json").string() + "' --json '" + json.string() + "'" +
            (refine ? "" : " --no-refine-corners"),
        dir);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    if (refine) {
      EXPECT_THAT(run.out, ::testing::HasSubstr("corners refined on the images"));
    }
    cameras[refine] = nlohmann::json::parse(omnilrf::testing::Slurp(json));
    EXPECT_EQ(cameras[refine]["corners"]["source"], "table");
    EXPECT_EQ(cameras[refine]["corners"]["refined_on_images"].get<bool>(), refine);
  }
  const nlohmann::json& reference = cameras[0];
  const nlohmann::json& refined = cameras[1];
  EXPECT_EQ(refined["views_used"].get<int>(), 10);
  EXPECT_LE(refined["rms_px"].get<double>(), 0.33);
  EXPECT_LT(refined["rms_px"].get<double>(), reference["rms_px"].get<double>() - 0.02);
  int lower = 0;
  for (size_t v = 0; v < 10; ++v) {
    ASSERT_EQ(refined["views"][v]["view"], reference["views"][v]["view"]);
    lower +=
        refined["views"][v]["rms_px"].get<double>() < reference["views"][v]["rms_px"].get<double>()
            ? 1
            : 0;
  }
  EXPECT_GE(lower, 8);
  for (size_t k = 0; k < 2; ++k) {
    EXPECT_NEAR(refined["principal_point_px"][k].get<double>(),
                reference["principal_point_px"][k].get<double>(), 1.0);
  }
}

// `calibrate check`: VMR's camera on VMR's own views gives back its RMS; on Mei's images (another
// camera, another size) it is one line and exit 2.
TEST(RealVmrCalibrateRig, CheckGivesTheCameraItsOwnRmsOnItsViewsAndRefusesAnotherImageSize) {
  OMNILRF_REQUIRE_PROGRAM();
  OMNILRF_SKIP_WITHOUT_REAL_DATA("omni/ocamcalib-vmr");
  const auto dir = omnilrf::testing::ScratchDir("real_vmr_calibrate_check");
  const auto vmr = omnilrf::testing::RealDataDir() / "omni/ocamcalib-vmr";
  const std::string corners = " --corners '" + (vmr / "VMRImage_corners.csv").string() + "'";
  const std::string rig = (dir / "rig.json").string();
  auto run = omnilrf::testing::RunOmnilrf("calibrate rig --images '" + vmr.string() + "'" +
                                              corners + " --board 6x7 --out '" + rig + "'",
                                          dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  run = omnilrf::testing::RunOmnilrf("calibrate check --rig '" + rig + "' --images '" +
                                         vmr.string() + "'" + corners + " --board 6x7 --json '" +
                                         (dir / "check.json").string() + "'",
                                     dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto check = nlohmann::json::parse(omnilrf::testing::Slurp(dir / "check.json"));
  EXPECT_EQ(check["views_used"].get<int>(), 10);
  EXPECT_NEAR(check["rms_px"].get<double>(), check["rig_rms_px"].get<double>(), 1e-3);
  const auto mei = omnilrf::testing::RealDataDir() / "omni/mei-gsoc2015/omnidir_images";
  if (!std::filesystem::exists(mei)) return;
  run = omnilrf::testing::RunOmnilrf(
      "calibrate check --rig '" + rig + "' --images '" + mei.string() + "' --board 9x6", dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, ::testing::HasSubstr("was calibrated on 1024x768 px"));
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1);
}

// `reproduce [--quick] --only real-omni-consistency` in `scratch`: the unified rows of the set
// `set` (each row's cells by column name), after checking that each row's fits agree — every
// parameter within 3 combined σ, the centres too — and that each camera, held fixed, reprojects
// the other views within `tolerance_px` of their own fit's RMS.
void ExpectConsistentUnifiedRows(bool quick, const std::string& scratch, const std::string& set,
                                 double tolerance_px) {
  const auto dir = omnilrf::testing::ScratchDir(scratch);
  const auto run = omnilrf::testing::RunOmnilrf(
      std::string("reproduce ") + (quick ? "--quick " : "") +
          "--only real-omni-consistency --data-dir '" + omnilrf::testing::RealDataDir().string() +
          "' --out '" + (dir / "out").string() + "'",
      dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto result =
      nlohmann::json::parse(omnilrf::testing::Slurp(dir / "out" / "real-omni-consistency.json"));
  const auto& columns = result["columns"];
  const auto column = [&](const std::string& name) {
    for (size_t c = 0; c < columns.size(); ++c) {
      if (columns[c] == name) return c;
    }
    ADD_FAILURE() << "no column " << name;
    return size_t{0};
  };
  bool seen = false;
  for (const auto& row : result["rows"]) {
    if (row[column("set")] != set || row[column("model")] != "unified") continue;
    seen = true;
    EXPECT_EQ(row[column("parameters within 3 combined sigma")], "10 of 10");
    EXPECT_LT(row[column("principal point difference / combined sigma")].get<double>(), 3.0);
    EXPECT_LT(row[column("A's camera on B's views RMS (px)")].get<double>(),
              row[column("RMS B (px)")].get<double>() + tolerance_px);
    EXPECT_LT(row[column("B's camera on A's views RMS (px)")].get<double>(),
              row[column("RMS A (px)")].get<double>() + tolerance_px);
  }
  EXPECT_TRUE(seen) << set;
}

// real-omni-consistency on VMR (--quick): the unified model fitted to either half of the views
// is the same camera, and each half's camera reprojects the other half's views within 0.1 px of
// that half's own fit.
TEST(RealVmrCalibrateRig, TheUnifiedCameraOfEitherHalfOfTheViewsIsTheSameCamera) {
  OMNILRF_REQUIRE_PROGRAM();
  OMNILRF_SKIP_WITHOUT_REAL_DATA("omni/ocamcalib-vmr");
  ExpectConsistentUnifiedRows(/*quick=*/true, "real_omni_consistency", "ocamcalib-vmr", 0.1);
}

// The camera of mei-gsoc2015's images against the same camera's corners in another public set
// (OpenCV's omnidir tutorial data, 15 views nobody here calibrated on; its corners reproject to
// about 0.8 px): the same camera, each reprojecting the other set's views within 0.1 px of that
// set's own fit.
TEST(RealMeiCalibrateRig, TheUnifiedCameraOfAnotherPublicSetOfTheSameCameraIsTheSameCamera) {
  OMNILRF_REQUIRE_PROGRAM();
  OMNILRF_SKIP_WITHOUT_REAL_DATA("omni/mei-gsoc2015");
  OMNILRF_SKIP_WITHOUT_REAL_DATA("omni/opencv-ccalib");
  ExpectConsistentUnifiedRows(/*quick=*/false, "real_omni_consistency_cross",
                              "mei-gsoc2015 vs opencv-ccalib", 0.1);
}

}  // namespace
}  // namespace omnilrf::calibration
