// Unit tests of the relation-based trajectory error (experiments/metrics/relations.h).
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "experiments/metrics/relations.h"
#include "models/core/angles.h"
#include "models/core/error.h"

namespace omnilrf::experiments::metrics {
namespace {

io::OdometryTrack Track(const std::vector<std::pair<double, core::Pose2>>& samples) {
  std::vector<io::CarmenOdometryRecord> records;
  for (const auto& [t, pose] : samples) {
    records.push_back({.pose = pose, .timestamp_seconds = t});
  }
  return io::OdometryTrack(records);
}

TEST(OdometryTrack, InterpolatesAlongTheShorterArcAndHoldsTheEnds) {
  const io::OdometryTrack track = Track({{1.0, core::Pose2(0, 0, 3.0)},
                                         {3.0, core::Pose2(2, 4, -3.0)},
                                         {2.0, core::Pose2(1, 2, 3.1)}});  // out of order
  EXPECT_TRUE(track.At(1.5).IsApprox(core::Pose2(0.5, 1, 3.05), 1e-12, 1e-12));
  // 3.1 → -3.0 crosses ±π: halfway is π + 0.0916 ≈ wrapped to -π + 0.0916... along the short arc.
  const double half = core::NormalizeAngle(3.1 + 0.5 * core::AngleDifference(-3.0, 3.1));
  EXPECT_TRUE(track.At(2.5).IsApprox(core::Pose2(1.5, 3, half), 1e-12, 1e-12));
  EXPECT_TRUE(track.At(0.0).IsApprox(core::Pose2(0, 0, 3.0)));
  EXPECT_TRUE(track.At(9.0).IsApprox(core::Pose2(2, 4, -3.0)));
  EXPECT_TRUE(track.Covers(2.0));
  EXPECT_FALSE(track.Covers(3.5));
}

TEST(OdometryTrack, SortsByTimeAndDropsRecordsFarBehindTheClock) {
  const io::OdometryTrack track = Track({{97.0, core::Pose2(0, 0, 0)},
                                         {98.8, core::Pose2(3, 0, 0)},  // written early
                                         {98.0, core::Pose2(2, 0, 0)},
                                         {1e-42, core::Pose2(9, 9, 0)},  // corrupt clock
                                         {99.0, core::Pose2(4, 0, 0)},
                                         {99.0, core::Pose2(5, 0, 0)}});  // same time: kept
  EXPECT_EQ(track.size(), 5u);
  EXPECT_EQ(track.dropped(), 1u);
  EXPECT_TRUE(track.At(98.4).IsApprox(core::Pose2(2.5, 0, 0)));
  EXPECT_TRUE(track.At(99.0).IsApprox(core::Pose2(4, 0, 0)));  // the first at that time
  EXPECT_TRUE(track.At(99.5).IsApprox(core::Pose2(5, 0, 0)));
  EXPECT_DOUBLE_EQ(track.begin_time_seconds(), 97.0);
}

TEST(RelationPoseLookup, MovesTheNearestPoseAlongOdometry) {
  // The trajectory is the odometry rotated by 90° and shifted: relative motions agree.
  const core::Pose2 frame(5, -1, core::kPi / 2);
  const io::OdometryTrack track =
      Track({{0.0, core::Pose2(0, 0, 0)}, {10.0, core::Pose2(10, 0, 1.0)}});
  const std::vector<TimedPose> trajectory = {{2.0, frame * track.At(2.0)},
                                             {8.0, frame * track.At(8.0)}};
  const RelationPoseLookup lookup(trajectory, track, RelationInterpolation::kNearest);
  for (const double t : {0.5, 3.0, 5.5, 9.0}) {
    EXPECT_TRUE(lookup.At(t).IsApprox(frame * track.At(t), 1e-9, 1e-9)) << t;
  }
  EXPECT_THROW(RelationPoseLookup({}, track), core::InvalidInput);
}

TEST(RelationPoseLookup, BracketSharesTheOdometrysErrorOverTheGapBetweenItsNeighbours) {
  // Odometry drives straight along x at 1 m/s; the trajectory says the robot also slid 0.2 m in
  // y and turned 0.1 rad between its poses at t = 2 and t = 4 that the odometry did not see.
  const io::OdometryTrack track =
      Track({{0.0, core::Pose2(0, 0, 0)}, {10.0, core::Pose2(10, 0, 0)}});
  const std::vector<TimedPose> trajectory = {{2.0, core::Pose2(2, 0, 0)},
                                             {4.0, core::Pose2(4, 0.2, 0.1)}};
  const RelationPoseLookup nearest(trajectory, track, RelationInterpolation::kNearest);
  const RelationPoseLookup bracket(trajectory, track, RelationInterpolation::kBracket);
  // Nearest: t = 2.9 is carried from t = 2 alone, none of the slide.
  EXPECT_TRUE(nearest.At(2.9).IsApprox(core::Pose2(2.9, 0, 0), 1e-9, 1e-9));
  // Bracket at a quarter of the gap: a quarter of the disagreement between the two poses carried
  // to t = 2.5 (from a: (2.5, 0, 0); from b: (4, 0.2, 0.1) moved 1.5 m back along its heading).
  const core::Pose2 from_a(2.5, 0, 0);
  const core::Pose2 from_b = core::Pose2(4, 0.2, 0.1) * core::Pose2(-1.5, 0, 0);
  const core::Pose2 d = core::Pose2::Between(from_a, from_b);
  EXPECT_TRUE(bracket.At(2.5).IsApprox(
      from_a * core::Pose2(0.25 * d.x(), 0.25 * d.y(), 0.25 * d.theta()), 1e-9, 1e-9));
  // At the poses' own times both rules give the poses; outside the span, bracket is nearest.
  for (const double t : {2.0, 4.0, 1.0, 7.0}) {
    EXPECT_TRUE(bracket.At(t).IsApprox(nearest.At(t), 1e-9, 1e-9)) << t;
  }
  EXPECT_EQ(RelationInterpolationFromString("bracket"), RelationInterpolation::kBracket);
  EXPECT_STREQ(ToString(RelationInterpolation::kNearest), "nearest");
  EXPECT_THROW(RelationInterpolationFromString("linear"), core::InvalidOptions);
}

TEST(EvaluateRelations, IsZeroForExactRelationsAndMeasuresAKnownError) {
  const io::OdometryTrack track =
      Track({{0.0, core::Pose2(0, 0, 0)}, {10.0, core::Pose2(10, 0, 0)}});
  const std::vector<TimedPose> trajectory = {{0.0, core::Pose2()}, {10.0, core::Pose2(10, 0, 0)}};
  const RelationPoseLookup lookup(trajectory, track);
  const double offset = 1000.0;
  std::vector<io::Relation> relations = {
      {.t1_seconds = 1000.0, .t2_seconds = 1004.0, .pose = core::Pose2(4, 0, 0)},
      {.t1_seconds = 1002.0, .t2_seconds = 1003.0, .pose = core::Pose2(1, 0, 0)}};
  RelationErrors exact = EvaluateRelations(lookup, relations, {.time_offset_seconds = offset});
  EXPECT_EQ(exact.count, 2u);
  EXPECT_NEAR(exact.translation_mean_meters, 0.0, 1e-12);
  EXPECT_NEAR(exact.rotation_mean_degrees, 0.0, 1e-12);
  EXPECT_EQ(exact.endpoints_outside_odometry, 0u);

  // A relation claiming 0.3 m further and 2° of turn: errors 0.3 m and 2°, and 0.1 m / 0°.
  relations[0].pose = core::Pose2(4.3, 0, core::DegreesToRadians(2.0));
  relations[1].pose = core::Pose2(1, 0.1, 0);
  const RelationErrors errors =
      EvaluateRelations(lookup, relations, {.time_offset_seconds = offset});
  ASSERT_EQ(errors.translation_errors_meters.size(), 2u);
  EXPECT_NEAR(errors.translation_errors_meters[0], 0.3, 1e-9);
  EXPECT_NEAR(errors.rotation_errors_degrees[0], 2.0, 1e-9);
  EXPECT_NEAR(errors.translation_mean_meters, 0.2, 1e-9);
  EXPECT_NEAR(errors.translation_std_meters, 0.1, 1e-9);  // population deviation
  EXPECT_NEAR(errors.squared_translation_mean_meters2, (0.09 + 0.01) / 2, 1e-9);
  EXPECT_NE(errors.BriefReport().find("over 2 relations"), std::string::npos);
}

TEST(KnownLogTimeOffsetSeconds, KnowsTheBenchmarkLogsByFileName) {
  EXPECT_DOUBLE_EQ(*KnownLogTimeOffsetSeconds("/x/carmen/intel-corrected.log.gz"), 976052857.33753);
  EXPECT_DOUBLE_EQ(*KnownLogTimeOffsetSeconds("aces.relations"), 70.14);
  EXPECT_DOUBLE_EQ(*KnownLogTimeOffsetSeconds("freiburg-079-corrected.log.gz"), 1211.38);
  EXPECT_DOUBLE_EQ(*KnownLogTimeOffsetSeconds("fr079.relations"), 1211.38);
  EXPECT_FALSE(KnownLogTimeOffsetSeconds("/data/intel/other.log").has_value());
}

}  // namespace
}  // namespace omnilrf::experiments::metrics
