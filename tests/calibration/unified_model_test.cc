// The unified-model cross-check (cv::omnidir) against synthetic views of known truth, and the
// corner-table reader's errors.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/ccalib/omnidir.hpp>

#include "calibration/unified_model.h"
#include "experiments/io/corners_csv.h"
#include "experiments/io/line_reader.h"
#include "models/core/error.h"

namespace omnilrf {
namespace {

using ::testing::HasSubstr;

TEST(UnifiedModel, RecoversTheTruthOfSyntheticViews) {
  const cv::Matx33d K(285.0, 0.0, 516.0, 0.0, 284.0, 386.0, 0.0, 0.0, 1.0);
  const double xi = 1.1;
  const cv::Vec4d D(-0.05, 0.01, 0.0005, -0.0003);
  std::vector<calibration::UnifiedView> views;
  for (int k = 0; k < 8; ++k) {
    std::vector<cv::Point3d> board;
    for (int j = 0; j < 6; ++j) {
      for (int i = 0; i < 8; ++i) board.emplace_back(30.0 * i, 30.0 * j, 0.0);
    }
    // Boards around the mirror, 0.4–0.6 m away, tilted.
    const double azimuth = 0.8 * k;
    const cv::Vec3d rvec(0.3 * std::sin(k), 0.4 + 0.1 * k, 0.2 * std::cos(k));
    const cv::Vec3d tvec(350.0 * std::cos(azimuth), 350.0 * std::sin(azimuth), 250.0 + 20.0 * k);
    std::vector<cv::Point2d> projected;
    cv::omnidir::projectPoints(board, projected, rvec, tvec, K, xi, D);
    calibration::UnifiedView v{.name = "view" + std::to_string(k)};
    for (size_t p = 0; p < board.size(); ++p) {
      v.object.emplace_back(static_cast<float>(board[p].x), static_cast<float>(board[p].y), 0.0f);
      v.image_px.emplace_back(static_cast<float>(projected[p].x),
                              static_cast<float>(projected[p].y));
    }
    views.push_back(v);
  }
  const auto r = calibration::CalibrateUnifiedModel(views, {1024, 768});
  EXPECT_EQ(r.given_views, 8);
  ASSERT_GE(r.used_views.size(), 3u);
  EXPECT_LT(r.rms_px, 0.05);
  EXPECT_NEAR(r.cx_px, 516.0, 0.5);
  EXPECT_NEAR(r.cy_px, 386.0, 0.5);
  EXPECT_NEAR(r.fx_px / r.fy_px, 285.0 / 284.0, 0.005);

  std::vector<calibration::UnifiedView> bad = views;
  bad[2].image_px.pop_back();
  EXPECT_THROW(calibration::CalibrateUnifiedModel(bad, {1024, 768}), core::InvalidInput);
  EXPECT_THROW(calibration::CalibrateUnifiedModel({views[0]}, {1024, 768}), core::DataError);
}

std::string CornersError(const std::string& text) {
  experiments::io::LineReader reader("corners.csv", text);
  try {
    experiments::io::ReadCornersCsv(reader);
  } catch (const core::DataError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(CornersCsv, GroupsByImageAndNamesLineAndProblem) {
  experiments::io::LineReader reader("corners.csv",
                                     "image,corner,u0_opencv,v0_opencv,X_sq,Y_sq,Z\n"
                                     "1.jpg,0,10.5,20.5,0,0,0\n2.jpg,0,1,2,0,0,0\n"
                                     "1.jpg,1,11.5,21.5,1,0,0\n");
  const auto views = experiments::io::ReadCornersCsv(reader);
  ASSERT_EQ(views.size(), 2u);
  EXPECT_EQ(views[0].image, "1.jpg");
  ASSERT_EQ(views[0].u_px.size(), 2u);
  EXPECT_DOUBLE_EQ(views[0].v_px[1], 21.5);
  EXPECT_DOUBLE_EQ(views[0].board_x[1], 1.0);
  EXPECT_THAT(CornersError("image,u0_opencv,X_mm,Y_mm,Z_mm\n"),
              HasSubstr("corners.csv:1: header has no 'v0_opencv' column"));
  EXPECT_THAT(CornersError("image,u0_opencv,v0_opencv,X_mm,Y_mm,Z_mm\na,1,x,0,0,0\n"),
              HasSubstr("corners.csv:2: v0_opencv = 'x' is not a finite number"));
  EXPECT_THAT(CornersError("image,u0_opencv,v0_opencv,X_mm,Y_mm,Z_mm\na,1,2,0,0\n"),
              HasSubstr("corners.csv:2: 5 fields, the header has 6"));
  EXPECT_THAT(CornersError("image,u0_opencv,v0_opencv,X_mm,Y_mm,Z_mm\n"),
              HasSubstr("no corner rows"));
  EXPECT_THAT(CornersError(""), HasSubstr("no header line"));
}

}  // namespace
}  // namespace omnilrf
