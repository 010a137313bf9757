#include "calibration/circle_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "calibration/rim_detector.h"
#include "models/core/angles.h"
#include "models/core/error.h"
#include "models/core/rng.h"

namespace omnilrf::calibration {
namespace {

using Eigen::Vector2d;

std::vector<Vector2d> Arc(const Vector2d& centre, double radius, double from_degrees,
                          double to_degrees, int n, double noise_px, std::uint64_t seed) {
  core::Rng rng(core::DeriveSeed(seed, "arc"));
  std::vector<Vector2d> points;
  for (int i = 0; i < n; ++i) {
    const double t =
        core::DegreesToRadians(from_degrees + (to_degrees - from_degrees) * i / (n - 1));
    points.push_back(centre + radius * Vector2d(std::cos(t), std::sin(t)) +
                     noise_px * Vector2d(rng.Normal(), rng.Normal()));
  }
  return points;
}

constexpr CircleFitMethod kAll[] = {CircleFitMethod::kKasa, CircleFitMethod::kPratt,
                                    CircleFitMethod::kTaubin, CircleFitMethod::kHyper,
                                    CircleFitMethod::kGeometric};

TEST(FitCircle, EveryMethodIsExactOnNoiseFreePoints) {
  const auto points = Arc({516.8, 384.1}, 452.0, -60.0, 60.0, 50, 0.0, 1);
  for (const auto method : kAll) {
    const auto fit = FitCircle(points, {.method = method});
    EXPECT_NEAR(fit.circle.centre_px.x(), 516.8, 1e-6) << ToString(method);
    EXPECT_NEAR(fit.circle.centre_px.y(), 384.1, 1e-6) << ToString(method);
    EXPECT_NEAR(fit.circle.radius_px, 452.0, 1e-6) << ToString(method);
    EXPECT_LT(fit.residual_rms_px, 1e-6) << ToString(method);
  }
}

TEST(FitCircle, GeometricFitIsUnbiasedOnAShortNoisyArcWhereKasaIsNot) {
  // Kåsa is known to shrink the radius on short arcs (Chernov 2010, §5.3); Gander's fit is not.
  double kasa_bias = 0.0, geometric_bias = 0.0;
  constexpr int kTrials = 50;
  for (int trial = 0; trial < kTrials; ++trial) {
    const auto points = Arc({0.0, 0.0}, 100.0, 0.0, 60.0, 60, 1.0, 100 + trial);
    kasa_bias += FitCircle(points, {.method = CircleFitMethod::kKasa}).circle.radius_px - 100.0;
    geometric_bias += FitCircle(points).circle.radius_px - 100.0;
  }
  EXPECT_LT(kasa_bias / kTrials, -2.0);
  EXPECT_LT(std::abs(geometric_bias / kTrials), 1.0);
}

TEST(FitCircle, ReportedCentreUncertaintyMatchesTheScatterOverTrials) {
  constexpr int kTrials = 200;
  double sum_x = 0.0, sum_sq_x = 0.0, reported = 0.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const auto fit = FitCircle(Arc({10.0, 20.0}, 50.0, 0.0, 360.0, 100, 0.5, 1000 + trial));
    sum_x += fit.circle.centre_px.x();
    sum_sq_x += fit.circle.centre_px.x() * fit.circle.centre_px.x();
    reported += fit.centre_stddev_px.x() / kTrials;
  }
  const double mean = sum_x / kTrials;
  const double empirical = std::sqrt(sum_sq_x / kTrials - mean * mean);
  EXPECT_NEAR(reported / empirical, 1.0, 0.25);
}

TEST(FitCircle, RejectsTooFewCollinearOrNonFinitePoints) {
  const std::vector<Vector2d> two = {{0, 0}, {1, 1}};
  EXPECT_THROW(FitCircle(two), core::InvalidInput);
  std::vector<Vector2d> line;
  for (int i = 0; i < 10; ++i) line.push_back({i * 1.0, 2.0 * i});
  for (const auto method : kAll)
    EXPECT_THROW(FitCircle(line, {.method = method}), core::InvalidInput);
  std::vector<Vector2d> bad = {{0, 0}, {1, 0}, {0, std::nan("")}};
  EXPECT_THROW(FitCircle(bad), core::InvalidInput);
  EXPECT_THROW(FitCircle(two, {.max_iterations = 0}), core::InvalidOptions);
  EXPECT_THROW(CircleFitMethodFromString("ellipse"), core::InvalidOptions);
  EXPECT_EQ(CircleFitMethodFromString("hyper"), CircleFitMethod::kHyper);
}

TEST(FitCircleRobust, IgnoresFortyPercentOutliersAndIsDeterministic) {
  auto points = Arc({300.0, 200.0}, 150.0, 0.0, 300.0, 300, 0.3, 7);
  core::Rng rng(core::DeriveSeed(7, "outliers"));
  for (int i = 0; i < 200; ++i) points.push_back({rng.Uniform(0, 600), rng.Uniform(0, 400)});
  const auto a = FitCircleRobust(points);
  const auto b = FitCircleRobust(points);
  EXPECT_NEAR(a.fit.circle.centre_px.x(), 300.0, 0.1);
  EXPECT_NEAR(a.fit.circle.centre_px.y(), 200.0, 0.1);
  EXPECT_NEAR(a.fit.circle.radius_px, 150.0, 0.1);
  EXPECT_GE(a.inliers.size(), 280u);
  EXPECT_EQ(a.inliers, b.inliers);
  EXPECT_EQ(a.fit.circle.centre_px, b.fit.circle.centre_px);
}

// A 1024×768 catadioptric-like frame: a bright disc (the mirror) whose rim leaves the frame at the
// top and bottom, textured inside, on a dark housing, with sensor noise.
cv::Mat SyntheticRimImage(const Vector2d& centre, double radius, std::uint64_t seed) {
  core::Rng rng(core::DeriveSeed(seed, "rim-image"));
  cv::Mat image(768, 1024, CV_8U);
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      const Vector2d p(u, v);
      const double d = (p - centre).norm();
      const double coverage = std::clamp(0.5 - (d - radius), 0.0, 1.0);
      const double inside = 150.0 + 40.0 * std::sin(0.05 * u) * std::cos(0.03 * v);
      const double value = 15.0 + coverage * (inside - 15.0) + rng.Normal(0.0, 2.0);
      image.at<std::uint8_t>(v, u) = cv::saturate_cast<std::uint8_t>(std::lround(value));
    }
  }
  cv::Mat blurred;
  cv::GaussianBlur(image, blurred, cv::Size(0, 0), 0.8);
  return blurred;
}

TEST(DetectRim, RecoversTheCentreOfASimulatedMirrorRimWithinATenthOfAPixel) {
  const Vector2d truth(523.37, 391.62);
  const auto detection = DetectRim(SyntheticRimImage(truth, 452.0, 3));
  EXPECT_LT((detection.fit.circle.centre_px - truth).norm(), 0.1);
  EXPECT_NEAR(detection.fit.circle.radius_px, 452.0, 0.5);
  EXPECT_GT(detection.rays_with_rim, 300);
}

TEST(DetectRim, AllBlackImageIsAClearError) {
  const cv::Mat black = cv::Mat::zeros(768, 1024, CV_8UC3);
  EXPECT_THROW(DetectRim(black), core::Error);
  EXPECT_THROW(DetectRim(cv::Mat()), core::InvalidInput);
  EXPECT_THROW(DetectRim(black, {.rays = 4}), core::InvalidOptions);
}

}  // namespace
}  // namespace omnilrf::calibration
