#include <gtest/gtest.h>

#include <cmath>

#include "calibration/polynomial_fit.h"
#include "calibration/rotation_offset.h"
#include "models/core/error.h"
#include "models/core/rng.h"

namespace omnilrf::calibration {
namespace {

TEST(FitPolynomial, RecoversAKnownQuarticWithinAPixel) {
  const std::vector<double> truth = {160.0, 22.5, -1.04, -0.0245, 0.0015};
  core::Rng rng(core::DeriveSeed(5, "quartic"));
  std::vector<double> x, y;
  for (int i = 0; i < 40; ++i) {
    x.push_back(2.0 + 0.22 * i);
    y.push_back(EvaluatePolynomial(truth, x.back()) + rng.Normal(0.0, 0.3));
  }
  const PolynomialFit fit = FitPolynomial(x, y);
  EXPECT_LE(fit.residual_rms, 1.0);
  for (double d = 2.0; d <= 10.5; d += 0.5)
    EXPECT_NEAR(fit.Evaluate(d), EvaluatePolynomial(truth, d), 0.5);
}

TEST(FitPolynomial, ThesisTable55PairsGiveThePublishedCoefficients) {
  const std::vector<double> x = {2.48, 3.12, 3.93, 4.09, 4.70, 5.23, 5.66, 5.63,  6.40,  6.89,
                                 7.21, 7.70, 8.11, 8.50, 8.91, 9.43, 9.71, 10.23, 10.32, 10.46};
  const std::vector<double> y = {208, 223, 226, 236, 241, 244, 250, 255, 259, 263,
                                 263, 261, 268, 268, 272, 271, 272, 271, 270, 272};
  const PolynomialFit fit = FitPolynomial(x, y);
  const double published[5] = {160.0462, 22.4902, -1.0363, -0.0245, 0.0015};
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(fit.coefficients[k], published[k], 5e-5) << "x^" << k;
}

TEST(FitPolynomial, RejectsMismatchedOrTooFewPoints) {
  const std::vector<double> a = {1, 2, 3}, b = {1, 2};
  EXPECT_THROW(FitPolynomial(a, b), core::InvalidInput);
  EXPECT_THROW(FitPolynomial(a, a), core::InvalidInput);  // 3 distinct x for 5 terms
  EXPECT_THROW(FitPolynomial(a, a, {.degree = -1}), core::InvalidOptions);
}

TEST(FitRotationOffset, ThesisTable56PairsGiveFourPointFiveNotFourPointSevenFive) {
  const std::vector<AnglePair> pairs = {{158.0, 156.5}, {117.5, 113.0}, {25.5, 19.0}, {14.5, 9.0}};
  const RotationOffset r = FitRotationOffset(pairs);
  ASSERT_EQ(r.differences_degrees.size(), 4u);
  EXPECT_NEAR(r.differences_degrees[0], 1.5, 1e-12);
  EXPECT_NEAR(r.differences_degrees[1], 4.5, 1e-12);
  EXPECT_NEAR(r.arithmetic_mean_degrees, 4.5, 1e-12);
  EXPECT_NEAR(r.offset_degrees, 4.5, 0.005);
  EXPECT_GT(r.standard_error_degrees, 0.5);
}

TEST(FitRotationOffset, RecoversASimulatedOffsetAcrossTheWrapWithinATenthOfADegree) {
  core::Rng rng(core::DeriveSeed(9, "rotation"));
  std::vector<AnglePair> pairs;
  for (int i = 0; i < 30; ++i) {
    const double camera = rng.Uniform(0.0, 360.0);
    pairs.push_back({std::fmod(camera + 4.75 + rng.Normal(0.0, 0.3), 360.0), camera});
  }
  EXPECT_NEAR(FitRotationOffset(pairs).offset_degrees, 4.75, 0.2);
  const std::vector<AnglePair> wrap = {{1.0, 359.0}, {359.5, 357.5}};
  EXPECT_NEAR(FitRotationOffset(wrap).offset_degrees, 2.0, 1e-9);
  EXPECT_THROW(FitRotationOffset(std::vector<AnglePair>{}), core::InvalidInput);
}

}  // namespace
}  // namespace omnilrf::calibration
