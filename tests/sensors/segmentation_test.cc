// Break-point segmentation (models/sensors/segmentation.h, thesis Eq. 4.4–4.5).
#include "models/sensors/segmentation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "models/core/error.h"

namespace omnilrf::sensors {
namespace {

// A scan of `ranges` at 0.35° steps starting at 0 rad.
LaserScan ScanOf(std::vector<double> ranges) {
  LaserScan scan;
  scan.angle_min = 0.0;
  scan.angle_increment = 2.0 * std::numbers::pi / 1024.0;
  scan.range_min = 0.03;
  scan.range_max = 11.0;
  scan.ranges = std::move(ranges);
  return scan;
}

TEST(BreakPointThreshold, GrowsWithRangeAndIsC0AtZeroRange) {
  const SegmentationOptions options;
  const double da = 2.0 * std::numbers::pi / 1024.0;
  EXPECT_LT(BreakPointThreshold(1.0, 1.0, da, options), BreakPointThreshold(4.0, 5.0, da, options));
  EXPECT_NEAR(BreakPointThreshold(0.0, 1.0, da, options), options.c0_meters, 1e-12);
}

TEST(SegmentScan, SplitsAtARangeJumpAndAtAnInvalidBeam) {
  // 4 beams at 2 m, a jump to 3 m (3 beams), no return, 2 beams at 3 m.
  const auto clusters = SegmentScan(ScanOf({2.0, 2.0, 2.0, 2.0, 3.0, 3.0, 3.0, 0.0, 3.0, 3.0}));
  ASSERT_EQ(clusters.size(), 3u);
  EXPECT_EQ(clusters[0].first_beam, 0);
  EXPECT_EQ(clusters[0].last_beam, 3);
  EXPECT_EQ(clusters[0].points, 4);
  EXPECT_EQ(clusters[1].first_beam, 4);
  EXPECT_EQ(clusters[1].last_beam, 6);
  EXPECT_EQ(clusters[2].first_beam, 8);
  EXPECT_NEAR(clusters[0].range_meters, 2.0, 1e-3);
}

TEST(SegmentScan, RefusesANegativeNoiseMarginByName) {
  try {
    SegmentScan(ScanOf({1.0, 1.0}), {.c0_meters = -1.0});
    FAIL() << "no throw";
  } catch (const core::InvalidOptions& e) {
    EXPECT_NE(std::string(e.what()).find("c0_m = -1 m; must be >= 0"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace omnilrf::sensors
