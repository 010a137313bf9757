// Degenerate but valid data (issue "Reliability", item 4): logs that hold nothing to match —
// every beam a no-return, a featureless corridor, a robot standing still, a single scan — run
// through the commands without a crash, and the result says what happened.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "experiments/io/trajectory.h"
#include "tests/support/test_support.h"

namespace {

namespace fs = std::filesystem;
using omnilrf::testing::CliRun;
using omnilrf::testing::RunOmnilrf;
using omnilrf::testing::ScratchDir;
using ::testing::HasSubstr;

std::string Log(const std::string& name) {
  return (fs::path(OMNILRF_SOURCE_DIR) / "tests" / "bad_inputs" / "degenerate" / name).string();
}

// Runs `localize` on the log and returns its stdout; the trajectory must hold `poses` poses.
std::string Localize(const std::string& name, size_t poses) {
  const fs::path dir = ScratchDir("degenerate_" + name);
  const std::string out = (dir / "trajectory.txt").string();
  const CliRun run = RunOmnilrf("localize --log '" + Log(name) + "' --out '" + out + "'", dir);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(omnilrf::experiments::io::ReadTrajectory(out).size(), poses);
  return run.out;
}

TEST(DegenerateData, EveryBeamNoReturnFallsBackToOdometryAndSaysSo) {
  EXPECT_THAT(Localize("all_noreturn.log", 5), HasSubstr("4 odometry fallbacks"));
}

TEST(DegenerateData, FeaturelessCorridorIsReportedDegenerate) {
  EXPECT_THAT(Localize("corridor.log", 5), HasSubstr("4 degenerate"));
}

TEST(DegenerateData, RobotStandingStillStaysPut) {
  const fs::path dir = ScratchDir("degenerate_still");
  const std::string out = (dir / "trajectory.txt").string();
  const CliRun run =
      RunOmnilrf("localize --log '" + Log("identical.log") + "' --out '" + out + "'", dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  // Within a few millimetres: the reference is simplified into segments within 1 cm of its
  // points, so the objective's minimum for identical scans sits ~1 mm from the identity; every
  // scan matches the same keyframe, so this does not accumulate.
  for (const auto& p : omnilrf::experiments::io::ReadTrajectory(out)) {
    EXPECT_NEAR(p.pose.x(), 0.0, 5e-3);
    EXPECT_NEAR(p.pose.y(), 0.0, 5e-3);
    EXPECT_NEAR(p.pose.theta(), 0.0, 5e-3);
  }
}

TEST(DegenerateData, OneScanLocalizesAndMapsButHasNoPairToMatch) {
  Localize("one_scan.log", 1);
  const fs::path dir = ScratchDir("degenerate_one_scan");
  const CliRun map = RunOmnilrf("map --log '" + Log("one_scan.log") + "' --out '" +
                                    (dir / "map.png").string() + "' --poses reference",
                                dir);
  EXPECT_EQ(map.exit_code, 0) << map.err;
  EXPECT_TRUE(fs::exists(dir / "map.png"));
  const CliRun basin = RunOmnilrf("match basin --log '" + Log("one_scan.log") + "'", dir);
  EXPECT_EQ(basin.exit_code, 2);
  EXPECT_THAT(basin.err, HasSubstr("fewer than two laser scans: no pair to match"));
}

TEST(DegenerateData, BasinOnNothingToMatchCountsFailuresInsteadOfAborting) {
  const fs::path dir = ScratchDir("degenerate_basin");
  const CliRun run = RunOmnilrf("match basin --log '" + Log("all_noreturn.log") +
                                    "' --solver icp-line --max-pairs 2 --json '" +
                                    (dir / "basin.json").string() + "'",
                                dir);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("matches failed with an error"));
  EXPECT_TRUE(fs::exists(dir / "basin.json"));
}

}  // namespace
