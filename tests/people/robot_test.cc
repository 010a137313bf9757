// The robot end to end (experiments/pipelines/robot.h): the robot is driven by its own tracker
// and localiser, the dynamic map's people mask and static margin, `omnilrf run`'s bad inputs.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "experiments/pipelines/robot.h"
#include "models/maps/dynamic_map.h"
#include "tests/support/test_support.h"

namespace omnilrf {
namespace {

using pipelines::PedestrianCaseByName;
using pipelines::PedestrianRig;
using pipelines::RobotOptions;
using pipelines::RunRobot;

RobotOptions Quick(int frames) {
  RobotOptions o;
  o.full_images = false;  // the boxes only: the test is about the chain, not the renders
  o.max_frames = frames;
  return o;
}

TEST(RobotPipeline, FollowsTheTargetOnItsOwnEstimatesAndStaysLocalised) {
  const auto c = PedestrianCaseByName("case-1");
  const auto run = RunRobot(c, PedestrianRig(), Quick(40));
  ASSERT_EQ(run.frames.size(), 40u);
  // The robot moved after the target (2 m ahead, walking east at 1 m/s): driven by the tracker.
  EXPECT_GT(run.frames.back().truth.x() - run.frames.front().truth.x(), 3.0);
  // The odometry slips; the estimate does not drift with it.
  const auto& last = run.frames.back();
  const double odometry_error = (last.odometry.translation() - last.truth.translation()).norm();
  EXPECT_GT(odometry_error, 0.05);
  EXPECT_LT(run.localisation.mean_meters, 0.05);
  EXPECT_LT(run.localisation.max_meters, odometry_error);
  EXPECT_GE(run.people.tracking.Accuracy(), 0.9);
  EXPECT_GT(run.dynamic_map.recall(), 0.8);
  EXPECT_GT(run.dynamic_map.precision(), 0.8);
}

TEST(RobotPipeline, TruthPoseHasNoLocalisationErrorAndTheSameSeedTheSameRun) {
  const auto c = PedestrianCaseByName("case-2-1");
  RobotOptions o = Quick(25);
  o.pose_source = pipelines::PoseSource::kTruth;
  const auto a = RunRobot(c, PedestrianRig(), o);
  EXPECT_EQ(a.localisation.max_meters, 0.0);
  const auto b = RunRobot(c, PedestrianRig(), o);
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (size_t k = 0; k < a.frames.size(); ++k) {
    EXPECT_EQ(a.frames[k].truth.x(), b.frames[k].truth.x());
    EXPECT_EQ(a.frames[k].truth.y(), b.frames[k].truth.y());
  }
  nlohmann::json ja = pipelines::ToJson(a), jb = pipelines::ToJson(b);
  ja.erase("ms_per_frame");  // wall time
  jb.erase("ms_per_frame");
  EXPECT_EQ(ja.dump(), jb.dump());
}

TEST(PedestrianWorld, BoxRendersGiveTheDetectionsOfWholeFrames) {
  // The tables render only the candidates' boxes: the confirmation must read no other pixel.
  const auto c = PedestrianCaseByName("case-2-2");
  pipelines::PedestrianWorld full(c, {.full_images = true}), boxes(c, {.full_images = false});
  const pipelines::PedestrianPipeline pipeline(c, PedestrianRig());
  core::Pose2 robot = c.robot_start;
  int confirmed = 0;
  for (int k = 0; k < 60; k += 12) {
    robot = core::Pose2(robot.x() + 0.6, robot.y(), robot.theta());
    const auto a = full.Frame(k, robot), b = boxes.Frame(k, robot);
    const auto candidates = people::DetectPeople(a.scan);
    const auto ra = pipeline.Detect(a, candidates), rb = pipeline.Detect(b, candidates);
    ASSERT_EQ(ra.candidates.size(), rb.candidates.size());
    for (size_t i = 0; i < ra.candidates.size(); ++i) {
      EXPECT_EQ(ra.candidates[i].detected, rb.candidates[i].detected) << "frame " << k;
      EXPECT_EQ(ra.candidates[i].confirmation.reason, rb.candidates[i].confirmation.reason);
      EXPECT_EQ(ra.candidates[i].confirmation.skin_fraction,
                rb.candidates[i].confirmation.skin_fraction);
      confirmed += ra.candidates[i].detected ? 1 : 0;
    }
  }
  EXPECT_GT(confirmed, 3);
}

// A scan of `n` beams over 180°, every beam ending at `range`.
sensors::LaserScan Arc(int n, double range) {
  sensors::LaserScan scan;
  scan.angle_min = -1.5707963;
  scan.angle_increment = 3.1415926 / (n - 1);
  scan.range_min = 0.05;
  scan.range_max = 20.0;
  scan.ranges.assign(static_cast<size_t>(n), static_cast<float>(range));
  return scan;
}

TEST(DynamicMap, PeopleBeamsAreDynamicEvenInUnknownSpaceAndNeverStatic) {
  maps::DynamicMapOptions options;
  options.grid.resolution_meters = 0.1;
  maps::DynamicMap map({.min_meters = {-5, -5}, .max_meters = {5, 5}}, options);
  const sensors::LaserScan scan = Arc(181, 3.0);
  std::vector<bool> people(scan.size(), false);
  for (size_t b = 85; b <= 95; ++b) people[b] = true;
  map.InsertScan(scan, core::Pose2(), {}, people);
  const Eigen::Vector2d person = scan.Point(90), wall = scan.Point(150);
  int i = 0, j = 0;
  ASSERT_TRUE(map.static_map().WorldToCell(person, &i, &j));
  EXPECT_GE(map.dynamic_map().Probability(i, j), 0.8);
  EXPECT_NE(map.static_map().State(i, j), maps::CellState::kOccupied);
  for (int k = 0; k < 5; ++k) map.InsertScan(scan, core::Pose2(), {}, people);
  EXPECT_LE(map.static_map().Probability(i, j), 0.5);
  // Without the mask the same arc point is static from its first sighting on (unknown space).
  ASSERT_TRUE(map.static_map().WorldToCell(wall, &i, &j));
  EXPECT_LT(map.dynamic_map().Probability(i, j), 0.5);
  EXPECT_EQ(map.static_map().State(i, j), maps::CellState::kOccupied);
}

TEST(DynamicMap, AWallsNoisyEndPointsDoNotFlickerAsDynamic) {
  // A wall at y = 2 on a cell border, seen with alternating ±2 cm range noise: the cell beside
  // the wall cell is freed by grazing beams and hit by the noisy ones.
  for (const int margin : {0, 1}) {
    maps::DynamicMapOptions options;
    options.grid.resolution_meters = 0.1;
    options.static_margin_cells = margin;
    maps::DynamicMap map({.min_meters = {-5, -3}, .max_meters = {8, 3}}, options);
    std::int64_t dynamic = 0;
    for (int k = 0; k < 30; ++k) {
      sensors::LaserScan scan = Arc(361, 0.0);
      for (size_t b = 0; b < scan.size(); ++b) {
        const double a = scan.BeamAngle(b);
        const double noise = ((b + static_cast<size_t>(k)) % 2 == 0 ? 0.02 : -0.02);
        scan.ranges[b] = a > 0.1 ? static_cast<float>(2.0 / std::sin(a) + noise) : 0.0f;
      }
      const core::Pose2 pose(0.2 * k, 0.0, 0.0);
      map.InsertScan(scan, pose);
      for (size_t b = 0; b < scan.size(); ++b) {
        int i = 0, j = 0;
        if (!scan.IsValid(b) ||
            !map.dynamic_map().WorldToCell(pose.TransformPoint(scan.Point(b)), &i, &j)) {
          continue;
        }
        dynamic += map.dynamic_map().Probability(i, j) >= 0.8 ? 1 : 0;
      }
    }
    if (margin == 0) {
      EXPECT_GT(dynamic, 0) << "the flicker the margin is for";
    } else {
      EXPECT_EQ(dynamic, 0);
    }
  }
}

TEST(RunCommand, BadInputsGiveOneLineAndWriteNothing) {
  OMNILRF_REQUIRE_PROGRAM();
  const auto scratch = testing::ScratchDir("robot-run-bad");
  const std::string out = (scratch / "out").string();
  for (const std::string& args :
       {"run --scenario case-3 --out '" + out + "'", "run --out '" + out + "'",
        "run --scenario case-1 --pose sideways --out '" + out + "'",
        "run --scans '" + (scratch / "none.txt").string() + "' --pose estimated --out '" + out +
            "'",
        "run --scans '" + (scratch / "none.txt").string() + "' --pose truth --out '" + out + "'"}) {
    const auto run = testing::RunOmnilrf(args, scratch);
    EXPECT_EQ(run.exit_code, 2) << args << ": " << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << args << ": " << run.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << args;
  }
}

}  // namespace
}  // namespace omnilrf
