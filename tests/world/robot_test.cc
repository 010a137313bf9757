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
#include "models/world/scripted_walker.h"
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

// The walker's surface points a fan of LRF rays at `height` sees from `sensor` (towards +y),
// sorted along x; and the clusters they form (a gap > 3 cm splits).
std::vector<Eigen::Vector2d> WalkerHits(const std::vector<Walker>& walkers, double time,
                                        const Eigen::Vector2d& sensor, double height) {
  const Scene empty;
  const WalkersInScene world(empty, walkers, time);
  std::vector<Eigen::Vector2d> points;
  std::vector<sensors::SurfaceHit> hits;
  for (double a = -0.4; a <= 0.4; a += 0.001) {
    const Eigen::Vector2d d(std::sin(a), std::cos(a));
    world.TraceRay(sensor, d, height, 20.0, &hits);
    if (!hits.empty() && hits.front().surface_id >= WalkersInScene::kWalkerSurfaceIdBase) {
      points.push_back(sensor + hits.front().distance_meters * d);
    }
  }
  return points;
}

std::vector<double> ClusterCentresX(const std::vector<Eigen::Vector2d>& points) {
  std::vector<double> centres;
  double sum = 0.0;
  int n = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    if (i > 0 && (points[i] - points[i - 1]).norm() > 0.03) {
      centres.push_back(sum / n);
      sum = 0.0;
      n = 0;
    }
    sum += points[i].x();
    ++n;
  }
  if (n > 0) centres.push_back(sum / n);
  return centres;
}

TEST(WalkerBody, LegsSwingApartAndTogetherWithTheDistanceWalked) {
  // Seen from the side at leg height (0.3 m): two leg clusters a stride quarter into the walk,
  // one (the legs passing) at half a step; the separation follows the gait, not the clock.
  for (const double speed : {0.7, 1.4}) {
    const std::vector<Walker> walkers = {
        {.waypoints_meters = {{0, 0}, {20, 0}}, .speed_meters_per_second = speed}};
    const double stride = walkers[0].body.stride_length_meters;
    double widest = 0.0, narrowest = 1e9;
    for (double walked = 0.0; walked <= 2.0 * stride; walked += stride / 16.0) {
      const double t = walked / speed;
      const auto centres = ClusterCentresX(WalkerHits(walkers, t, {walked, -3.0}, 0.3));
      ASSERT_GE(centres.size(), 1u);
      ASSERT_LE(centres.size(), 2u);
      const double separation = centres.size() == 2 ? centres[1] - centres[0] : 0.0;
      widest = std::max(widest, separation);
      narrowest = std::min(narrowest, separation);
      const double phase = 2.0 * M_PI * walked / stride;
      if (std::abs(std::sin(phase)) > 0.99) {
        EXPECT_EQ(centres.size(), 2u) << "legs apart at " << walked << " m";
        EXPECT_GT(separation, 0.3) << walked;
      }
      if (std::abs(std::sin(phase)) < 0.01) {
        EXPECT_EQ(centres.size(), 1u) << "legs passing at " << walked << " m";
      }
    }
    EXPECT_GT(widest, 0.35);
    EXPECT_LT(narrowest, 0.01);
  }
}

TEST(WalkerBody, TheLaserAtChestHeightSeesTorsoAndArms) {
  // From behind, at the LMS-100's 0.9 m: wider than the 0.4 m torso by the arms; at 0.3 m
  // only the two legs.
  const std::vector<Walker> walkers = {{.waypoints_meters = {{0, 3}, {0, 20}}}};
  const auto width = [&](double height) {
    const auto points = WalkerHits(walkers, 0.0, {0.0, 0.0}, height);
    double lo = 1e9, hi = -1e9;
    for (const auto& p : points) {
      lo = std::min(lo, p.x());
      hi = std::max(hi, p.x());
    }
    return points.empty() ? 0.0 : hi - lo;
  };
  EXPECT_GT(width(0.9), 0.5);
  EXPECT_GT(width(1.2), 0.5);
  EXPECT_LT(width(0.3), 0.36);
  EXPECT_EQ(width(1.75), 0.0);  // above the head
}

TEST(WalkerBody, AStandingWalkerDoesNotSwingAndKeepsItsHeading) {
  ScriptedWalker w{.name = "w", .keyframes = {{0.0, {0.0, 0.0}}}};
  w.WalkTo({3.0, 3.0});
  const double arrived = w.keyframes.back().first;
  w.WaitUntil(arrived + 5.0);
  const auto walking = w.PoseAt(0.5 * arrived);
  ASSERT_TRUE(walking);
  EXPECT_NEAR(walking->heading_radians, M_PI / 4.0, 1e-9);
  EXPECT_NEAR(walking->gait_phase_radians,
              2.0 * M_PI * 0.5 * std::sqrt(18.0) / WalkerBody{}.stride_length_meters, 1e-9);
  EXPECT_DOUBLE_EQ(walking->gait_amplitude, 1.0);
  const auto a = w.PoseAt(arrived + 1.0), b = w.PoseAt(arrived + 3.7);
  ASSERT_TRUE(a && b);
  EXPECT_DOUBLE_EQ(a->gait_amplitude, 0.0);
  EXPECT_NEAR(a->heading_radians, M_PI / 4.0, 1e-9);
  const auto parts_a = BodyParts(*a, WalkerBody{}, 0.2), parts_b = BodyParts(*b, WalkerBody{}, 0.2);
  ASSERT_EQ(parts_a.size(), parts_b.size());
  for (size_t k = 0; k < parts_a.size(); ++k) {
    EXPECT_TRUE(parts_a[k].center_meters.isApprox(parts_b[k].center_meters)) << k;
  }
  // Legs together from the side, whatever the phase the walk stopped at.
  for (const double phase : {0.0, 1.0, M_PI / 2.0, 4.0}) {
    const std::vector<Walker> still = {Walker::Still({.position = {0.0, 0.0},
                                                      .heading_radians = 0.0,
                                                      .gait_phase_radians = phase,
                                                      .gait_amplitude = 0.0})};
    EXPECT_EQ(ClusterCentresX(WalkerHits(still, 0.0, {0.0, -3.0}, 0.3)).size(), 1u) << phase;
  }
}

TEST(WalkerBody, ReachHoldsEveryPartInEveryPose) {
  const Walker walker{.waypoints_meters = {{0, 0}, {1, 0}}};
  for (double phase = 0.0; phase < 2.0 * M_PI; phase += 0.1) {
    for (const auto& part : BodyParts({.gait_phase_radians = phase}, walker.body, 0.2)) {
      EXPECT_LE(part.center_meters.norm() + part.radius_meters, walker.ReachMeters() + 1e-9);
    }
  }
  Walker broken = walker;
  broken.body.arm_length_meters = 2.0;
  EXPECT_THROW(broken.Validate(), core::InvalidInput);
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
