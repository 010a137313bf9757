// The incremental localiser on simulated runs and the trajectory file format.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>

#include "experiments/io/trajectory.h"
#include "experiments/pipelines/localize_log.h"
#include "models/core/error.h"
#include "models/world/robot.h"
#include "models/world/scenario.h"
#include "models/world/scene_io.h"
#include "solvers/incremental_localizer.h"
#include "solvers/registry.h"
#include "tests/localization/scenario_errors.h"

namespace omnilrf {
namespace {

using ::testing::HasSubstr;

std::string TempPath(const std::string& name) {
  const char* root = std::getenv("OMNILRF_TEST_TMP");
  const std::filesystem::path dir =
      std::filesystem::path(root ? root : "/tmp") / "localization_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

// Over the seeds of table-5.7 (not per seed: on some seeds the corridor's weak along-track
// constraint lets the match drift further than the odometry did).
TEST(IncrementalLocalizer, BeatsSlippingOdometryOnTheCirclePathOnAverage) {
  const world::Scene scene = world::LoadScene("corridor-4f");
  world::ScenarioOptions options;
  options.path = world::ScenarioPathKind::kCircle;
  double encoder = 0.0, localized_error = 0.0;
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    const world::ScenarioRun run = world::RunScenario(scene, options, 100 + seed);
    std::vector<core::Pose2> odometry, truth;
    for (const auto& f : run.frames) {
      odometry.push_back(f.odometry);
      truth.push_back(f.truth);
    }
    encoder += world::SummarizeErrors(world::PositionErrors(odometry, truth)).mean_meters;
    const auto localized = pipelines::LocalizeScenario(run, "icp-point", "", {});
    ASSERT_EQ(localized.trajectory.size(), run.frames.size());
    localized_error += MeanError(localized, run);
  }
  EXPECT_LT(localized_error, encoder);
}

// The first side of the square drives along the corridor, which its walls do not constrain:
// matched alone the scans pin the estimate to the first keyframe (the samples of the walls at
// grazing incidence sit at the same beam angles in every scan); fused with the odometry the drive
// comes from the encoders.
TEST(IncrementalLocalizer, KeepsTheOdometrysDriveAlongAFeaturelessCorridor) {
  const world::Scene scene = world::LoadScene("corridor-4f");
  world::ScenarioOptions options;
  options.path = world::ScenarioPathKind::kStraight;
  options.path_options.straight_length_meters = 1.5;
  const world::ScenarioRun run = world::RunScenario(scene, options, 5);
  solvers::IncrementalLocalizerOptions plain;
  plain.max_correction_meters = 0.1;
  plain.max_correction_per_meter = 0.3;
  solvers::IncrementalLocalizerOptions fused = plain;
  fused.max_point_spacing_meters = 0.2;
  fused.odometry_sigma_per_meter = 0.01;
  fused.odometry_sigma_meters = 0.001;
  const double end_plain = pipelines::LocalizeScenario(run, "ceres", "", plain)
                               .trajectory.back()
                               .pose.TranslationDistance(run.frames.back().truth);
  const double end_fused = pipelines::LocalizeScenario(run, "ceres", "", fused)
                               .trajectory.back()
                               .pose.TranslationDistance(run.frames.back().truth);
  EXPECT_GT(end_plain, 0.3);
  EXPECT_LT(end_fused, 0.05);
}

// Rebuilding the map's field only every few keyframes changes which keyframes a scan sees, not
// whether it is localised; with map_rebuild_keyframes = 1 every change of the nearest set
// rebuilds it.
TEST(IncrementalLocalizer, RebuildsTheMapReferenceOnlyWhenEnoughKeyframesAreNew) {
  const world::Scene scene = world::LoadScene("corridor-4f");
  world::ScenarioOptions options;
  options.path = world::ScenarioPathKind::kCircle;
  const world::ScenarioRun run = world::RunScenario(scene, options, 3);
  solvers::IncrementalLocalizerOptions every;
  every.local_map_keyframes = 3;
  solvers::IncrementalLocalizerOptions lazy = every;
  lazy.map_rebuild_keyframes = 3;
  const auto a = pipelines::LocalizeScenario(run, "icp-point", "", every);
  const auto b = pipelines::LocalizeScenario(run, "icp-point", "", lazy);
  EXPECT_GT(a.stats.reference_builds, b.stats.reference_builds);
  EXPECT_GE(a.stats.reference_builds, a.stats.keyframes - 1);
  EXPECT_LT(MeanError(b, run), 0.1);
}

// A matcher that returns its inner matcher's pose, except on one call, where it adds an offset
// (a wrong match of the kind a corridor or a glass wall produces).
class OneBadMatch : public solvers::ScanMatcher {
 public:
  OneBadMatch(std::unique_ptr<solvers::ScanMatcher> inner, int bad_call, core::Pose2 offset)
      : inner_(std::move(inner)), bad_call_(bad_call), offset_(offset) {}
  std::string name() const override { return "one-bad-match"; }
  solvers::SolverBudget budget() const override { return {}; }

 protected:
  solvers::SearchOutcome DoMatch(const solvers::MatchProblem& problem,
                                 const core::Pose2& start) override {
    solvers::SearchOutcome outcome = inner_->Search(problem, start);
    if (calls_++ == bad_call_) outcome.pose = outcome.pose * offset_;
    return outcome;
  }

 private:
  std::unique_ptr<solvers::ScanMatcher> inner_;
  int bad_call_;
  core::Pose2 offset_;
  int calls_ = 0;
};

pipelines::LocalizationRun LocalizeWithOneBadMatch(const world::ScenarioRun& run,
                                                   const solvers::IncrementalLocalizerOptions& o) {
  solvers::IncrementalLocalizer localizer(
      std::make_unique<OneBadMatch>(solvers::CreateScanMatcher("ceres"), 20,
                                    core::Pose2(0.6, -0.4, 0.3)),
      o, run.frames.front().truth);
  pipelines::LocalizationRun localized;
  for (const world::ScenarioFrame& frame : run.frames) {
    const auto& r = localizer.AddScan(frame.scan, frame.odometry);
    localized.trajectory.push_back({frame.time_seconds, r.pose});
  }
  localized.stats = localizer.stats();
  return localized;
}

// One match 0.7 m / 17° off, while odometry says the robot moved a few centimetres: the judge
// doubts it (its correction and its overlap), the correlative retry over the odometry's window
// finds the right pose, and the trajectory does not bend; without the judge the error stays in
// the map for good.
TEST(IncrementalLocalizer, RetriesAMatchTheOdometryRulesOut) {
  const world::Scene scene = world::LoadScene("ming-da-2f");
  world::ScenarioOptions options;
  options.path = world::ScenarioPathKind::kSquare;
  const world::ScenarioRun run = world::RunScenario(scene, options, 7);
  ASSERT_GT(run.frames.size(), 40u);
  const auto judged = LocalizeWithOneBadMatch(run, {});
  solvers::IncrementalLocalizerOptions unjudged;
  unjudged.judge_sigmas = 0.0;
  unjudged.min_overlap = 0.0;
  const auto bent = LocalizeWithOneBadMatch(run, unjudged);
  EXPECT_GE(judged.stats.doubtful, 1);
  EXPECT_GE(judged.stats.retried, 1);
  EXPECT_LT(MeanError(judged, run), 0.05);
  EXPECT_GT(MeanError(bent, run), 0.2);
}

// Logs nobody tuned on: the defaults on a square drive through another floor with odometry that
// slips three times as much as the thesis' Pioneer (and a wheel-base error), against the
// unjudged localiser and the odometry itself.
TEST(IncrementalLocalizer, DefaultsHoldOnAnUntunedFloorWithSlippingOdometry) {
  const world::Scene scene = world::LoadScene("ming-da-2f");
  world::ScenarioOptions options;
  options.path = world::ScenarioPathKind::kSquare;
  options.odometry = world::OdometryErrorOptions::SlipperyFloor();
  double odometry_error = 0.0, judged_error = 0.0, unjudged_error = 0.0;
  solvers::IncrementalLocalizerOptions unjudged;
  unjudged.judge_sigmas = 0.0;
  unjudged.min_overlap = 0.0;
  for (std::uint64_t seed = 0; seed < 2; ++seed) {
    const world::ScenarioRun run = world::RunScenario(scene, options, 300 + seed);
    std::vector<core::Pose2> odometry, truth;
    for (const auto& f : run.frames) {
      odometry.push_back(f.odometry);
      truth.push_back(f.truth);
    }
    odometry_error += world::SummarizeErrors(world::PositionErrors(odometry, truth)).mean_meters;
    judged_error += MeanError(pipelines::LocalizeScenario(run, "ceres", "", {}), run);
    unjudged_error += MeanError(pipelines::LocalizeScenario(run, "ceres", "", unjudged), run);
  }
  std::printf("odometry %.4f judged %.4f unjudged %.4f\n", odometry_error / 2, judged_error / 2,
              unjudged_error / 2);
  EXPECT_LT(judged_error, 0.5 * odometry_error);
  EXPECT_LE(judged_error, unjudged_error + 0.01);
}

TEST(WithSlippingOdometry, ReintegratesTheScansOdometryAndKeepsEverythingElse) {
  experiments::io::CarmenLog log;
  log.path = "synthetic.log";
  for (int k = 0; k < 40; ++k) {
    experiments::io::CarmenLaserRecord record;
    record.scan.time = 0.25 * k;
    // An arc of 2 m radius, then straight on along the heading.
    const double angle = std::min(k, 20) * 0.0785;
    record.odometry_pose =
        k <= 20
            ? core::Pose2(2.0 * std::sin(angle), 2.0 - 2.0 * std::cos(angle), angle)
            : core::Pose2(2.0 * std::sin(angle) + 0.1 * (k - 20) * std::cos(angle),
                          2.0 - 2.0 * std::cos(angle) + 0.1 * (k - 20) * std::sin(angle), angle);
    record.reported_pose = record.odometry_pose;
    log.scans.push_back(record);
  }
  // Without errors the wheel odometry integrates the same arcs.
  const auto exact = pipelines::WithSlippingOdometry(log, world::OdometryErrorOptions::None(), 1);
  for (size_t k = 0; k < log.scans.size(); ++k) {
    EXPECT_NEAR(exact.scans[k].odometry_pose.TranslationDistance(log.scans[k].odometry_pose), 0.0,
                1e-9);
    EXPECT_NEAR(exact.scans[k].odometry_pose.RotationDistance(log.scans[k].odometry_pose), 0.0,
                1e-9);
  }
  const auto a =
      pipelines::WithSlippingOdometry(log, world::OdometryErrorOptions::SlipperyFloor(), 1);
  const auto b =
      pipelines::WithSlippingOdometry(log, world::OdometryErrorOptions::SlipperyFloor(), 1);
  const auto c =
      pipelines::WithSlippingOdometry(log, world::OdometryErrorOptions::SlipperyFloor(), 2);
  EXPECT_TRUE(a.scans.front().odometry_pose.IsApprox(log.scans.front().odometry_pose));
  EXPECT_GT(a.scans.back().odometry_pose.TranslationDistance(log.scans.back().odometry_pose), 0.01);
  EXPECT_TRUE(a.scans.back().odometry_pose.IsApprox(b.scans.back().odometry_pose));
  EXPECT_FALSE(a.scans.back().odometry_pose.IsApprox(c.scans.back().odometry_pose));
  for (size_t k = 0; k < log.scans.size(); ++k) {
    EXPECT_EQ(a.scans[k].scan.time, log.scans[k].scan.time);
    EXPECT_TRUE(a.scans[k].reported_pose.IsApprox(log.scans[k].reported_pose));
  }
}

TEST(IncrementalLocalizerOptions, RejectsAnUnknownRetrySolverAndAnInvertedWindow) {
  solvers::IncrementalLocalizerOptions unknown;
  unknown.retry_solver = "no-such-solver";
  EXPECT_THROW(solvers::IncrementalLocalizer(solvers::CreateScanMatcher("ceres"), unknown),
               core::InvalidOptions);
  solvers::IncrementalLocalizerOptions inverted;
  inverted.retry_window_min_meters = 3.0;
  try {
    inverted.Validate();
    FAIL() << "no exception";
  } catch (const core::InvalidOptions& e) {
    EXPECT_THAT(e.what(), HasSubstr("retry_window_min_m"));
  }
}

TEST(IncrementalLocalizer, FallsBackToOdometryWhenThereIsNothingToMatch) {
  solvers::IncrementalLocalizer localizer(solvers::CreateScanMatcher("icp-line"));
  sensors::LaserScan empty;
  empty.angle_increment = 0.01;
  empty.range_max = 10.0;
  empty.ranges.assign(10, std::numeric_limits<double>::infinity());
  localizer.AddScan(empty, core::Pose2());
  const auto& second = localizer.AddScan(empty, core::Pose2(0.5, 0.0, 0.1));
  EXPECT_FALSE(second.matched);
  EXPECT_TRUE(second.pose.IsApprox(core::Pose2(0.5, 0.0, 0.1)));
  EXPECT_EQ(localizer.stats().fallbacks, 1);
}

TEST(IncrementalLocalizerOptions, ReadFromKeyValueTextOverDefaultsAndRejectUnknownKeys) {
  solvers::IncrementalLocalizerOptions defaults;
  defaults.mode = solvers::LocalizerMode::kScanToScan;
  const auto options = pipelines::ParseLocalizerOptions(
      "local_map_keyframes=7,project_degenerate=true,overlap_trim=0.5", defaults);
  EXPECT_EQ(options.mode, solvers::LocalizerMode::kScanToScan);
  EXPECT_EQ(options.local_map_keyframes, 7);
  EXPECT_TRUE(options.project_degenerate);
  EXPECT_DOUBLE_EQ(options.overlap_trim_meters, 0.5);
  EXPECT_EQ(pipelines::ParseLocalizerOptions("mode=scan").mode,
            solvers::LocalizerMode::kScanToScan);
  EXPECT_THAT([] { pipelines::ParseLocalizerOptions("keyframes=3"); },
              ::testing::ThrowsMessage<core::InvalidOptions>(HasSubstr("keyframes")));
  EXPECT_THAT(
      [] { pipelines::ParseLocalizerOptions("mode=grid"); },
      ::testing::ThrowsMessage<core::InvalidOptions>(HasSubstr("must be one of scan, map")));
  EXPECT_THROW(pipelines::ParseLocalizerOptions("kept_keyframes=-1"), core::InvalidOptions);
}

TEST(IncrementalLocalizerOptions, ValidateNamesFieldAndRule) {
  EXPECT_THAT([] { solvers::IncrementalLocalizerOptions{.local_map_keyframes = 0}.Validate(); },
              ::testing::ThrowsMessage<core::InvalidOptions>(
                  HasSubstr("localizer: local_map_keyframes = 0 keyframes; must be >= 1")));
  EXPECT_THAT([] { solvers::IncrementalLocalizerOptions{.degenerate_condition = 2}.Validate(); },
              ::testing::ThrowsMessage<core::InvalidOptions>(
                  HasSubstr("localizer: degenerate_condition = 2; must be in [0, 1]")));
  EXPECT_THROW(solvers::LocalizerModeFromString("grid"), core::InvalidOptions);
}

TEST(TrajectoryFile, RoundTripsPosesAndTimes) {
  const std::vector<experiments::io::TrajectoryPose> trajectory = {
      {0.5, core::Pose2(1.0, -2.0, 0.25)}, {0.75, core::Pose2(1.125, -2.5, -3.0)}};
  const std::string path = TempPath("round_trip.traj");
  experiments::io::WriteTrajectory(path, trajectory);
  const auto read = experiments::io::ReadTrajectory(path);
  ASSERT_EQ(read.size(), 2u);
  EXPECT_DOUBLE_EQ(read[1].time_seconds, 0.75);
  EXPECT_TRUE(read[1].pose.IsApprox(trajectory[1].pose, 1e-9, 1e-9));
}

TEST(TrajectoryFile, NamesFileLineAndTheMissingColumn) {
  const std::string path = TempPath("missing.traj");
  std::ofstream(path) << "# header\n0 1 2 3\n1 2 3\n";
  EXPECT_THAT([&] { experiments::io::ReadTrajectory(path); },
              ::testing::ThrowsMessage<core::DataError>(
                  HasSubstr(path + ":3: missing column 4 (theta_radians)")));
  std::ofstream(path) << "0 1 2 x\n";
  EXPECT_THAT([&] { experiments::io::ReadTrajectory(path); },
              ::testing::ThrowsMessage<core::DataError>(HasSubstr(":1: column 4")));
}

}  // namespace
}  // namespace omnilrf
