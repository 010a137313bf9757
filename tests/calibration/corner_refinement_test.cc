// The saddle-point corner refinement on rendered checkerboards whose corners are known exactly:
// seeds moved by most of a pixel come back to the truth, a corner the fit may not move keeps its
// seed, and the options' and inputs' errors.
#include "calibration/corner_refinement.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "models/camera/pinhole_camera.h"
#include "models/core/error.h"
#include "models/core/rng.h"

namespace omnilrf::calibration {
namespace {

struct RenderedBoard {
  cv::Mat image;
  std::vector<cv::Point2f> truth;
};

// A 9x6 board seen obliquely (its squares 25–45 px), the true corners projected.
RenderedBoard Board() {
  const camera::PinholeCamera camera{
      .fx_px = 700.0, .fy_px = 700.0, .cx_px = 320.0, .cy_px = 240.0};
  const camera::CheckerboardSpec board{.inner_columns = 9, .inner_rows = 6, .square_size = 0.03};
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()))
                                .toRotationMatrix();
  const Eigen::Vector3d t = Eigen::Vector3d(0, 0, 0.6) + r * Eigen::Vector3d(-0.12, -0.075, 0);
  RenderedBoard out{.image = camera::RenderCheckerboard(camera, board, r, t, 5)};
  for (int i = 0; i < board.inner_rows; ++i) {
    for (int j = 0; j < board.inner_columns; ++j) {
      const auto pixel = camera.Project(r * Eigen::Vector3d(0.03 * j, 0.03 * i, 0.0) + t);
      out.truth.emplace_back(static_cast<float>(pixel->x()), static_cast<float>(pixel->y()));
    }
  }
  return out;
}

std::vector<cv::Point2f> Perturbed(const std::vector<cv::Point2f>& truth, double px) {
  core::Rng rng(3);
  std::vector<cv::Point2f> seeds;
  for (const cv::Point2f& p : truth) {
    const double angle = rng.Uniform(0.0, 6.283185307179586);
    seeds.emplace_back(static_cast<float>(p.x + px * std::cos(angle)),
                       static_cast<float>(p.y + px * std::sin(angle)));
  }
  return seeds;
}

double MeanError(const std::vector<cv::Point2f>& a, const std::vector<cv::Point2f>& b) {
  double sum = 0.0;
  for (size_t i = 0; i < a.size(); ++i) sum += cv::norm(a[i] - b[i]);
  return sum / static_cast<double>(a.size());
}

TEST(RefineCorners, BringsSeedsMovedByMostOfAPixelBackToTheRenderedCorners) {
  const RenderedBoard board = Board();
  const std::vector<cv::Point2f> seeds = Perturbed(board.truth, 0.8);
  const RefinedCorners refined = RefineCorners(board.image, seeds);
  ASSERT_EQ(refined.corners.size(), seeds.size());
  EXPECT_EQ(refined.kept_seeds, 0);
  EXPECT_LT(MeanError(refined.corners, board.truth), 0.1);
  EXPECT_NEAR(refined.mean_shift_px, 0.8, 0.15);
  // The same input, the same corners.
  EXPECT_EQ(RefineCorners(board.image, seeds).corners, refined.corners);
}

TEST(RefineCorners, KeepsTheSeedOfACornerMovedFartherThanAllowed) {
  const RenderedBoard board = Board();
  const std::vector<cv::Point2f> seeds = Perturbed(board.truth, 0.8);
  const RefinedCorners refined = RefineCorners(board.image, seeds, {.max_shift_px = 0.3});
  EXPECT_EQ(refined.kept_seeds, static_cast<int>(seeds.size()));
  EXPECT_EQ(refined.corners, seeds);
  EXPECT_EQ(refined.mean_shift_px, 0.0);
}

TEST(RefineCorners, KeepsTheSeedWhereTheImageShowsNoSaddle) {
  const cv::Mat flat(100, 100, CV_8UC1, cv::Scalar(128));
  const std::vector<cv::Point2f> seeds = {{40.f, 40.f}, {60.f, 60.f}};
  const RefinedCorners refined = RefineCorners(flat, seeds);
  EXPECT_EQ(refined.kept_seeds, 2);
  EXPECT_EQ(refined.corners, seeds);
}

TEST(RefineCorners, RejectsBrokenOptionsAndAnEmptyImage) {
  const RenderedBoard board = Board();
  EXPECT_THROW(RefineCorners(board.image, board.truth, {.blur_sigma_px = 0.0}),
               core::InvalidOptions);
  EXPECT_THROW(
      RefineCorners(board.image, board.truth, {.half_window_px = 2, .min_half_window_px = 3}),
      core::InvalidOptions);
  EXPECT_THROW(RefineCorners(cv::Mat(), board.truth), core::InvalidInput);
  // One seed has no neighbour to bound its window: returned as it is.
  const std::vector<cv::Point2f> one = {board.truth[0] + cv::Point2f(0.5f, 0.f)};
  EXPECT_EQ(RefineCorners(board.image, one).corners, one);
}

}  // namespace
}  // namespace omnilrf::calibration
