// The incremental localiser on the Intel log against the relations of Kümmerle et al. 2009
// (the bar: no loop closure, mean translational error <= 0.15 m; published scan
// matching 0.220 m). Needs ../shared/data; a few seconds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>

#include "experiments/io/carmen_log.h"
#include "experiments/io/relations.h"
#include "experiments/metrics/relations.h"
#include "experiments/pipelines/localize_log.h"
#include "models/core/angles.h"
#include "models/world/robot.h"
#include "solvers/loop_closing_localizer.h"
#include "tests/support/test_support.h"

namespace omnilrf {
namespace {

// The relation errors of `poses` (one per scan of `log`) on intel's relations.
experiments::metrics::RelationErrors IntelErrors(const experiments::io::CarmenLog& log,
                                                 const std::vector<core::Pose2>& poses) {
  std::vector<experiments::metrics::TimedPose> trajectory;
  for (size_t k = 0; k < poses.size(); ++k)
    trajectory.push_back({log.scans[k].scan.time, poses[k]});
  const experiments::metrics::RelationPoseLookup lookup(trajectory, log.odometry_track);
  const auto relations = experiments::io::ReadRelations(
      (testing::RealDataDir() / "relations" / "intel.relations").string());
  return experiments::metrics::EvaluateRelations(
      lookup, relations,
      {.time_offset_seconds = *experiments::metrics::KnownLogTimeOffsetSeconds(log.path)});
}

std::vector<core::Pose2> Poses(const pipelines::LocalizationRun& run) {
  std::vector<core::Pose2> poses;
  for (const auto& p : run.trajectory) poses.push_back(p.pose);
  return poses;
}

TEST(IncrementalLocalizerOnIntel, DefaultCeresBeatsPublishedScanMatchingOnTheRelations) {
  OMNILRF_SKIP_WITHOUT_REAL_DATA("carmen");
  OMNILRF_SKIP_WITHOUT_REAL_DATA("relations");
  const auto log_path = testing::RealDataDir() / "carmen" / "intel-corrected.log.gz";
  const experiments::io::CarmenLog log = experiments::io::ReadCarmenLog(log_path.string());
  const auto errors = IntelErrors(log, Poses(pipelines::LocalizeLog(log, "ceres", "", {})));
  std::cout << "intel, ceres: " << errors.BriefReport() << "\n";
  EXPECT_EQ(errors.count, 2984u);
  EXPECT_LE(errors.translation_mean_meters, 0.15);
}

// The mean per-scan error of `odometry`'s increments against the log's corrected poses, in
// degrees of heading.
double MeanStepHeadingErrorDegrees(const experiments::io::CarmenLog& log,
                                   const std::vector<core::Pose2>& odometry) {
  double sum = 0.0;
  for (size_t k = 1; k < log.scans.size(); ++k) {
    const double step = core::Pose2::Between(odometry[k - 1], odometry[k]).theta();
    const double truth =
        core::Pose2::Between(log.scans[k - 1].reported_pose, log.scans[k].reported_pose).theta();
    sum += std::abs(core::AngleDifference(step, truth));
  }
  return core::RadiansToDegrees(sum / static_cast<double>(log.scans.size() - 1));
}

// The same defaults on intel's odometry made to slip (a short wheel base, turn skid, random
// slip), over the first three slip seeds: odometry whose steps err more than the recorded ones;
// the incremental runs' median within the incremental bound (0.08 m), and with loop closure
// (the first seed) within 0.07 m (the recorded odometry's bound is 0.055 m). The median, because a
// single run can still be bent by one plausible-but-wrong match (aces' seeds 3 and 6 give 0.19 m
// and 0.17 m: a slow slide along its corridors and one failed match; issue 16's open item).
TEST(IncrementalLocalizerOnIntel, DefaultsHoldWhenTheOdometrySlips) {
  OMNILRF_SKIP_WITHOUT_REAL_DATA("carmen");
  OMNILRF_SKIP_WITHOUT_REAL_DATA("relations");
  const auto log_path = testing::RealDataDir() / "carmen" / "intel-corrected.log.gz";
  const experiments::io::CarmenLog log = experiments::io::ReadCarmenLog(log_path.string());
  std::vector<core::Pose2> recorded;
  for (const auto& scan : log.scans) recorded.push_back(scan.odometry_pose);
  const double recorded_step = MeanStepHeadingErrorDegrees(log, recorded);
  std::vector<double> incremental;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    SCOPED_TRACE(seed);
    const experiments::io::CarmenLog slipping =
        pipelines::WithSlippingOdometry(log, world::OdometryErrorOptions::SlipperyFloor(), seed);
    std::vector<core::Pose2> slipped;
    for (const auto& scan : slipping.scans) slipped.push_back(scan.odometry_pose);
    const double slipped_step = MeanStepHeadingErrorDegrees(log, slipped);
    const auto alone = IntelErrors(log, Poses(pipelines::LocalizeLog(slipping, "ceres", "", {})));
    std::cout << "intel slip seed " << seed << ": odometry steps err " << recorded_step
              << " deg recorded, " << slipped_step << " deg slipping; ceres "
              << alone.BriefReport();
    EXPECT_GT(slipped_step, 1.2 * recorded_step);
    if (seed == 1) {  // loop closure costs twice the incremental run: one seed
      const auto closed = IntelErrors(
          log,
          Poses(pipelines::LocalizeLog(slipping, "ceres", "", {}, solvers::LoopClosureOptions{})));
      std::cout << "; with loop closure " << closed.BriefReport();
      EXPECT_LE(closed.translation_mean_meters, 0.07);
    }
    std::cout << "\n";
    incremental.push_back(alone.translation_mean_meters);
  }
  std::sort(incremental.begin(), incremental.end());
  EXPECT_LE(incremental[1], 0.08);
}

// Seed 7 of the slipping odometry on intel: a turn predicted about 15° off, from which the local
// matcher converges to a match leaving half its points unmatched that bends the rest of the map.
// The presearch (IncrementalLocalizerOptions::presearch_window_degrees) finds the turn: within the
// incremental bound with it, far outside without.
TEST(IncrementalLocalizerOnIntel, PresearchKeepsATurnPredictedFifteenDegreesOffFromBendingTheMap) {
  OMNILRF_SKIP_WITHOUT_REAL_DATA("carmen");
  OMNILRF_SKIP_WITHOUT_REAL_DATA("relations");
  const auto log_path = testing::RealDataDir() / "carmen" / "intel-corrected.log.gz";
  const experiments::io::CarmenLog slipping =
      pipelines::WithSlippingOdometry(experiments::io::ReadCarmenLog(log_path.string()),
                                      world::OdometryErrorOptions::SlipperyFloor(), 7);
  const experiments::io::CarmenLog log = experiments::io::ReadCarmenLog(log_path.string());
  const pipelines::LocalizationRun with = pipelines::LocalizeLog(slipping, "ceres", "", {});
  EXPECT_GE(with.stats.presearched, 1);
  EXPECT_LE(IntelErrors(log, Poses(with)).translation_mean_meters, 0.08);
  solvers::IncrementalLocalizerOptions off;
  off.presearch_window_degrees = 0.0;
  const pipelines::LocalizationRun without = pipelines::LocalizeLog(slipping, "ceres", "", off);
  EXPECT_EQ(without.stats.presearches, 0);
  EXPECT_GT(IntelErrors(log, Poses(without)).translation_mean_meters, 0.3);
}

}  // namespace
}  // namespace omnilrf
