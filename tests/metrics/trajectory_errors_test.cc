// Unit tests of APE, RPE, the time association and the SE(2) alignment
// (experiments/metrics/trajectory_errors.h), against hand computations.
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "experiments/metrics/trajectory_errors.h"
#include "models/core/angles.h"
#include "models/core/error.h"

namespace omnilrf::experiments::metrics {
namespace {

using io::TrajectoryPose;

// A curving path, one pose every 0.1 s.
std::vector<TrajectoryPose> Curve(int count = 40) {
  std::vector<TrajectoryPose> poses;
  core::Pose2 pose;
  for (int k = 0; k < count; ++k) {
    poses.push_back({0.1 * k, pose});
    pose *= core::Pose2(0.3, 0.0, 0.05 + 0.01 * std::sin(k));
  }
  return poses;
}

std::vector<PosePair> SelfPairs(const std::vector<TrajectoryPose>& reference,
                                const core::Pose2& motion) {
  std::vector<TrajectoryPose> estimate = reference;
  for (TrajectoryPose& p : estimate) p.pose = motion * p.pose;
  return AssociatePoses(reference, estimate);
}

TEST(ComputeErrorStatistics, MatchesEvosDefinitions) {
  const std::vector<double> values = {4.0, 1.0, 3.0, 2.0};
  const ErrorStatistics s = ComputeErrorStatistics(values);
  EXPECT_EQ(s.count, 4u);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(30.0 / 4.0));
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(1.25));
  EXPECT_EQ(s.min, 1.0);
  EXPECT_EQ(s.max, 4.0);
  const std::vector<double> odd = {5.0, 1.0, 2.0};
  EXPECT_EQ(ComputeErrorStatistics(odd).median, 2.0);
  EXPECT_EQ(ComputeErrorStatistics({}).count, 0u);
}

TEST(ComputeApe, IsZeroForATrajectoryAgainstItself) {
  const auto pairs = SelfPairs(Curve(), core::Pose2());
  ASSERT_EQ(pairs.size(), 40u);
  for (const TrajectoryAlignment alignment :
       {TrajectoryAlignment::kNone, TrajectoryAlignment::kSe2}) {
    const TrajectoryErrors errors = ComputeApe(pairs, alignment);
    EXPECT_EQ(errors.translation_meters.count, 40u);
    EXPECT_NEAR(errors.translation_meters.max, 0.0, 1e-12);
    EXPECT_NEAR(errors.rotation_degrees.max, 0.0, 1e-12);
  }
}

TEST(ComputeApe, IsZeroForARigidlyMovedCopyOnlyAfterAlignment) {
  const core::Pose2 motion(1.0, -2.0, 0.3);
  const auto pairs = SelfPairs(Curve(), motion);
  const TrajectoryErrors aligned = ComputeApe(pairs, TrajectoryAlignment::kSe2);
  EXPECT_NEAR(aligned.translation_meters.max, 0.0, 1e-9);
  EXPECT_NEAR(aligned.rotation_degrees.max, 0.0, 1e-9);
  EXPECT_TRUE(aligned.alignment_pose.IsApprox(motion.Inverse(), 1e-9, 1e-9));

  const TrajectoryErrors raw = ComputeApe(pairs, TrajectoryAlignment::kNone);
  for (size_t k = 0; k < pairs.size(); ++k) {
    const Eigen::Vector2d p = pairs[k].reference.translation();
    EXPECT_NEAR(raw.translation_errors_meters[k], (motion.TransformPoint(p) - p).norm(), 1e-12);
    EXPECT_NEAR(raw.rotation_errors_degrees[k], core::RadiansToDegrees(0.3), 1e-9);
  }
  // A pure offset: every error is the offset.
  const TrajectoryErrors offset =
      ComputeApe(SelfPairs(Curve(), core::Pose2(0.5, 0.0, 0.0)), TrajectoryAlignment::kNone);
  EXPECT_NEAR(offset.translation_meters.min, 0.5, 1e-12);
  EXPECT_NEAR(offset.translation_meters.max, 0.5, 1e-12);
  EXPECT_NEAR(offset.translation_meters.rmse, 0.5, 1e-12);
  EXPECT_NEAR(offset.translation_meters.std, 0.0, 1e-12);
}

TEST(ComputeApe, EqualsAHandComputationOnTwoPoses) {
  // Reference (0,0) → (1,0); estimate (0,0.1) → (1,-0.1). The alignment turns the estimate by
  // atan2(0.1, 0.5) about the common centroid (0.5, 0), which puts both estimate points on the
  // x axis at ±√0.26: each is √0.26 − 0.5 m off, and turned by atan2(0.1, 0.5).
  const std::vector<PosePair> pairs = {{0, 0, core::Pose2(0, 0, 0), core::Pose2(0, 0.1, 0)},
                                       {1, 1, core::Pose2(1, 0, 0), core::Pose2(1, -0.1, 0)}};
  const TrajectoryErrors errors = ComputeApe(pairs, TrajectoryAlignment::kSe2);
  const double angle = std::atan2(0.1, 0.5);
  EXPECT_NEAR(errors.alignment_pose.theta(), angle, 1e-12);
  for (int k = 0; k < 2; ++k) {
    EXPECT_NEAR(errors.translation_errors_meters[k], std::sqrt(0.26) - 0.5, 1e-12);
    EXPECT_NEAR(errors.rotation_errors_degrees[k], core::RadiansToDegrees(angle), 1e-12);
  }
  const TrajectoryErrors raw = ComputeApe(pairs);
  EXPECT_NEAR(raw.translation_meters.rmse, 0.1, 1e-12);
  EXPECT_NEAR(raw.rotation_degrees.max, 0.0, 1e-12);
}

// Reference: 1 m steps along x. Estimate: 1.1 m steps turning 1° each.
std::vector<PosePair> Drift(int count) {
  std::vector<PosePair> pairs;
  core::Pose2 estimate;
  for (int k = 0; k < count; ++k) {
    pairs.push_back({1.0 * k, 1.0 * k, core::Pose2(k, 0, 0), estimate});
    estimate *= core::Pose2(1.1, 0.0, core::DegreesToRadians(1.0));
  }
  return pairs;
}

TEST(ComputeRpe, MeasuresAKnownDriftPerFrame) {
  // (r_i⁻¹ r_{i+1})⁻¹ (e_i⁻¹ e_{i+1}) = (1,0,0)⁻¹ (1.1,0,1°) = (0.1, 0, 1°).
  const TrajectoryErrors errors = ComputeRpe(Drift(11));
  EXPECT_EQ(errors.translation_meters.count, 10u);
  EXPECT_NEAR(errors.translation_meters.min, 0.1, 1e-12);
  EXPECT_NEAR(errors.translation_meters.max, 0.1, 1e-12);
  EXPECT_NEAR(errors.rotation_degrees.rmse, 1.0, 1e-9);
  // Alignment cancels.
  const TrajectoryErrors aligned = ComputeRpe(Drift(11), {.alignment = TrajectoryAlignment::kSe2});
  EXPECT_NEAR(aligned.translation_meters.rmse, 0.1, 1e-9);
}

TEST(ComputeRpe, ChainsPairsByFramesOrByMetresOfReferencePath) {
  const std::vector<PosePair> drift = Drift(11);
  // Two frames: (0,2), (2,4), ..., (8,10); e_i⁻¹ e_{i+2} = (1.1 + 1.1 cos 1°, 1.1 sin 1°, 2°).
  const TrajectoryErrors two = ComputeRpe(drift, {.delta = 2});
  ASSERT_EQ(two.index_pairs.size(), 5u);
  EXPECT_EQ(two.index_pairs[1], (std::pair<size_t, size_t>(2, 4)));
  const double one = core::DegreesToRadians(1.0);
  const double expected = std::hypot(1.1 + 1.1 * std::cos(one) - 2.0, 1.1 * std::sin(one));
  EXPECT_NEAR(two.translation_meters.mean, expected, 1e-12);
  EXPECT_NEAR(two.rotation_degrees.mean, 2.0, 1e-9);
  // 2.5 m of reference path: the first pose at least 2.5 m on is 3 frames later.
  const auto metres = RpeIndexPairs(drift, {.delta = 2.5, .delta_unit = RpeDeltaUnit::kMeters});
  ASSERT_EQ(metres.size(), 3u);
  EXPECT_EQ(metres[2], (std::pair<size_t, size_t>(6, 9)));
  EXPECT_EQ(RpeIndexPairs(drift, {.delta = 2, .all_pairs = true}).size(), 9u);
  EXPECT_EQ(
      RpeIndexPairs(drift, {.delta = 3.0, .delta_unit = RpeDeltaUnit::kMeters, .all_pairs = true})
          .size(),
      8u);
}

TEST(AssociatePoses, PairsNearestWithinTheToleranceFromTheShorterSide) {
  std::vector<TrajectoryPose> reference;
  for (int k = 0; k < 10; ++k) reference.push_back({0.25 * k, core::Pose2(k, 0, 0)});
  // Out of order, one 5 ms late, one 20 ms late (dropped at 10 ms), one on an exact tie between
  // 1.25 and 1.5.
  const std::vector<TrajectoryPose> estimate = {{0.755, core::Pose2(3, 1, 0)},
                                                {0.25, core::Pose2(1, 1, 0)},
                                                {1.77, core::Pose2(7, 1, 0)},
                                                {1.375, core::Pose2(5, 1, 0)}};
  const auto pairs = AssociatePoses(reference, estimate);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].reference_time_seconds, 0.25);
  EXPECT_EQ(pairs[1].reference_time_seconds, 0.75);
  EXPECT_EQ(pairs[1].estimate_time_seconds, 0.755);
  EXPECT_TRUE(pairs[1].estimate.IsApprox(core::Pose2(3, 1, 0)));
  const auto wide = AssociatePoses(reference, estimate, {.max_time_difference_seconds = 0.2});
  ASSERT_EQ(wide.size(), 4u);
  EXPECT_EQ(wide[2].reference_time_seconds, 1.25);  // the earlier on a tie
  EXPECT_EQ(AssociatePoses(reference, estimate, {.max_time_difference_seconds = 0.0}).size(), 1u);
  // Shifting the estimate's clock by 1 s pairs nothing, unless the offset undoes it.
  std::vector<TrajectoryPose> late = reference;
  for (TrajectoryPose& p : late) p.time_seconds += 1.1;
  EXPECT_TRUE(AssociatePoses(reference, late).empty());
  EXPECT_EQ(AssociatePoses(reference, late, {.estimate_time_offset_seconds = -1.1}).size(), 10u);
  // The longer estimate: each reference pose finds its nearest estimate pose.
  std::vector<TrajectoryPose> dense;
  for (int k = 0; k < 300; ++k) dense.push_back({0.01 * k + 0.001, core::Pose2()});
  EXPECT_EQ(AssociatePoses(reference, dense).size(), 10u);
}

TEST(TrajectoryErrors, RefuseWhatTheyCannotMeasure) {
  const std::vector<PosePair> one = {{0, 0, core::Pose2(), core::Pose2()}};
  EXPECT_THROW(AlignSe2(one), core::InvalidInput);
  EXPECT_THROW(ComputeApe(one, TrajectoryAlignment::kSe2), core::InvalidInput);
  EXPECT_THROW(ComputeApe({}), core::InvalidInput);
  EXPECT_THROW(ComputeRpe(one), core::InvalidInput);
  EXPECT_THROW(ComputeRpe(Drift(3), {.delta = 0}), core::InvalidOptions);
  EXPECT_THROW(ComputeRpe(Drift(3), {.delta = 1.5}), core::InvalidOptions);
  EXPECT_THROW(ComputeRpe(Drift(3), {.delta = -1, .delta_unit = RpeDeltaUnit::kMeters}),
               core::InvalidOptions);
  EXPECT_THROW(ComputeRpe(Drift(3), {.delta = 10, .delta_unit = RpeDeltaUnit::kMeters}),
               core::InvalidInput);
  EXPECT_THROW(AssociatePoses({}, {}, {.max_time_difference_seconds = -1}), core::InvalidOptions);
  EXPECT_EQ(TrajectoryAlignmentFromString("se2"), TrajectoryAlignment::kSe2);
  EXPECT_FALSE(TrajectoryAlignmentFromString("sim3").has_value());
  EXPECT_EQ(RpeDeltaUnitFromString("m"), RpeDeltaUnit::kMeters);
}

}  // namespace
}  // namespace omnilrf::experiments::metrics
