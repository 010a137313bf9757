// The camera part of `calibrate rig` on inputs that must fail clearly: corners to refine whose
// view has no image.
#include "experiments/pipelines/camera_calibration.h"

#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "models/core/error.h"
#include "tests/support/test_support.h"

namespace omnilrf {
namespace {

TEST(CalibrateCameraFromImages, RefiningCornersOfAViewWithoutAnImageNamesTheView) {
  const auto dir = omnilrf::testing::ScratchDir("camera_calibration_refine_missing_image");
  cv::imwrite((dir / "a.png").string(), cv::Mat(48, 64, CV_8UC1, cv::Scalar(128)));
  const auto csv = dir / "corners.csv";
  {
    std::ofstream out(csv);
    out << "image,corner,u0_opencv,v0_opencv,X_mm,Y_mm,Z_mm\n";
    for (int k = 0; k < 6; ++k) {
      out << "b.png," << k << "," << 10 + 5 * k << "," << 20 + 3 * k << "," << 30 * (k % 3) << ","
          << 30 * (k / 3) << ",0\n";
    }
  }
  pipelines::CameraCalibrationInput input{.images_dir = dir.string(),
                                          .board_columns = 3,
                                          .board_rows = 2,
                                          .corners_csv = csv.string(),
                                          .refine_corners = true};
  try {
    pipelines::CalibrateCameraFromImages(input);
    FAIL() << "no error for a view without an image";
  } catch (const core::DataError& e) {
    EXPECT_EQ(e.file(), csv.string());
    EXPECT_NE(std::string(e.what()).find("'b.png' has no image"), std::string::npos) << e.what();
  }
  input.refinement.half_window_px = 0;
  EXPECT_THROW(pipelines::CalibrateCameraFromImages(input), core::InvalidOptions);
}

}  // namespace
}  // namespace omnilrf
