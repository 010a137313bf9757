// Occupancy grid (log-odds Bayes, ray-traced inverse sensor model) and Wolf & Sukhatme's
// static/dynamic maps, on tiny hand-made scans.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "models/core/error.h"
#include "models/maps/dynamic_map.h"
#include "models/maps/occupancy_grid.h"

namespace omnilrf::maps {
namespace {

using ::testing::HasSubstr;

// Three beams straight ahead, left and right, and one without a return.
sensors::LaserScan ThreeBeams(double range_ahead) {
  sensors::LaserScan scan;
  scan.angle_min = -std::acos(-1.0) / 2;
  scan.angle_increment = std::acos(-1.0) / 2;
  scan.range_min = 0.05;
  scan.range_max = 20.0;
  scan.ranges = {2.0, range_ahead, std::numeric_limits<double>::infinity()};
  return scan;
}

GridBounds Box(double half) { return {{-half, -half}, {half, half}}; }

TEST(OccupancyGrid, MarksBeamFreeAndEndOccupiedAfterRepeatedScans) {
  OccupancyGrid grid(Box(5.0));
  for (int k = 0; k < 5; ++k) grid.InsertScan(ThreeBeams(3.0), core::Pose2());
  int i, j;
  ASSERT_TRUE(grid.WorldToCell({3.01, 0.01}, &i, &j));
  EXPECT_EQ(grid.State(i, j), CellState::kOccupied);
  ASSERT_TRUE(grid.WorldToCell({1.5, 0.01}, &i, &j));
  EXPECT_EQ(grid.State(i, j), CellState::kFree);
  ASSERT_TRUE(grid.WorldToCell({0.01, -1.99}, &i, &j));  // right beam's end
  EXPECT_EQ(grid.State(i, j), CellState::kOccupied);
  // The no-return beam points left: nothing there was observed.
  ASSERT_TRUE(grid.WorldToCell({0.01, 1.5}, &i, &j));
  EXPECT_EQ(grid.State(i, j), CellState::kUnknown);
}

TEST(OccupancyGrid, FollowsBayesInLogOddsWithOneUpdatePerCellAndScan) {
  OccupancyGrid grid(Box(5.0));
  grid.InsertScan(ThreeBeams(3.0), core::Pose2());
  int i, j;
  ASSERT_TRUE(grid.WorldToCell({3.01, 0.01}, &i, &j));
  EXPECT_NEAR(grid.Probability(i, j), 0.7, 1e-6);  // prior 0.5, one hit
  grid.InsertScan(ThreeBeams(3.0), core::Pose2());
  EXPECT_NEAR(grid.LogOdds(i, j), 2.0 * std::log(0.7 / 0.3), 1e-5);
  ASSERT_TRUE(grid.WorldToCell({0.02, 0.02}, &i, &j));  // crossed by two beams, updated once
  EXPECT_NEAR(grid.LogOdds(i, j), 2.0 * std::log(0.4 / 0.6), 1e-5);
}

TEST(OccupancyGrid, ImageIsWhiteFreeBlackOccupiedGrayUnknownWithNorthUp) {
  OccupancyGrid grid(Box(5.0));
  for (int k = 0; k < 5; ++k) grid.InsertScan(ThreeBeams(3.0), core::Pose2());
  const GrayImage image = grid.ToImage();
  ASSERT_EQ(image.width, grid.width());
  int i, j;
  ASSERT_TRUE(grid.WorldToCell({3.01, 0.01}, &i, &j));
  EXPECT_EQ(image.pixels[static_cast<size_t>(grid.height() - 1 - j) * image.width + i], 0);
  ASSERT_TRUE(grid.WorldToCell({1.5, 0.01}, &i, &j));
  EXPECT_EQ(image.pixels[static_cast<size_t>(grid.height() - 1 - j) * image.width + i], 255);
  EXPECT_EQ(image.pixels[0], 128);
}

TEST(OccupancyGrid, SizesItselfToTheScansAndRefusesAbsurdSizes) {
  const std::vector<sensors::LaserScan> scans = {ThreeBeams(3.0)};
  const std::vector<core::Pose2> poses = {core::Pose2(10.0, 20.0, 0.0)};
  const OccupancyGrid grid = OccupancyGrid::ForScans(scans, poses);
  int i, j;
  EXPECT_TRUE(grid.WorldToCell({13.0, 20.0}, &i, &j));
  EXPECT_TRUE(grid.WorldToCell({10.0, 18.0}, &i, &j));
  EXPECT_LT(grid.width() * grid.height(), 200 * 200);
  const std::vector<core::Pose2> diverged = {core::Pose2(1e6, 0.0, 0.0)};
  const std::vector<sensors::LaserScan> two = {ThreeBeams(3.0), ThreeBeams(3.0)};
  const std::vector<core::Pose2> far_apart = {core::Pose2(), core::Pose2(1e5, 1e5, 0.0)};
  EXPECT_THAT([&] { OccupancyGrid::ForScans(two, far_apart); },
              ::testing::ThrowsMessage<core::InvalidInput>(HasSubstr("more than max_cells")));
}

TEST(OccupancyGridOptions, ValidateNamesFieldAndRule) {
  EXPECT_THAT([] { OccupancyGridOptions{.hit_probability = 0.4}.Validate(); },
              ::testing::ThrowsMessage<core::InvalidOptions>(
                  HasSubstr("OccupancyGridOptions::hit_probability = 0.4; must be > 0.5")));
}

TEST(DynamicMap, ObjectEnteringFreeSpaceIsDynamicAndStaysOutOfTheStaticMap) {
  DynamicMap map(Box(5.0));
  for (int k = 0; k < 5; ++k) map.InsertScan(ThreeBeams(4.0), core::Pose2());  // wall at 4 m
  for (int k = 0; k < 3; ++k) map.InsertScan(ThreeBeams(2.0), core::Pose2());  // walker at 2 m
  int i, j;
  ASSERT_TRUE(map.static_map().WorldToCell({2.01, 0.01}, &i, &j));
  EXPECT_EQ(map.dynamic_map().State(i, j), CellState::kOccupied);
  EXPECT_NE(map.static_map().State(i, j), CellState::kOccupied);
  ASSERT_TRUE(map.static_map().WorldToCell({4.01, 0.01}, &i, &j));
  EXPECT_EQ(map.static_map().State(i, j), CellState::kOccupied);
  EXPECT_NE(map.dynamic_map().State(i, j), CellState::kOccupied);
}

TEST(DynamicMap, ObjectFirstSeenInUnknownSpaceIsTakenAsStaticTheThesisFailure) {
  DynamicMap map(Box(5.0));
  for (int k = 0; k < 3; ++k) map.InsertScan(ThreeBeams(2.0), core::Pose2());  // walker at 2 m
  int i, j;
  ASSERT_TRUE(map.static_map().WorldToCell({2.01, 0.01}, &i, &j));
  EXPECT_EQ(map.static_map().State(i, j), CellState::kOccupied);
  EXPECT_NE(map.dynamic_map().State(i, j), CellState::kOccupied);
}

TEST(DynamicMap, SkippedBeamsLeaveNoTrace) {
  DynamicMap map(Box(5.0));
  const std::vector<bool> skip = {false, true, false};
  for (int k = 0; k < 3; ++k) map.InsertScan(ThreeBeams(2.0), core::Pose2(), skip);
  int i, j;
  ASSERT_TRUE(map.static_map().WorldToCell({2.01, 0.01}, &i, &j));
  EXPECT_EQ(map.static_map().State(i, j), CellState::kUnknown);
  ASSERT_TRUE(map.static_map().WorldToCell({0.01, -1.99}, &i, &j));
  EXPECT_EQ(map.static_map().State(i, j), CellState::kOccupied);
}

}  // namespace
}  // namespace omnilrf::maps
