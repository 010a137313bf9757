#include "solvers/incremental_localizer.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <string>

#include "models/core/angles.h"
#include "models/core/error.h"
#include "models/core/rng.h"
#include "models/core/timer.h"
#include "solvers/kd_tree.h"

namespace omnilrf::solvers {
namespace {

[[noreturn]] void Fail(const char* field, double value, const char* rule) {
  std::ostringstream message;
  message << "IncrementalLocalizerOptions::" << field << " = " << value << "; must be " << rule;
  throw core::InvalidOptions(message.str());
}

std::vector<Eigen::Vector2d> ScanPoints(const sensors::LaserScan& scan,
                                        const std::vector<bool>& skip, double max_range) {
  std::vector<Eigen::Vector2d> points;
  points.reserve(scan.size());
  for (size_t i = 0; i < scan.size(); ++i) {
    if (!scan.IsValid(i) || (!skip.empty() && skip[i])) continue;
    if (max_range > 0.0 && scan.ranges[i] > max_range) continue;
    points.push_back(scan.Point(i));
  }
  return points;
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

void IncrementalLocalizerOptions::Validate() const {
  if (!(keyframe_distance_meters >= 0.0) || !std::isfinite(keyframe_distance_meters)) {
    Fail("keyframe_distance_meters", keyframe_distance_meters, "finite and >= 0");
  }
  if (!(keyframe_angle_degrees >= 0.0) || !std::isfinite(keyframe_angle_degrees)) {
    Fail("keyframe_angle_degrees", keyframe_angle_degrees, "finite and >= 0");
  }
  if (local_map_keyframes < 1) Fail("local_map_keyframes", local_map_keyframes, ">= 1");
  if (kept_keyframes < 0) Fail("kept_keyframes", kept_keyframes, ">= 0");
  if (!(max_cost_fraction > 0.0 && max_cost_fraction <= 1.0)) {
    Fail("max_cost_fraction", max_cost_fraction, "in (0, 1]");
  }
  if (!(max_correction_meters > 0.0)) Fail("max_correction_meters", max_correction_meters, "> 0");
  if (!(max_correction_per_meter >= 0.0)) {
    Fail("max_correction_per_meter", max_correction_per_meter, ">= 0");
  }
  if (!(max_correction_degrees > 0.0)) {
    Fail("max_correction_degrees", max_correction_degrees, "> 0");
  }
  if (!(degenerate_condition >= 0.0 && degenerate_condition <= 1.0)) {
    Fail("degenerate_condition", degenerate_condition, "in [0, 1]");
  }
  if (!(overlap_trim_meters >= 0.0)) Fail("overlap_trim_meters", overlap_trim_meters, ">= 0");
  if (!(max_range_meters >= 0.0)) Fail("max_range_meters", max_range_meters, ">= 0");
  if (max_source_points < 0) Fail("max_source_points", max_source_points, ">= 0");
}

IncrementalLocalizer::IncrementalLocalizer(std::unique_ptr<ScanMatcher> matcher,
                                           const IncrementalLocalizerOptions& options,
                                           const core::Pose2& start)
    : matcher_(std::move(matcher)), options_(options), start_(start) {
  if (!matcher_) throw core::InvalidInput("IncrementalLocalizer: no scan matcher");
  options_.Validate();
}

std::vector<Eigen::Vector2d> IncrementalLocalizer::Reference(const core::Pose2& prediction) const {
  std::vector<size_t> chosen = {keyframes_.size() - 1};
  if (options_.mode == LocalizerMode::kScanToMap) {
    chosen.resize(keyframes_.size());
    std::iota(chosen.begin(), chosen.end(), size_t{0});
    const size_t count = std::min<size_t>(keyframes_.size(), options_.local_map_keyframes);
    // Nearest first; ties (and the order of the merged points) go to the older keyframe.
    std::partial_sort(chosen.begin(), chosen.begin() + count, chosen.end(),
                      [&](size_t a, size_t b) {
                        const double da = keyframes_[a].pose.TranslationDistance(prediction);
                        const double db = keyframes_[b].pose.TranslationDistance(prediction);
                        return da < db || (da == db && a < b);
                      });
    chosen.resize(count);
    std::sort(chosen.begin(), chosen.end());
  }
  std::vector<Eigen::Vector2d> merged;
  for (const size_t k : chosen) {
    const core::Pose2 into_prediction = core::Pose2::Between(prediction, keyframes_[k].pose);
    for (const Eigen::Vector2d& p : keyframes_[k].points) {
      merged.push_back(into_prediction.TransformPoint(p));
    }
  }
  return merged;
}

const LocalizedPose& IncrementalLocalizer::AddScan(const sensors::LaserScan& scan,
                                                   const core::Pose2& odometry,
                                                   const std::vector<bool>& skip) {
  if (!skip.empty() && skip.size() != scan.size()) {
    throw core::InvalidInput("IncrementalLocalizer::AddScan: skip mask has " +
                             std::to_string(skip.size()) + " entries for " +
                             std::to_string(scan.size()) + " beams");
  }
  std::vector<Eigen::Vector2d> points = ScanPoints(scan, skip, options_.max_range_meters);
  LocalizedPose result;
  result.time_seconds = scan.time;
  const size_t index = trajectory_.size();
  ++stats_.scans;

  if (trajectory_.empty()) {
    result.pose = start_;
    if (points.size() >= 2) {
      result.keyframe = true;
      keyframes_.push_back({result.pose, points});
      ++stats_.keyframes;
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
      keyframes_.push_back({result.pose, std::move(points)});
      ++stats_.keyframes;
    }
    trajectory_.push_back(result);
    return trajectory_.back();
  }
  const core::Pose2 guess;  // the prediction, in its own frame

  if (points.size() >= 2) {
    const std::vector<Eigen::Vector2d> reference = Reference(prediction);
    std::vector<Eigen::Vector2d> source;
    if (options_.overlap_trim_meters > 0.0) {
      const KdTree2 tree(reference);
      const double max_squared = options_.overlap_trim_meters * options_.overlap_trim_meters;
      std::vector<Eigen::Vector2d> overlapping;
      overlapping.reserve(points.size());
      for (const Eigen::Vector2d& p : points) {
        if (tree.Nearest(guess.TransformPoint(p), max_squared).index >= 0) overlapping.push_back(p);
      }
      source = Subsample(overlapping, options_.max_source_points);
    } else {
      source = Subsample(points, options_.max_source_points);
    }
    matcher_->set_seed(core::DeriveSeed(options_.seed, "localizer", index));
    const core::Stopwatch stopwatch;
    try {
      const MatchResult match = matcher_->Match(reference, source, guess);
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
        // Remove the correction's component along the weakest direction (x, y, θ·radius).
        double radius2 = 0.0;
        for (const Eigen::Vector2d& p : source) radius2 += p.squaredNorm();
        const double radius =
            std::max(1e-3, std::sqrt(radius2 / static_cast<double>(source.size())));
        Eigen::Vector3d delta(corrected.x() - guess.x(), corrected.y() - guess.y(),
                              core::AngleDifference(corrected.theta(), guess.theta()) * radius);
        const Eigen::Vector3d& w = match.degeneracy->weakest_direction;
        delta -= delta.dot(w) * w;
        corrected = core::Pose2(guess.x() + delta.x(), guess.y() + delta.y(),
                                guess.theta() + delta.z() / radius);
      }
      const bool cost_ok = std::isfinite(match.cost) && match.cost <= max_cost;
      const double max_jump = options_.max_correction_meters +
                              options_.max_correction_per_meter * increment.TranslationDistance({});
      const bool jump_ok = corrected.TranslationDistance(guess) <= max_jump &&
                           corrected.RotationDistance(guess) <=
                               core::DegreesToRadians(options_.max_correction_degrees);
      if (cost_ok && jump_ok) {
        result.pose = prediction * corrected;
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
    keyframes_.push_back({result.pose, std::move(points)});
    ++stats_.keyframes;
    const size_t keep = options_.mode == LocalizerMode::kScanToScan ? 1
                        : options_.kept_keyframes > 0 ? static_cast<size_t>(options_.kept_keyframes)
                                                      : keyframes_.size();
    while (keyframes_.size() > keep) keyframes_.pop_front();
  }
  trajectory_.push_back(result);
  return trajectory_.back();
}

}  // namespace omnilrf::solvers
