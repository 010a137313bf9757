// The camera part of `calibrate rig` on inputs that must fail clearly: corners to refine whose
// view has no image.
#include "experiments/pipelines/camera_calibration.h"

#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/core/persistence.hpp>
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

// OpenCV's omnidir corner files (objectPoints, imagePoints, imageSize): read back as written, and
// a file without its pixels or of another kind is one error naming the file.
TEST(ReadOmnidirCorners, ReadsTheViewsAndImageSizeAndNamesWhatIsMissing) {
  const auto dir = omnilrf::testing::ScratchDir("omnidir_corners");
  const std::string good = (dir / "corners.yml").string();
  std::vector<cv::Mat> object, image;
  for (int k = 0; k < 2; ++k) {
    cv::Mat o(4, 1, CV_64FC3), i(4, 1, CV_32FC2);
    for (int r = 0; r < 4; ++r) {
      o.at<cv::Vec3d>(r) = cv::Vec3d(0.2 * r, 0.1 * k, 0.0);
      i.at<cv::Vec2f>(r) =
          cv::Vec2f(100.0f + static_cast<float>(r), 200.0f + static_cast<float>(k));
    }
    object.push_back(o);
    image.push_back(i);
  }
  {
    cv::FileStorage out(good, cv::FileStorage::WRITE);
    out << "objectPoints" << object << "imagePoints" << image << "imageSize"
        << std::vector<int>{1280, 960};
  }
  cv::Size size;
  const auto views = pipelines::ReadOmnidirCorners(good, &size);
  EXPECT_EQ(size, cv::Size(1280, 960));
  ASSERT_EQ(views.size(), 2u);
  EXPECT_EQ(views[1].name, "view1");
  ASSERT_EQ(views[1].object.size(), 4u);
  EXPECT_FLOAT_EQ(views[1].object[3].x, 0.6f);
  EXPECT_FLOAT_EQ(views[1].object[3].y, 0.1f);
  EXPECT_FLOAT_EQ(views[1].image_px[2].x, 102.0f);
  EXPECT_FLOAT_EQ(views[1].image_px[2].y, 201.0f);

  const std::string no_pixels = (dir / "no_pixels.yml").string();
  {
    cv::FileStorage out(no_pixels, cv::FileStorage::WRITE);
    out << "objectPoints" << object << "imageSize" << std::vector<int>{1280, 960};
  }
  try {
    pipelines::ReadOmnidirCorners(no_pixels, &size);
    ADD_FAILURE() << "no error";
  } catch (const core::DataError& e) {
    EXPECT_NE(std::string(e.what()).find("no_pixels.yml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("imagePoints"), std::string::npos) << e.what();
  }
  const std::string text = (dir / "text.yml").string();
  std::ofstream(text) << "not a storage file\n";
  EXPECT_THROW(pipelines::ReadOmnidirCorners(text, &size), core::DataError);
  EXPECT_THROW(pipelines::ReadOmnidirCorners((dir / "absent.yml").string(), &size),
               core::DataError);
}

}  // namespace
}  // namespace omnilrf
