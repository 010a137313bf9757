#include "experiments/metrics/trajectory_errors.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "experiments/io/line_reader.h"
#include "models/core/angles.h"
#include "models/core/error.h"

namespace omnilrf::experiments::metrics {
namespace {

std::vector<io::TrajectoryPose> SortedByTime(std::span<const io::TrajectoryPose> poses) {
  std::vector<io::TrajectoryPose> sorted(poses.begin(), poses.end());
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const io::TrajectoryPose& a, const io::TrajectoryPose& b) {
                     return a.time_seconds < b.time_seconds;
                   });
  return sorted;
}

// Index of the pose of `sorted` nearest to `time` (the earlier on a tie); `sorted` not empty.
size_t Nearest(const std::vector<io::TrajectoryPose>& sorted, double offset, double time) {
  const auto after = std::lower_bound(
      sorted.begin(), sorted.end(), time,
      [&](const io::TrajectoryPose& p, double t) { return p.time_seconds + offset < t; });
  if (after == sorted.begin()) return 0;
  if (after == sorted.end()) return sorted.size() - 1;
  const double before_gap = time - ((after - 1)->time_seconds + offset);
  const double after_gap = (after->time_seconds + offset) - time;
  return static_cast<size_t>(after - sorted.begin()) - (before_gap <= after_gap ? 1 : 0);
}

void AddError(const core::Pose2& error, size_t i, size_t j, TrajectoryErrors* errors) {
  errors->index_pairs.emplace_back(i, j);
  errors->translation_errors_meters.push_back(error.translation().norm());
  errors->rotation_errors_degrees.push_back(core::RadiansToDegrees(std::abs(error.theta())));
}

void Summarise(TrajectoryErrors* errors) {
  errors->translation_meters = ComputeErrorStatistics(errors->translation_errors_meters);
  errors->rotation_degrees = ComputeErrorStatistics(errors->rotation_errors_degrees);
}

// The estimate poses of `pairs` moved by the alignment (identity for kNone).
std::vector<core::Pose2> AlignedEstimates(std::span<const PosePair> pairs,
                                          TrajectoryAlignment alignment, core::Pose2* applied) {
  *applied = alignment == TrajectoryAlignment::kSe2 ? AlignSe2(pairs) : core::Pose2::Identity();
  std::vector<core::Pose2> estimates;
  estimates.reserve(pairs.size());
  for (const PosePair& pair : pairs) estimates.push_back(*applied * pair.estimate);
  return estimates;
}

}  // namespace

ErrorStatistics ComputeErrorStatistics(std::span<const double> values) {
  ErrorStatistics s;
  s.count = values.size();
  if (values.empty()) return s;
  const double n = static_cast<double>(values.size());
  double sum = 0.0, squares = 0.0;
  for (const double v : values) {
    sum += v;
    squares += v * v;
  }
  s.mean = sum / n;
  s.rmse = std::sqrt(squares / n);
  double deviations = 0.0;
  for (const double v : values) deviations += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(deviations / n);
  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  const size_t half = sorted.size() / 2;
  s.median = sorted.size() % 2 == 1 ? sorted[half] : 0.5 * (sorted[half - 1] + sorted[half]);
  s.min = sorted.front();
  s.max = sorted.back();
  return s;
}

void PoseAssociationOptions::Validate() const {
  core::RequireOption(
      std::isfinite(max_time_difference_seconds) && max_time_difference_seconds >= 0,
      "PoseAssociationOptions", "max_time_difference_seconds", max_time_difference_seconds, ">= 0");
  core::RequireOption(std::isfinite(estimate_time_offset_seconds), "PoseAssociationOptions",
                      "estimate_time_offset_seconds", estimate_time_offset_seconds, "finite");
}

std::vector<PosePair> AssociatePoses(std::span<const io::TrajectoryPose> reference,
                                     std::span<const io::TrajectoryPose> estimate,
                                     const PoseAssociationOptions& options) {
  options.Validate();
  std::vector<PosePair> pairs;
  if (reference.empty() || estimate.empty()) return pairs;
  const std::vector<io::TrajectoryPose> ref = SortedByTime(reference);
  const std::vector<io::TrajectoryPose> est = SortedByTime(estimate);
  const double offset = options.estimate_time_offset_seconds;
  const double tolerance = options.max_time_difference_seconds;
  if (est.size() <= ref.size()) {
    for (const io::TrajectoryPose& e : est) {
      const io::TrajectoryPose& r = ref[Nearest(ref, 0.0, e.time_seconds + offset)];
      if (std::abs(r.time_seconds - (e.time_seconds + offset)) <= tolerance) {
        pairs.push_back({r.time_seconds, e.time_seconds, r.pose, e.pose});
      }
    }
  } else {
    for (const io::TrajectoryPose& r : ref) {
      const io::TrajectoryPose& e = est[Nearest(est, offset, r.time_seconds)];
      if (std::abs(r.time_seconds - (e.time_seconds + offset)) <= tolerance) {
        pairs.push_back({r.time_seconds, e.time_seconds, r.pose, e.pose});
      }
    }
  }
  return pairs;
}

std::string_view ToString(TrajectoryAlignment alignment) {
  return alignment == TrajectoryAlignment::kSe2 ? "se2" : "none";
}

std::optional<TrajectoryAlignment> TrajectoryAlignmentFromString(std::string_view name) {
  if (name == "none") return TrajectoryAlignment::kNone;
  if (name == "se2") return TrajectoryAlignment::kSe2;
  return std::nullopt;
}

core::Pose2 AlignSe2(std::span<const PosePair> pairs) {
  if (pairs.size() < 2) {
    throw core::InvalidInput("SE(2) alignment needs at least 2 associated poses, got " +
                             std::to_string(pairs.size()));
  }
  Eigen::Vector2d reference_mean = Eigen::Vector2d::Zero(), estimate_mean = Eigen::Vector2d::Zero();
  for (const PosePair& pair : pairs) {
    reference_mean += pair.reference.translation();
    estimate_mean += pair.estimate.translation();
  }
  reference_mean /= static_cast<double>(pairs.size());
  estimate_mean /= static_cast<double>(pairs.size());
  // θ maximises Σ r'ᵀ R(θ) e' over the centred points: atan2(Σ e' × r', Σ e' · r').
  double dot = 0.0, cross = 0.0;
  for (const PosePair& pair : pairs) {
    const Eigen::Vector2d r = pair.reference.translation() - reference_mean;
    const Eigen::Vector2d e = pair.estimate.translation() - estimate_mean;
    dot += e.dot(r);
    cross += e.x() * r.y() - e.y() * r.x();
  }
  const core::Pose2 rotation(0.0, 0.0, std::atan2(cross, dot));
  const Eigen::Vector2d t = reference_mean - rotation.TransformPoint(estimate_mean);
  return core::Pose2(t.x(), t.y(), rotation.theta());
}

TrajectoryErrors ComputeApe(std::span<const PosePair> pairs, TrajectoryAlignment alignment) {
  if (pairs.empty()) throw core::InvalidInput("APE: no associated poses");
  TrajectoryErrors errors;
  errors.alignment = alignment;
  const std::vector<core::Pose2> estimates =
      AlignedEstimates(pairs, alignment, &errors.alignment_pose);
  for (size_t k = 0; k < pairs.size(); ++k) {
    AddError(core::Pose2::Between(pairs[k].reference, estimates[k]), k, k, &errors);
  }
  Summarise(&errors);
  return errors;
}

std::string_view ToString(RpeDeltaUnit unit) {
  return unit == RpeDeltaUnit::kMeters ? "m" : "frames";
}

std::optional<RpeDeltaUnit> RpeDeltaUnitFromString(std::string_view name) {
  if (name == "frames") return RpeDeltaUnit::kFrames;
  if (name == "m") return RpeDeltaUnit::kMeters;
  return std::nullopt;
}

void RpeOptions::Validate() const {
  if (delta_unit == RpeDeltaUnit::kFrames) {
    core::RequireOption(std::isfinite(delta) && delta >= 1 && delta == std::floor(delta),
                        "RpeOptions", "delta", delta, "a whole number of frames >= 1");
  } else {
    core::RequireOption(std::isfinite(delta) && delta > 0, "RpeOptions", "delta", delta,
                        "> 0 metres");
  }
}

std::vector<std::pair<size_t, size_t>> RpeIndexPairs(std::span<const PosePair> pairs,
                                                     const RpeOptions& options) {
  options.Validate();
  const size_t n = pairs.size();
  // For each i, the partner j (n when there is none).
  std::vector<double> path(n, 0.0);  // reference path length from pose 0, metres
  for (size_t k = 1; k < n; ++k) {
    path[k] = path[k - 1] +
              (pairs[k].reference.translation() - pairs[k - 1].reference.translation()).norm();
  }
  const auto partner = [&](size_t i) -> size_t {
    if (options.delta_unit == RpeDeltaUnit::kFrames) {
      const auto step = static_cast<size_t>(options.delta);
      return n - i > step ? i + step : n;
    }
    const auto j = std::lower_bound(path.begin() + static_cast<std::ptrdiff_t>(i) + 1, path.end(),
                                    path[i] + options.delta);
    return static_cast<size_t>(j - path.begin());
  };
  std::vector<std::pair<size_t, size_t>> index_pairs;
  for (size_t i = 0; i < n;) {
    const size_t j = partner(i);
    if (j < n) index_pairs.emplace_back(i, j);
    if (options.all_pairs) {
      ++i;
    } else {
      i = j;
    }
  }
  return index_pairs;
}

TrajectoryErrors ComputeRpe(std::span<const PosePair> pairs, const RpeOptions& options) {
  const std::vector<std::pair<size_t, size_t>> index_pairs = RpeIndexPairs(pairs, options);
  if (index_pairs.empty()) {
    throw core::InvalidInput("RPE: no pose pair " + io::ShortestNumber(options.delta) + " " +
                             std::string(ToString(options.delta_unit)) + " apart among " +
                             std::to_string(pairs.size()) + " associated poses");
  }
  TrajectoryErrors errors;
  errors.alignment = options.alignment;
  const std::vector<core::Pose2> estimates =
      AlignedEstimates(pairs, options.alignment, &errors.alignment_pose);
  for (const auto& [i, j] : index_pairs) {
    const core::Pose2 reference_motion =
        core::Pose2::Between(pairs[i].reference, pairs[j].reference);
    const core::Pose2 estimate_motion = core::Pose2::Between(estimates[i], estimates[j]);
    AddError(core::Pose2::Between(reference_motion, estimate_motion), i, j, &errors);
  }
  Summarise(&errors);
  return errors;
}

std::string TrajectoryErrors::BriefReport() const {
  std::ostringstream out;
  out << std::fixed << std::setprecision(3) << "rmse " << translation_meters.rmse << " m / "
      << std::setprecision(2) << rotation_degrees.rmse << "° (mean " << std::setprecision(3)
      << translation_meters.mean << " m / " << std::setprecision(2) << rotation_degrees.mean
      << "°, max " << std::setprecision(3) << translation_meters.max << " m / "
      << std::setprecision(2) << rotation_degrees.max << "°) over " << translation_meters.count
      << " pairs";
  return out.str();
}

}  // namespace omnilrf::experiments::metrics
