#include "experiments/metrics/relations.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <utility>

#include "experiments/metrics/trajectory_errors.h"
#include "models/core/angles.h"
#include "models/core/error.h"

namespace omnilrf::experiments::metrics {
namespace {

void MeanAndStd(const std::vector<double>& values, double* mean, double* std_dev) {
  const ErrorStatistics statistics = ComputeErrorStatistics(values);
  *mean = statistics.mean;
  *std_dev = statistics.std;
}

}  // namespace

const char* ToString(RelationInterpolation interpolation) {
  return interpolation == RelationInterpolation::kBracket ? "bracket" : "nearest";
}

RelationInterpolation RelationInterpolationFromString(std::string_view name) {
  if (name == "nearest") return RelationInterpolation::kNearest;
  if (name == "bracket") return RelationInterpolation::kBracket;
  throw core::InvalidOptions("unknown relation interpolation '" + std::string(name) +
                             "' (known: nearest, bracket)");
}

RelationPoseLookup::RelationPoseLookup(std::span<const TimedPose> trajectory,
                                       io::OdometryTrack odometry,
                                       RelationInterpolation interpolation)
    : sorted_(trajectory.begin(), trajectory.end()),
      odometry_(std::move(odometry)),
      interpolation_(interpolation) {
  if (sorted_.empty()) throw core::InvalidInput("RelationPoseLookup: empty trajectory");
  std::stable_sort(sorted_.begin(), sorted_.end(), [](const TimedPose& a, const TimedPose& b) {
    return a.time_seconds < b.time_seconds;
  });
}

core::Pose2 RelationPoseLookup::At(double time_seconds) const {
  const auto after =
      std::lower_bound(sorted_.begin(), sorted_.end(), time_seconds,
                       [](const TimedPose& pose, double t) { return pose.time_seconds < t; });
  auto nearest = after;
  if (after == sorted_.end()) {
    nearest = after - 1;
  } else if (after != sorted_.begin() &&
             time_seconds - (after - 1)->time_seconds <= after->time_seconds - time_seconds) {
    nearest = after - 1;
  }
  if (odometry_.empty()) return nearest->pose;
  if (interpolation_ == RelationInterpolation::kBracket && after != sorted_.end() &&
      after != sorted_.begin() && after->time_seconds > (after - 1)->time_seconds) {
    const TimedPose& a = *(after - 1);
    const TimedPose& b = *after;
    const core::Pose2 from_a = Carry(a.pose, a.time_seconds, time_seconds);
    const core::Pose2 from_b = Carry(b.pose, b.time_seconds, time_seconds);
    const double w = (time_seconds - a.time_seconds) / (b.time_seconds - a.time_seconds);
    const core::Pose2 d = core::Pose2::Between(from_a, from_b);
    return from_a * core::Pose2(w * d.x(), w * d.y(), w * d.theta());
  }
  return Carry(nearest->pose, nearest->time_seconds, time_seconds);
}

core::Pose2 RelationPoseLookup::Carry(const core::Pose2& pose, double from, double to) const {
  return pose * core::Pose2::Between(odometry_.At(from), odometry_.At(to));
}

RelationErrors EvaluateRelations(const RelationPoseLookup& lookup,
                                 std::span<const io::Relation> relations,
                                 const RelationErrorOptions& options) {
  RelationErrors errors;
  errors.count = relations.size();
  errors.translation_errors_meters.reserve(relations.size());
  errors.rotation_errors_degrees.reserve(relations.size());
  for (const io::Relation& relation : relations) {
    const double t1 = relation.t1_seconds - options.time_offset_seconds;
    const double t2 = relation.t2_seconds - options.time_offset_seconds;
    for (const double t : {t1, t2}) {
      if (!lookup.odometry().empty() && !lookup.odometry().Covers(t)) {
        ++errors.endpoints_outside_odometry;
      }
    }
    const core::Pose2 estimate = core::Pose2::Between(lookup.At(t1), lookup.At(t2));
    const core::Pose2 delta = core::Pose2::Between(relation.pose, estimate);  // estimate ⊖ Δ
    errors.translation_errors_meters.push_back(delta.translation().norm());
    errors.rotation_errors_degrees.push_back(core::RadiansToDegrees(std::abs(delta.theta())));
  }
  MeanAndStd(errors.translation_errors_meters, &errors.translation_mean_meters,
             &errors.translation_std_meters);
  MeanAndStd(errors.rotation_errors_degrees, &errors.rotation_mean_degrees,
             &errors.rotation_std_degrees);
  std::vector<double> squares;
  squares.reserve(relations.size());
  for (const double e : errors.translation_errors_meters) squares.push_back(e * e);
  MeanAndStd(squares, &errors.squared_translation_mean_meters2,
             &errors.squared_translation_std_meters2);
  squares.clear();
  for (const double e : errors.rotation_errors_degrees) squares.push_back(e * e);
  MeanAndStd(squares, &errors.squared_rotation_mean_degrees2,
             &errors.squared_rotation_std_degrees2);
  return errors;
}

std::string RelationErrors::BriefReport() const {
  std::ostringstream out;
  out << std::fixed << std::setprecision(3) << translation_mean_meters << " ± "
      << translation_std_meters << " m / " << std::setprecision(2) << rotation_mean_degrees << " ± "
      << rotation_std_degrees << "° over " << count << " relations";
  return out.str();
}

std::vector<TimedPose> ReportedTrajectory(const io::CarmenLog& log) {
  std::vector<TimedPose> trajectory;
  trajectory.reserve(log.scans.size());
  for (const io::CarmenLaserRecord& record : log.scans) {
    trajectory.push_back({.time_seconds = record.timestamp_seconds, .pose = record.reported_pose});
  }
  return trajectory;
}

std::optional<double> KnownLogTimeOffsetSeconds(std::string_view path) {
  const std::string name = std::filesystem::path(path).filename().string();
  const auto starts = [&name](std::string_view prefix) { return name.starts_with(prefix); };
  if (starts("intel")) return 976052857.33753;
  if (starts("aces")) return 70.14;
  if (starts("fr079") || starts("freiburg-079")) return 1211.38;
  return std::nullopt;
}

}  // namespace omnilrf::experiments::metrics
