#include "models/people/appearance.h"

#include <gtest/gtest.h>

#include <cmath>

#include "models/core/error.h"
#include "models/core/rng.h"

namespace omnilrf::people {
namespace {

TEST(Lbp, ThesisFigure430GivesTheCode164) {
  // Fig. 4.30(a): I1 I2 I3 / I8 I0 I4 / I7 I6 I5.
  const std::array<std::uint8_t, 9> patch = {65, 71, 155, 127, 93, 51, 19, 162, 63};
  EXPECT_EQ(LbpCode(patch), 164);  // (10100100)₂: I3, I6, I8 brighter than I0
}

TEST(Lbp, EachNeighbourSetsItsOwnBitClockwiseFromTheTopLeft) {
  const int neighbour[8] = {0, 1, 2, 5, 8, 7, 6, 3};  // I1 … I8 as row-major indices
  for (int k = 0; k < 8; ++k) {
    std::array<std::uint8_t, 9> patch{};
    patch.fill(10);
    patch[4] = 100;
    patch[static_cast<size_t>(neighbour[k])] = 200;
    EXPECT_EQ(LbpCode(patch), 1 << k) << "I" << k + 1;
  }
  std::array<std::uint8_t, 9> flat{};
  flat.fill(7);
  EXPECT_EQ(LbpCode(flat), 255);  // ties set their bit (documented)
}

TEST(Lbp, ImageCodesMatchThePatchCodesAndLeaveTheBorderAtZero) {
  cv::Mat gray(6, 7, CV_8UC1);
  core::Rng rng(3);
  for (int r = 0; r < gray.rows; ++r)
    for (int c = 0; c < gray.cols; ++c) gray.at<std::uint8_t>(r, c) = rng.NextU64() & 0xFF;
  const cv::Mat codes = LbpImage(gray);
  for (int r = 0; r < gray.rows; ++r) {
    for (int c = 0; c < gray.cols; ++c) {
      if (r == 0 || c == 0 || r == gray.rows - 1 || c == gray.cols - 1) {
        EXPECT_EQ(codes.at<std::uint8_t>(r, c), 0);
        continue;
      }
      std::array<std::uint8_t, 9> patch{};
      for (int k = 0; k < 9; ++k) patch[k] = gray.at<std::uint8_t>(r - 1 + k / 3, c - 1 + k % 3);
      EXPECT_EQ(codes.at<std::uint8_t>(r, c), LbpCode(patch));
    }
  }
}

// Fig. 4.31's histograms: probability p / 256 on bins 0–127 and q / 256 on 128–255.
Histogram TwoLevel(double p, double q) {
  Histogram h{};
  for (int i = 0; i < 256; ++i) h[i] = (i < 128 ? p : q) / 256.0;
  return h;
}

TEST(Bhattacharyya, ThesisFigure431Examples) {
  EXPECT_NEAR(BhattacharyyaCoefficient(TwoLevel(0.8, 1.2), TwoLevel(0.8, 1.2)), 1.000, 5e-4);
  EXPECT_NEAR(BhattacharyyaCoefficient(TwoLevel(0.8, 1.2), TwoLevel(1.2, 0.8)), 0.9798, 5e-5);
  EXPECT_NEAR(BhattacharyyaCoefficient(TwoLevel(0.2, 1.8), TwoLevel(1.8, 0.2)), 0.600, 5e-4);
}

TEST(Bhattacharyya, IsScaleFreeZeroForDisjointAndZeroForEmpty) {
  Histogram a{}, b{};
  a[3] = 10;
  a[4] = 30;
  b[3] = 1;
  b[4] = 3;  // the same shape, a tenth of the pixels
  EXPECT_NEAR(BhattacharyyaCoefficient(a, b), 1.0, 1e-12);
  Histogram c{};
  c[200] = 5;
  EXPECT_EQ(BhattacharyyaCoefficient(a, c), 0.0);
  EXPECT_EQ(BhattacharyyaCoefficient(a, Histogram{}), 0.0);
}

TEST(YCbCr, Bt601StudioSwingEndsAndSkin) {
  const YCbCr white = ToYCbCr(255, 255, 255), black = ToYCbCr(0, 0, 0);
  EXPECT_NEAR(white.y, 235.0, 1e-9);  // with BT.601's 128.553 (the thesis prints 128.533)
  EXPECT_NEAR(white.cb, 128.0, 1e-9);
  EXPECT_NEAR(white.cr, 128.0, 1e-9);
  EXPECT_NEAR(black.y, 16.0, 1e-9);
  EXPECT_NEAR(ToYCbCr(0, 0, 255).cb, 240.0, 1e-9);
  EXPECT_NEAR(ToYCbCr(255, 0, 0).cr, 240.0, 1e-9);
  // A pale, pinkish skin tone falls inside the thesis' ranges; saturated blue and green do not.
  EXPECT_TRUE(IsSkin(ToYCbCr(200, 170, 160)));
  // Thesis discrepancy: a common light skin tone has Cb ≈ 106, below the thesis' R_Cb = [111,
  // 170]; Chai & Ngan's (1999) ranges Cb ∈ [77, 127], Cr ∈ [133, 173] accept it.
  EXPECT_NEAR(ToYCbCr(224, 172, 140).cb, 106.2, 0.1);
  EXPECT_FALSE(IsSkin(ToYCbCr(224, 172, 140)));
  EXPECT_TRUE(IsSkin(ToYCbCr(224, 172, 140),
                     SkinOptions{.cb_min = 77, .cb_max = 127, .cr_min = 133, .cr_max = 173}));
  EXPECT_FALSE(IsSkin(ToYCbCr(0, 0, 255)));
  EXPECT_FALSE(IsSkin(ToYCbCr(0, 200, 0)));
}

TEST(Appearance, RegionHistogramsCountTheRegionAndRespectTheMask) {
  cv::Mat image(20, 30, CV_8UC3, cv::Scalar(40, 80, 200));  // BGR: a red shirt
  image(cv::Rect(0, 0, 30, 5)).setTo(cv::Scalar(140, 172, 224));
  const Appearance shirt = DescribeRegion(image, cv::Rect(5, 8, 10, 10));
  double pixels = 0.0;
  for (double v : shirt.y) pixels += v;
  EXPECT_EQ(pixels, 100.0);
  double codes = 0.0;
  for (double v : shirt.lbp) codes += v;
  EXPECT_EQ(codes, 100.0);           // the ring around the region gives every pixel neighbours
  EXPECT_EQ(shirt.lbp[255], 100.0);  // a flat region
  // Partly off the image: clipped; only pixels with a full neighbourhood get an LBP code.
  const Appearance corner = DescribeRegion(image, cv::Rect(-5, -5, 10, 10));
  double corner_pixels = 0.0, corner_codes = 0.0;
  for (double v : corner.y) corner_pixels += v;
  for (double v : corner.lbp) corner_codes += v;
  EXPECT_EQ(corner_pixels, 25.0);
  EXPECT_EQ(corner_codes, 16.0);
  cv::Mat mask = cv::Mat::zeros(image.size(), CV_8UC1);
  mask(cv::Rect(5, 8, 2, 10)).setTo(255);
  const Appearance masked = DescribeRegion(image, cv::Rect(5, 8, 10, 10), mask);
  double masked_pixels = 0.0;
  for (double v : masked.cr) masked_pixels += v;
  EXPECT_EQ(masked_pixels, 20.0);
  EXPECT_THROW(DescribeRegion(cv::Mat(3, 3, CV_8UC1), cv::Rect(0, 0, 2, 2)), core::InvalidInput);
}

TEST(TargetDatabase, KeepsTheTargetThroughANewcomerAndGatesByPosition) {
  cv::Mat image(40, 60, CV_8UC3, cv::Scalar(128, 128, 128));
  image(cv::Rect(0, 0, 20, 40)).setTo(cv::Scalar(40, 80, 200));   // red shirt
  image(cv::Rect(20, 0, 20, 40)).setTo(cv::Scalar(200, 90, 30));  // blue shirt
  image(cv::Rect(40, 0, 20, 40)).setTo(cv::Scalar(45, 85, 195));  // almost the same red
  // Sensor noise (±12 levels): flat colours alone would give one-bin histograms.
  core::Rng rng(9);
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) {
      for (int k = 0; k < 3; ++k) {
        auto& v = image.at<cv::Vec3b>(r, c)[k];
        v = cv::saturate_cast<std::uint8_t>(v + static_cast<int>(rng.NextU64() % 25) - 12);
      }
    }
  }
  const Appearance red = DescribeRegion(image, cv::Rect(2, 2, 16, 36));
  const Appearance blue = DescribeRegion(image, cv::Rect(22, 2, 16, 36));
  const Appearance red2 = DescribeRegion(image, cv::Rect(42, 2, 16, 36));
  TargetDatabase db;
  db.Initialise({red, {1.0, 0.0}}, 0.0);
  const std::vector<TargetCandidate> frame = {{blue, {1.1, 0.0}}, {red2, {1.2, 0.1}}};
  EXPECT_EQ(db.Update(frame, 0.2), std::optional<size_t>(1));
  EXPECT_NEAR(db.target().position.x(), 1.2, 1e-12);
  // Same appearance but 3 m away a moment later: outside the gate.
  EXPECT_EQ(db.Update(std::vector<TargetCandidate>{{red, {4.2, 0.1}}}, 0.4), std::nullopt);
  // Long unseen: the gate no longer applies.
  EXPECT_EQ(db.Update(std::vector<TargetCandidate>{{red, {4.2, 0.1}}}, 5.0),
            std::optional<size_t>(0));
  EXPECT_THROW(TargetDatabase(TargetOptions{.gate_meters = 0.0}), core::InvalidOptions);
}

}  // namespace
}  // namespace omnilrf::people
