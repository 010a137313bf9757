#include "experiments/metrics/lrf_accuracy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "models/core/error.h"

namespace omnilrf::experiments::metrics {
namespace {

TEST(LrfAccuracy, RelativeErrorIsMeanAbsoluteDeviationOverMean) {
  const std::vector<double> samples = {1.9, 2.1, 2.0, 2.0};
  EXPECT_DOUBLE_EQ(Mean(samples), 2.0);
  // |−0.1| + 0.1 + 0 + 0 = 0.2; / 4 = 0.05; / 2.0 · 100 = 2.5 %.
  EXPECT_NEAR(RelativeErrorPercent(samples), 2.5, 1e-12);
}

TEST(LrfAccuracy, PrintedEquationWithoutAbsoluteValueWouldBeZero) {
  const std::vector<double> samples = {1.0, 3.0, 2.5, 0.5};
  double signed_sum = 0.0;
  for (double s : samples) signed_sum += s - Mean(samples);
  EXPECT_NEAR(signed_sum, 0.0, 1e-12);
  EXPECT_GT(RelativeErrorPercent(samples), 10.0);
}

TEST(LrfAccuracy, EmptyOrZeroMeanGivesNaN) {
  EXPECT_TRUE(std::isnan(RelativeErrorPercent({})));
  EXPECT_TRUE(std::isnan(RelativeErrorPercent(std::vector<double>{0.0, 0.0})));
}

sensors::LaserScan Scan(std::vector<double> ranges) {
  sensors::LaserScan scan;
  scan.angle_min = -1.0;
  scan.angle_increment = 0.5;
  scan.range_min = 0.1;
  scan.range_max = 10.0;
  scan.ranges = std::move(ranges);
  return scan;
}

TEST(LrfAccuracy, CountsReturnsPerBeamAndSummarisesRowsOfTable51) {
  const double inf = INFINITY;
  const std::vector<sensors::LaserScan> scans = {
      Scan({1.0, inf, 2.0, 0.05}), Scan({1.0, inf, inf, 11.0}), Scan({1.1, inf, 2.1, NAN})};
  const std::vector<int> counts = ReturnCountsPerBeam(scans);
  EXPECT_EQ(counts, (std::vector<int>{3, 0, 2, 0}));
  const AcceptanceSummary summary = SummarizeAcceptance(counts, 3);
  EXPECT_EQ(summary.beam_counts[0], 2);
  EXPECT_EQ(summary.beam_counts[1], 1);
  EXPECT_EQ(summary.beam_counts[2], 1);
  EXPECT_DOUBLE_EQ(summary.SharePercent(0) + summary.SharePercent(1) + summary.SharePercent(2),
                   100.0);
  const std::vector<double> errors = RelativeErrorPerBeam(scans, 2);
  EXPECT_TRUE(std::isfinite(errors[0]));
  EXPECT_TRUE(std::isnan(errors[1]));
}

TEST(LrfAccuracy, RejectsScansOfDifferentGeometry) {
  const std::vector<sensors::LaserScan> scans = {Scan({1.0, 2.0}), Scan({1.0})};
  EXPECT_THROW(ReturnCountsPerBeam(scans), core::InvalidInput);
}

}  // namespace
}  // namespace omnilrf::experiments::metrics
