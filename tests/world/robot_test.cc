// Differential-drive odometry, scenario paths, walkers and the simulated localisation runs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "models/core/angles.h"
#include "models/core/error.h"
#include "models/world/paths.h"
#include "models/world/robot.h"
#include "models/world/scenario.h"
#include "models/world/scene.h"
#include "models/world/scene_io.h"
#include "models/world/walkers.h"

namespace omnilrf::world {
namespace {

using ::testing::HasSubstr;

core::Pose2 DriveOdometry(const std::vector<PathSample>& path, const OdometryErrorOptions& errors,
                          std::uint64_t seed = 1) {
  WheelOdometry odometry(DifferentialDriveGeometry::Pioneer3Dx(), errors, path.front().pose, seed);
  for (size_t k = 1; k < path.size(); ++k) odometry.Step(path[k - 1].pose, path[k].pose);
  return odometry.pose();
}

TEST(WheelOdometry, IsExactWithoutErrorsOnEveryPath) {
  for (ScenarioPathKind kind :
       {ScenarioPathKind::kStraight, ScenarioPathKind::kCircle, ScenarioPathKind::kSquare}) {
    const std::vector<PathSample> path = MakeScenarioPath(kind);
    EXPECT_TRUE(
        DriveOdometry(path, OdometryErrorOptions::None()).IsApprox(path.back().pose, 1e-9, 1e-9))
        << ToString(kind);
  }
}

TEST(WheelOdometry, WheelBaseTooLargeMakesOdometryOverTurn) {
  // The real base is larger, so the same wheel travel turned the robot less than odometry says.
  const std::vector<PathSample> path = MakeScenarioPath(ScenarioPathKind::kSquare);
  const core::Pose2 end = DriveOdometry(path, {.wheel_base_scale = 1.05});
  EXPECT_NEAR(end.theta() - path.back().pose.theta(), 0.05 * 2.0 * core::kPi, 1e-6);
}

TEST(WheelOdometry, SkidHurtsPointTurnsMoreThanArcs) {
  const OdometryErrorOptions skid{.turn_skid_fraction = 0.05};
  const auto circle = MakeScenarioPath(ScenarioPathKind::kCircle);
  const auto square = MakeScenarioPath(ScenarioPathKind::kSquare);
  const double circle_heading_error = std::abs(
      core::AngleDifference(DriveOdometry(circle, skid).theta(), circle.back().pose.theta()));
  const double square_heading_error = std::abs(
      core::AngleDifference(DriveOdometry(square, skid).theta(), square.back().pose.theta()));
  EXPECT_NEAR(square_heading_error, 0.05 * 2.0 * core::kPi, 1e-6);  // point turns: w = 1
  EXPECT_LT(circle_heading_error, 0.5 * square_heading_error);
}

TEST(WheelOdometry, SameSeedSameDriftOtherSeedOtherDrift) {
  const auto path = MakeScenarioPath(ScenarioPathKind::kCircle);
  const auto errors = OdometryErrorOptions::Pioneer3DxMingDa4F();
  EXPECT_TRUE(DriveOdometry(path, errors, 7).IsApprox(DriveOdometry(path, errors, 7), 0, 0));
  EXPECT_FALSE(DriveOdometry(path, errors, 7).IsApprox(DriveOdometry(path, errors, 8), 1e-6, 1e-6));
}

TEST(OdometryErrorOptions, ValidateNamesFieldAndRule) {
  EXPECT_THAT([] { OdometryErrorOptions{.wheel_base_scale = 0.0}.Validate(); },
              ::testing::ThrowsMessage<core::InvalidOptions>(
                  HasSubstr("OdometryErrorOptions::wheel_base_scale = 0; must be")));
}

TEST(ScenarioPath, CircleClosesAndStaysInsideTheCorridor) {
  const auto path = MakeScenarioPath(ScenarioPathKind::kCircle);
  EXPECT_LT(path.front().pose.TranslationDistance(path.back().pose), 1e-6);
  for (const PathSample& s : path) EXPECT_LE(std::abs(s.pose.y()), 0.7 + 1e-9);
}

TEST(ScenarioPath, SquareHasFourEqualSidesAndReturnsToItsStart) {
  const ScenarioPathOptions options;
  const auto path = MakeScenarioPath(ScenarioPathKind::kSquare, options);
  EXPECT_LT(path.front().pose.TranslationDistance(path.back().pose), 1e-6);
  double max_x = -1e9, max_y = -1e9;
  for (const PathSample& s : path) {
    max_x = std::max(max_x, s.pose.x());
    max_y = std::max(max_y, s.pose.y());
  }
  EXPECT_NEAR(max_x - options.start_x_meters, options.square_side_meters, 1e-6);
  EXPECT_NEAR(max_y - options.start_y_meters, options.square_side_meters, 1e-6);
}

TEST(Walker, WalksItsPolylineAtItsSpeedThenLeaves) {
  const Walker walker{.waypoints_meters = {{0, 0}, {2, 0}, {2, 2}},
                      .speed_meters_per_second = 1.0,
                      .start_time_seconds = 1.0};
  EXPECT_FALSE(walker.PositionAt(0.5));
  EXPECT_TRUE(walker.PositionAt(2.0)->isApprox(Eigen::Vector2d(1, 0)));
  EXPECT_TRUE(walker.PositionAt(4.0)->isApprox(Eigen::Vector2d(2, 1)));
  EXPECT_FALSE(walker.PositionAt(5.5));
}

TEST(WalkersInScene, AddsTheWalkerInFrontOfTheWallAndMasksItsBeams) {
  const Scene scene = MakeWallScene(5.0);
  const std::vector<Walker> walkers = {{.waypoints_meters = {{2.0, -1.0}, {2.0, 1.0}}}};
  const WalkersInScene at_middle(scene, walkers, 1.0);  // walker at (2, 0)
  std::vector<sensors::SurfaceHit> hits;
  at_middle.TraceRay({0, 0}, {1, 0}, 0.9, 20.0, &hits);
  ASSERT_GE(hits.size(), 2u);
  EXPECT_NEAR(hits[0].distance_meters, 1.8, 1e-9);
  EXPECT_NEAR(hits[1].distance_meters, 5.0, 1e-9);

  ScenarioOptions options;
  options.path = ScenarioPathKind::kStraight;
  options.path_options = {
      .start_x_meters = 0.0, .start_y_meters = 0.0, .straight_length_meters = 0.1};
  const ScenarioRun run = RunScenario(scene, options, 3, walkers);
  ASSERT_FALSE(run.frames.empty());
  const ScenarioFrame& first = run.frames.front();  // t = 0: walker at (2, −1)
  int masked = 0;
  for (size_t i = 0; i < first.scan.size(); ++i) {
    if (!first.walker_beams[i]) continue;
    ++masked;
    EXPECT_LT(first.scan.ranges[i], 2.5);
  }
  EXPECT_GT(masked, 3);
}

TEST(RunScenario, ScansEveryPeriodWithOdometryStartingAtTheTruth) {
  const Scene scene = LoadScene("corridor-4f");
  ScenarioOptions options;
  options.path = ScenarioPathKind::kCircle;
  const ScenarioRun run = RunScenario(scene, options, 11);
  const double duration = 2.0 * core::kPi * options.path_options.circle_radius_meters /
                          options.path_options.speed_meters_per_second;
  EXPECT_NEAR(static_cast<double>(run.frames.size()), duration / options.scan_period_seconds, 2.0);
  EXPECT_TRUE(run.frames.front().odometry.IsApprox(run.frames.front().truth));
  EXPECT_GT(run.frames.back().scan.ValidCount(), 200u);
  EXPECT_EQ(run.frames.back().scan.size(), 361u);
}

// The calibration behind OdometryErrorOptions::Pioneer3DxMingDa4F: the Encoder rows of thesis
// Tables 5.7/5.8 (Eq. 5.5 mean over the path's scans), averaged over seeds, within ±25 %.
TEST(RunScenario, EncoderErrorMatchesTheThesisOnCircleAndSquare) {
  for (auto [kind, thesis] : {std::pair{ScenarioPathKind::kCircle, 0.0788},
                              std::pair{ScenarioPathKind::kSquare, 0.3814}}) {
    ScenarioOptions options;
    options.path = kind;
    options.lrf_options.add_range_noise = false;
    double sum = 0.0;
    const int seeds = 8;
    for (int seed = 0; seed < seeds; ++seed) {
      // Odometry alone: an empty world keeps the test fast.
      const ScenarioRun run = RunScenario(MakeWallScene(50.0), options, 100 + seed);
      std::vector<core::Pose2> odometry, truth;
      for (const ScenarioFrame& f : run.frames) {
        odometry.push_back(f.odometry);
        truth.push_back(f.truth);
      }
      sum += SummarizeErrors(PositionErrors(odometry, truth)).mean_meters;
    }
    EXPECT_NEAR(sum / seeds, thesis, 0.25 * thesis) << ToString(kind);
  }
}

TEST(SummarizeErrors, UsesThePopulationStandardDeviation) {
  const std::vector<double> errors = {1.0, 3.0};
  const ErrorSummary summary = SummarizeErrors(errors);
  EXPECT_DOUBLE_EQ(summary.mean_meters, 2.0);
  EXPECT_DOUBLE_EQ(summary.sd_meters, 1.0);
  EXPECT_DOUBLE_EQ(summary.max_meters, 3.0);
}

}  // namespace
}  // namespace omnilrf::world
