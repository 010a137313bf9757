// The incremental localiser on the Intel log against the relations of Kümmerle et al. 2009
// (the bar: no loop closure, mean translational error <= 0.15 m; published scan
// matching 0.220 m). Needs ../shared/data; a few seconds.
#include <gtest/gtest.h>

#include <iostream>

#include "experiments/io/carmen_log.h"
#include "experiments/io/relations.h"
#include "experiments/metrics/relations.h"
#include "experiments/pipelines/localize_log.h"
#include "tests/support/test_support.h"

namespace omnilrf {
namespace {

TEST(IncrementalLocalizerOnIntel, DefaultCeresBeatsPublishedScanMatchingOnTheRelations) {
  OMNILRF_SKIP_WITHOUT_REAL_DATA("carmen");
  OMNILRF_SKIP_WITHOUT_REAL_DATA("relations");
  const auto log_path = testing::RealDataDir() / "carmen" / "intel-corrected.log.gz";
  const experiments::io::CarmenLog log = experiments::io::ReadCarmenLog(log_path.string());
  const auto run = pipelines::LocalizeLog(log, "ceres", "", {});
  std::vector<experiments::metrics::TimedPose> trajectory;
  for (const auto& p : run.trajectory) trajectory.push_back({p.time_seconds, p.pose});
  const experiments::metrics::RelationPoseLookup lookup(trajectory, log.odometry_track);
  const auto relations = experiments::io::ReadRelations(
      (testing::RealDataDir() / "relations" / "intel.relations").string());
  const auto errors = experiments::metrics::EvaluateRelations(
      lookup, relations,
      {.time_offset_seconds = *experiments::metrics::KnownLogTimeOffsetSeconds(log_path.string())});
  std::cout << "intel, ceres: " << errors.BriefReport() << "\n";
  EXPECT_EQ(errors.count, 2984u);
  EXPECT_LE(errors.translation_mean_meters, 0.15);
}

}  // namespace
}  // namespace omnilrf
