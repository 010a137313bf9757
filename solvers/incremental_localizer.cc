#include "solvers/incremental_localizer.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <iterator>
#include <numeric>
#include <sstream>
#include <string>

#include "models/core/angles.h"
#include "models/core/error.h"
#include "models/core/rng.h"
#include "models/core/timer.h"

namespace omnilrf::solvers {
namespace {

std::vector<Eigen::Vector2d> ScanPoints(const sensors::LaserScan& scan,
                                        const std::vector<bool>& skip, double max_range,
                                        double max_spacing) {
  std::vector<Eigen::Vector2d> points;
  points.reserve(scan.size());
  for (size_t i = 0; i < scan.size(); ++i) {
    if (!scan.IsValid(i) || (!skip.empty() && skip[i])) continue;
    if (max_range > 0.0 && scan.ranges[i] > max_range) continue;
    points.push_back(scan.Point(i));
  }
  if (max_spacing <= 0.0 || points.size() < 2) return points;
  // Neighbours in the kept order (a no-return beam between two readings does not separate them).
  const double max_squared = max_spacing * max_spacing;
  std::vector<Eigen::Vector2d> dense;
  dense.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const bool near_previous = i > 0 && (points[i] - points[i - 1]).squaredNorm() <= max_squared;
    const bool near_next =
        i + 1 < points.size() && (points[i] - points[i + 1]).squaredNorm() <= max_squared;
    if (near_previous || near_next) dense.push_back(points[i]);
  }
  return dense;
}

// The points a scan is matched with: those within overlap_trim of the reference at the guess
// (when the reference has a kd-tree), evenly subsampled to max_source_points.
std::vector<Eigen::Vector2d> MatchSource(const std::vector<Eigen::Vector2d>& points,
                                         const core::Pose2& guess, const KdTree2* tree,
                                         const IncrementalLocalizerOptions& options) {
  if (tree == nullptr) return Subsample(points, options.max_source_points);
  const double max_squared = options.overlap_trim_meters * options.overlap_trim_meters;
  std::vector<Eigen::Vector2d> overlapping;
  overlapping.reserve(points.size());
  for (const Eigen::Vector2d& p : points) {
    if (tree->Nearest(guess.TransformPoint(p), max_squared).index >= 0) overlapping.push_back(p);
  }
  return Subsample(overlapping, options.max_source_points);
}

// The correction without its component along the weakest direction (x, y, θ·radius).
core::Pose2 ProjectOutWeakest(const core::Pose2& corrected, const core::Pose2& guess,
                              const std::vector<Eigen::Vector2d>& source,
                              const Eigen::Vector3d& weakest) {
  double radius2 = 0.0;
  for (const Eigen::Vector2d& p : source) radius2 += p.squaredNorm();
  const double radius = std::max(1e-3, std::sqrt(radius2 / static_cast<double>(source.size())));
  Eigen::Vector3d delta(corrected.x() - guess.x(), corrected.y() - guess.y(),
                        core::AngleDifference(corrected.theta(), guess.theta()) * radius);
  delta -= delta.dot(weakest) * weakest;
  return core::Pose2(guess.x() + delta.x(), guess.y() + delta.y(),
                     guess.theta() + delta.z() / radius);
}

// The correction fused with the odometry increment direction by direction: the match's
// information (scaled by its mean squared residual) against the odometry's.
core::Pose2 FuseWithOdometry(const core::Pose2& corrected, const core::Pose2& guess,
                             const MatchResult& match, const core::Pose2& increment,
                             const IncrementalLocalizerOptions& options) {
  const double radius = match.degeneracy->radius_meters;
  const double floor = 0.005;  // residual σ floor (m): a perfect match is not infinitely sure
  const Eigen::Matrix3d match_information =
      match.degeneracy->information / std::max(match.cost, floor * floor);
  const double sigma_t = options.odometry_sigma_meters +
                         options.odometry_sigma_per_meter * increment.TranslationDistance({});
  const double sigma_r = core::DegreesToRadians(options.odometry_sigma_degrees) +
                         core::DegreesToRadians(options.odometry_sigma_per_degree) *
                             std::abs(core::RadiansToDegrees(increment.theta()));
  const Eigen::Vector3d odometry_information(1.0 / (sigma_t * sigma_t), 1.0 / (sigma_t * sigma_t),
                                             1.0 / (sigma_r * sigma_r * radius * radius));
  const Eigen::Vector3d delta(corrected.x() - guess.x(), corrected.y() - guess.y(),
                              core::AngleDifference(corrected.theta(), guess.theta()) * radius);
  Eigen::Matrix3d total = match_information;
  total.diagonal() += odometry_information;
  const Eigen::Vector3d fused = total.ldlt().solve(match_information * delta);
  return core::Pose2(guess.x() + fused.x(), guess.y() + fused.y(),
                     guess.theta() + fused.z() / radius);
}

}  // namespace

const char* ToString(LocalizerMode mode) {
  return mode == LocalizerMode::kScanToScan ? "scan" : "map";
}

bool FromString(std::string_view text, LocalizerMode* mode) {
  for (const LocalizerMode candidate : {LocalizerMode::kScanToScan, LocalizerMode::kScanToMap}) {
    if (text == ToString(candidate)) {
      *mode = candidate;
      return true;
    }
  }
  return false;
}

std::string KnownValues(LocalizerMode) { return "scan, map"; }

LocalizerMode LocalizerModeFromString(std::string_view name) {
  LocalizerMode mode;
  if (FromString(name, &mode)) return mode;
  throw core::InvalidOptions("unknown localizer mode '" + std::string(name) +
                             "'; known: " + KnownValues(mode));
}

void IncrementalLocalizerOptions::Validate() const { core::CheckRules(*this, "localizer"); }

IncrementalLocalizer::IncrementalLocalizer(std::unique_ptr<ScanMatcher> matcher,
                                           const IncrementalLocalizerOptions& options,
                                           const core::Pose2& start)
    : matcher_(std::move(matcher)), options_(options), start_(start) {
  if (!matcher_) throw core::InvalidInput("IncrementalLocalizer: no scan matcher");
  options_.Validate();
}

std::vector<std::uint64_t> IncrementalLocalizer::ChooseKeyframes(
    const core::Pose2& prediction) const {
  if (options_.mode == LocalizerMode::kScanToScan) return {keyframes_.back().id};
  std::vector<size_t> chosen(keyframes_.size());
  std::iota(chosen.begin(), chosen.end(), size_t{0});
  const size_t count = std::min<size_t>(keyframes_.size(), options_.local_map_keyframes);
  // Nearest first; ties (and the order of the merged points) go to the older keyframe.
  std::partial_sort(chosen.begin(), chosen.begin() + count, chosen.end(), [&](size_t a, size_t b) {
    const double da = keyframes_[a].pose.TranslationDistance(prediction);
    const double db = keyframes_[b].pose.TranslationDistance(prediction);
    return da < db || (da == db && a < b);
  });
  chosen.resize(count);
  std::vector<std::uint64_t> ids;
  ids.reserve(count);
  for (const size_t k : chosen) ids.push_back(keyframes_[k].id);
  std::sort(ids.begin(), ids.end());
  return ids;
}

bool IncrementalLocalizer::UpdateReference(const core::Pose2& prediction) {
  std::vector<std::uint64_t> ids = ChooseKeyframes(prediction);
  if (reference_.prepared && options_.map_rebuild_keyframes > 0) {
    std::vector<std::uint64_t> missing;
    std::set_difference(ids.begin(), ids.end(), reference_.keyframe_ids.begin(),
                        reference_.keyframe_ids.end(), std::back_inserter(missing));
    const bool same = ids == reference_.keyframe_ids;
    if (same ||
        (!missing.empty() &&
         missing.size() < static_cast<size_t>(options_.map_rebuild_keyframes)) ||
        (missing.empty() && options_.map_rebuild_keyframes > 1)) {
      return true;
    }
  }
  // Keyframes are stored in id order, so a merge walk finds the chosen ones.
  std::vector<Eigen::Vector2d> merged;
  size_t next = 0;
  for (const Keyframe& keyframe : keyframes_) {
    if (next == ids.size()) break;
    if (keyframe.id != ids[next]) continue;
    ++next;
    const core::Pose2 into_anchor = core::Pose2::Between(prediction, keyframe.pose);
    for (const Eigen::Vector2d& p : keyframe.points)
      merged.push_back(into_anchor.TransformPoint(p));
  }
  reference_.keyframe_ids = std::move(ids);
  reference_.anchor = prediction;
  reference_.prepared.reset();
  ++stats_.reference_builds;
  if (merged.size() < 2) return false;
  reference_.prepared = std::make_unique<PreparedReference>(merged, matcher_->scoring_options());
  return true;
}

void IncrementalLocalizer::AddKeyframe(const core::Pose2& pose,
                                       std::vector<Eigen::Vector2d> points) {
  keyframes_.push_back({pose, std::move(points), next_keyframe_id_++});
  ++stats_.keyframes;
}

const LocalizedPose& IncrementalLocalizer::AddScan(const sensors::LaserScan& scan,
                                                   const core::Pose2& odometry,
                                                   const std::vector<bool>& skip) {
  if (!skip.empty() && skip.size() != scan.size()) {
    throw core::InvalidInput("IncrementalLocalizer::AddScan: skip mask has " +
                             std::to_string(skip.size()) + " entries for " +
                             std::to_string(scan.size()) + " beams");
  }
  std::vector<Eigen::Vector2d> points =
      ScanPoints(scan, skip, options_.max_range_meters, options_.max_point_spacing_meters);
  LocalizedPose result;
  result.time_seconds = scan.time;
  const size_t index = trajectory_.size();
  ++stats_.scans;

  if (trajectory_.empty()) {
    result.pose = start_;
    if (points.size() >= 2) {
      result.keyframe = true;
      AddKeyframe(result.pose, std::move(points));
    }
    previous_odometry_ = odometry;
    trajectory_.push_back(result);
    return trajectory_.back();
  }

  const core::Pose2 increment = core::Pose2::Between(previous_odometry_, odometry);
  const core::Pose2 prediction = trajectory_.back().pose * increment;
  previous_odometry_ = odometry;
  result.pose = prediction;
  if (keyframes_.empty()) {
    // Nothing to match against yet (the scans so far had no points): odometry, and this scan
    // becomes the first keyframe if it can.
    ++stats_.fallbacks;
    if (points.size() >= 2) {
      result.keyframe = true;
      AddKeyframe(result.pose, std::move(points));
    }
    trajectory_.push_back(result);
    return trajectory_.back();
  }
  if (points.size() >= 2) {
    const core::Stopwatch stopwatch;
    const bool have_reference = UpdateReference(prediction);
    // The prediction in the reference's frame (the identity when the reference was built now).
    const core::Pose2 guess = core::Pose2::Between(reference_.anchor, prediction);
    const std::vector<Eigen::Vector2d> source = MatchSource(
        points, guess,
        options_.overlap_trim_meters > 0.0 && reference_.prepared ? &reference_.prepared->Tree()
                                                                  : nullptr,
        options_);
    matcher_->set_seed(core::DeriveSeed(options_.seed, "localizer", index));
    try {
      if (!have_reference) {
        throw core::InvalidInput("IncrementalLocalizer: fewer than two reference points");
      }
      const MatchResult match = matcher_->Match(*reference_.prepared, source, guess);
      stats_.match_seconds += stopwatch.ElapsedSeconds();
      const double max_cost = options_.max_cost_fraction *
                              matcher_->scoring_options().truncation_meters *
                              matcher_->scoring_options().truncation_meters;
      core::Pose2 corrected = match.pose;
      // Degenerate matches are counted (and reported) whether or not they are projected.
      const bool degenerate =
          match.degeneracy && match.degeneracy->condition < options_.degenerate_condition;
      if (degenerate) {
        result.degenerate = true;
        ++stats_.degenerate;
      }
      if (options_.project_degenerate && degenerate) {
        corrected =
            ProjectOutWeakest(corrected, guess, source, match.degeneracy->weakest_direction);
      }
      if (options_.odometry_sigma_per_meter > 0.0 && match.degeneracy) {
        corrected = FuseWithOdometry(corrected, guess, match, increment, options_);
      }
      const bool cost_ok = std::isfinite(match.cost) && match.cost <= max_cost;
      const double max_jump = options_.max_correction_meters +
                              options_.max_correction_per_meter * increment.TranslationDistance({});
      const bool jump_ok = corrected.TranslationDistance(guess) <= max_jump &&
                           corrected.RotationDistance(guess) <=
                               core::DegreesToRadians(options_.max_correction_degrees);
      if (cost_ok && jump_ok) {
        result.pose = reference_.anchor * corrected;
        result.matched = true;
        result.cost = match.cost;
        ++stats_.matched;
      } else {
        ++stats_.fallbacks;
      }
    } catch (const core::InvalidInput&) {
      stats_.match_seconds += stopwatch.ElapsedSeconds();
      ++stats_.fallbacks;  // too few points in the reference: keep the prediction
    }
  } else {
    ++stats_.fallbacks;
  }

  // Keyframe rule (on the estimate, against the newest keyframe).
  const core::Pose2& last_key = keyframes_.back().pose;
  if (points.size() >= 2 &&
      (result.pose.TranslationDistance(last_key) >= options_.keyframe_distance_meters ||
       result.pose.RotationDistance(last_key) >=
           core::DegreesToRadians(options_.keyframe_angle_degrees))) {
    result.keyframe = true;
    AddKeyframe(result.pose, std::move(points));
    const size_t keep = options_.mode == LocalizerMode::kScanToScan ? 1
                        : options_.kept_keyframes > 0 ? static_cast<size_t>(options_.kept_keyframes)
                                                      : keyframes_.size();
    while (keyframes_.size() > keep) keyframes_.pop_front();
  }
  trajectory_.push_back(result);
  return trajectory_.back();
}

}  // namespace omnilrf::solvers
