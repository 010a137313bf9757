// Relation-based trajectory error of Kümmerle et al. 2009, "On measuring the accuracy of SLAM
// algorithms" (Autonomous Robots 27(4)), in the planar form of ../shared/data/README.md.
// For each relation (t1, t2, Δ): δ = (T(t1)⁻¹ T(t2)) ⊖ Δ; the report is mean ± std of |δ_xy|
// (meters) and |δ_yaw| (degrees) over all relations ("absolute" errors), and of their squares.
// T(t) is read from the trajectory poses around t, each moved along the raw odometry from its
// scan's time to t: T_k ∘ odo(t_k)⁻¹ ∘ odo(t) (RelationInterpolation below: the nearest pose, or
// both neighbours blended, the default). Standard deviations are population deviations (divide
// by N).
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "experiments/io/carmen_log.h"
#include "experiments/io/relations.h"
#include "models/core/pose2.h"

namespace omnilrf::experiments::metrics {

struct TimedPose {
  double time_seconds = 0.0;
  core::Pose2 pose;
};

struct RelationErrorOptions {
  // Added to every trajectory and odometry time to reach the relations' clock (the logs in
  // ../shared/data start near zero; see KnownLogTimeOffsetSeconds).
  double time_offset_seconds = 0.0;
};

struct RelationErrors {
  size_t count = 0;
  double translation_mean_meters = 0.0;
  double translation_std_meters = 0.0;
  double rotation_mean_degrees = 0.0;
  double rotation_std_degrees = 0.0;
  double squared_translation_mean_meters2 = 0.0;
  double squared_translation_std_meters2 = 0.0;
  double squared_rotation_mean_degrees2 = 0.0;
  double squared_rotation_std_degrees2 = 0.0;
  // Per relation, in the relations' order.
  std::vector<double> translation_errors_meters;
  std::vector<double> rotation_errors_degrees;
  // Relation end points outside the odometry's time span (their odometry is held at the end).
  size_t endpoints_outside_odometry = 0;

  // "0.068 ± 0.077 m / 2.42 ± 2.69° over 2984 relations".
  std::string BriefReport() const;
};

// How T(t) is read between two trajectory poses.
enum class RelationInterpolation {
  // The nearest pose moved along the raw odometry (the rule above, as on the full logs, where the
  // nearest scan is milliseconds away).
  kNearest,
  // Both neighbours a (before t) and b (after) moved along the raw odometry to t, P_a and P_b,
  // blended by the time fraction w = (t − t_a)/(t_b − t_a): P_a ∘ (w · (P_a⁻¹ P_b)), component
  // by component. The odometry's error over the gap is then shared out as the trajectory's two
  // poses say, instead of being carried whole from one side: on logs thinned to a scan every
  // ~0.5 s it tells how much of a relation error is the gap's (the full logs' published rows
  // have no gap). Outside the trajectory's span it is kNearest. The default: it uses both poses
  // the trajectory has around t where kNearest uses one, so it is the closer estimate of what the
  // relation error would be at a scan at t, and as the gap shrinks the two agree.
  kBracket,
};
// "nearest", "bracket".
const char* ToString(RelationInterpolation interpolation);
// Throws core::InvalidOptions for another name.
RelationInterpolation RelationInterpolationFromString(std::string_view name);

// T(t) as described above. `trajectory` need not be sorted; with an empty `odometry` the nearest
// trajectory pose is returned unmoved. Throws core::InvalidInput for an empty trajectory.
class RelationPoseLookup {
 public:
  RelationPoseLookup(std::span<const TimedPose> trajectory, io::OdometryTrack odometry,
                     RelationInterpolation interpolation = RelationInterpolation::kBracket);
  core::Pose2 At(double time_seconds) const;
  const io::OdometryTrack& odometry() const { return odometry_; }

 private:
  // `pose` moved along the odometry from `from` to `to` (seconds).
  core::Pose2 Carry(const core::Pose2& pose, double from, double to) const;

  std::vector<TimedPose> sorted_;
  io::OdometryTrack odometry_;
  RelationInterpolation interpolation_;
};

RelationErrors EvaluateRelations(const RelationPoseLookup& lookup,
                                 std::span<const io::Relation> relations,
                                 const RelationErrorOptions& options = {});

// The reported (for the corrected logs: reference) poses of a log's scans at their times.
std::vector<TimedPose> ReportedTrajectory(const io::CarmenLog& log);

// Time offsets of the benchmark logs in ../shared/data, by file name: a name starting with
// "intel" → +976052857.33753 s (exact), "aces" → +70.14 s, "fr079" or "freiburg-079" → +1211.38 s
// (both fitted). Unknown names give nullopt. Only the file name of `path` is looked at.
std::optional<double> KnownLogTimeOffsetSeconds(std::string_view path);

}  // namespace omnilrf::experiments::metrics
