#include "solvers/incremental_localizer.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/LU>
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
#include "solvers/registry.h"

namespace omnilrf::solvers {
namespace {

std::vector<Eigen::Vector2d> ScanPoints(const sensors::LaserScan& scan,
                                        const std::vector<bool>& skip, double max_range,
                                        double max_spacing, double max_incidence_degrees) {
  std::vector<Eigen::Vector2d> points;
  std::vector<double> ranges, angles;
  points.reserve(scan.size());
  for (size_t i = 0; i < scan.size(); ++i) {
    if (!scan.IsValid(i) || (!skip.empty() && skip[i])) continue;
    if (max_range > 0.0 && scan.ranges[i] > max_range) continue;
    points.push_back(scan.Point(i));
    ranges.push_back(scan.ranges[i]);
    angles.push_back(scan.BeamAngle(i));
  }
  const bool incidence = max_incidence_degrees > 0.0 && max_incidence_degrees < 90.0;
  if ((max_spacing <= 0.0 && !incidence) || points.size() < 2) return points;
  // A surface at incidence φ is sampled r·Δα/cos φ apart: a point whose nearer neighbour is
  // farther lies on a surface seen more obliquely than max_incidence (or on none).
  const double secant =
      incidence ? 1.0 / std::cos(core::DegreesToRadians(max_incidence_degrees)) : 0.0;
  const auto near = [&](size_t i, size_t j) {
    const double squared = (points[i] - points[j]).squaredNorm();
    if (max_spacing > 0.0 && squared > max_spacing * max_spacing) return false;
    if (!incidence) return true;
    const double limit = ranges[i] * std::abs(angles[i] - angles[j]) * secant;
    return squared <= limit * limit;
  };
  // Neighbours in the kept order (a no-return beam between two readings does not separate them).
  std::vector<Eigen::Vector2d> dense;
  dense.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    if ((i > 0 && near(i, i - 1)) || (i + 1 < points.size() && near(i, i + 1))) {
      dense.push_back(points[i]);
    }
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

// The odometry variance model's floors: a standing robot's increment still carries the
// variance of 5 cm of travel and ~1° of turn (below that a match's own noise dominates), and a
// metre of travel adds as much heading variance as 0.1 rad of turning (wheel slip on straights).
constexpr double kTravelFloorMeters = 0.05;
constexpr double kTurnFloorRadians = 0.02;
constexpr double kTurnPerMeterRadians = 0.1;
// Learned rates stay within these (m² per metre, rad² per radian).
constexpr double kMinRate = 1e-6;
constexpr double kMaxRate = 1.0;
// A match's residual σ floor (m), as in FuseWithOdometry.
constexpr double kResidualFloorMeters = 0.005;

double TravelMeasure(const core::Pose2& increment) {
  return increment.TranslationDistance({}) + kTravelFloorMeters;
}
double TurnMeasure(const core::Pose2& increment) {
  return std::abs(increment.theta()) + kTurnPerMeterRadians * increment.TranslationDistance({}) +
         kTurnFloorRadians;
}

}  // namespace

Eigen::Matrix3d PoseInformation(const MatchResult& match, const core::Pose2& anchor) {
  if (!match.degeneracy) return Eigen::Matrix3d::Zero();
  const Eigen::Matrix3d scaled = match.degeneracy->information /
                                 std::max(match.cost, kResidualFloorMeters * kResidualFloorMeters);
  // θ·radius → θ, then the reference's axes → the world's: Ω_w = R Ω_a Rᵀ.
  const Eigen::Matrix3d to_theta =
      Eigen::Vector3d(1.0, 1.0, match.degeneracy->radius_meters).asDiagonal();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  rotation.topLeftCorner<2, 2>() = Eigen::Rotation2Dd(anchor.theta()).toRotationMatrix();
  const Eigen::Matrix3d information =
      rotation * to_theta * scaled * to_theta * rotation.transpose();
  return 0.5 * (information + information.transpose());
}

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
  core::CheckRules(*this, "localizer");
  if (retry_window_min_meters > retry_window_max_meters) {
    throw core::InvalidOptions(
        "localizer: retry_window_min_m = " + std::to_string(retry_window_min_meters) +
        " m; must be <= retry_window_max_m = " + std::to_string(retry_window_max_meters) + " m");
  }
  if (retry_window_min_degrees > retry_window_max_degrees) {
    throw core::InvalidOptions(
        "localizer: retry_window_min_deg = " + std::to_string(retry_window_min_degrees) +
        " deg; must be <= retry_window_max_deg = " + std::to_string(retry_window_max_degrees) +
        " deg");
  }
}

IncrementalLocalizer::IncrementalLocalizer(std::unique_ptr<ScanMatcher> matcher,
                                           const IncrementalLocalizerOptions& options,
                                           const core::Pose2& start)
    : matcher_(std::move(matcher)), options_(options), start_(start) {
  if (!matcher_) throw core::InvalidInput("IncrementalLocalizer: no scan matcher");
  options_.Validate();
  if (!options_.retry_solver.empty()) {
    retry_matcher_ = CreateScanMatcher(options_.retry_solver);
    // The retry matches against the same prepared reference, so it scores on the same field.
    retry_matcher_->set_scoring_options(matcher_->scoring_options());
  }
  translation_rate_ = options_.odometry_noise_m_per_sqrt_m * options_.odometry_noise_m_per_sqrt_m;
  // σ_deg over 1° → rad² per rad: (σ·π/180)² / (π/180).
  rotation_rate_ = core::DegreesToRadians(options_.odometry_noise_deg_per_sqrt_deg *
                                          options_.odometry_noise_deg_per_sqrt_deg);
}

Eigen::Vector2d IncrementalLocalizer::OdometryVariance(const core::Pose2& increment) const {
  return {translation_rate_ * TravelMeasure(increment), rotation_rate_ * TurnMeasure(increment)};
}

double IncrementalLocalizer::Innovation(const core::Pose2& corrected, const core::Pose2& guess,
                                        const MatchResult& match) const {
  const double radius = match.degeneracy ? match.degeneracy->radius_meters : 1.0;
  const Eigen::Vector3d delta(corrected.x() - guess.x(), corrected.y() - guess.y(),
                              core::AngleDifference(corrected.theta(), guess.theta()) * radius);
  const Eigen::Vector3d odometry_variance(accumulated_variance_.x(), accumulated_variance_.x(),
                                          accumulated_variance_.y() * radius * radius);
  if (!match.degeneracy) return delta.cwiseQuotient(odometry_variance).dot(delta);
  // (Σ_o + Ω⁻¹)⁻¹ = Ω (Σ_o Ω + I)⁻¹ needs no inverse of a possibly singular Ω.
  const Eigen::Matrix3d information =
      match.degeneracy->information /
      std::max(match.cost, kResidualFloorMeters * kResidualFloorMeters);
  const Eigen::Matrix3d m =
      odometry_variance.asDiagonal() * information + Eigen::Matrix3d::Identity();
  return delta.dot(information * m.lu().solve(delta));
}

double IncrementalLocalizer::Overlap(const core::Pose2& pose,
                                     std::span<const Eigen::Vector2d> source) const {
  if (source.empty() || !reference_.prepared) return 0.0;
  const KdTree2& tree = reference_.prepared->Tree();
  const double max_squared = options_.inlier_distance_meters * options_.inlier_distance_meters;
  size_t inliers = 0;
  for (const Eigen::Vector2d& p : source) {
    if (tree.Nearest(pose.TransformPoint(p), max_squared).index >= 0) ++inliers;
  }
  return static_cast<double>(inliers) / static_cast<double>(source.size());
}

void IncrementalLocalizer::LearnOdometryNoise(const core::Pose2& corrected,
                                              const core::Pose2& guess,
                                              const core::Pose2& increment) {
  const double alpha = options_.odometry_noise_learn_rate;
  if (alpha <= 0.0) return;
  const core::Pose2 correction = core::Pose2::Between(guess, corrected);
  // Winsorised at 3σ (9 × the variance), so one bad match moves a rate by at most 8α of itself.
  const double translation_sample =
      std::min(0.5 * correction.TranslationDistance({}) * correction.TranslationDistance({}) /
                   TravelMeasure(increment),
               9.0 * translation_rate_);
  const double rotation_sample = std::min(
      correction.theta() * correction.theta() / TurnMeasure(increment), 9.0 * rotation_rate_);
  translation_rate_ = std::clamp((1.0 - alpha) * translation_rate_ + alpha * translation_sample,
                                 kMinRate, kMaxRate);
  rotation_rate_ =
      std::clamp((1.0 - alpha) * rotation_rate_ + alpha * rotation_sample, kMinRate, kMaxRate);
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

void IncrementalLocalizer::MoveKeyframes(const std::map<std::uint64_t, core::Pose2>& poses,
                                         const core::Pose2& latest_pose) {
  for (Keyframe& keyframe : keyframes_) {
    if (const auto it = poses.find(keyframe.id); it != poses.end()) keyframe.pose = it->second;
  }
  if (!trajectory_.empty()) trajectory_.back().pose = latest_pose;
  reference_ = Reference{};
}

void IncrementalLocalizer::AddKeyframe(const core::Pose2& pose,
                                       std::vector<Eigen::Vector2d> points) {
  keyframes_.push_back({pose, std::move(points), next_keyframe_id_++});
  ++stats_.keyframes;
}

SearchWindow IncrementalLocalizer::RetryWindow() const {
  const double k = options_.retry_window_sigmas;
  return {
      .xy_meters = std::clamp(k * std::sqrt(accumulated_variance_.x()),
                              options_.retry_window_min_meters, options_.retry_window_max_meters),
      .theta_degrees =
          std::clamp(core::RadiansToDegrees(k * std::sqrt(accumulated_variance_.y())),
                     options_.retry_window_min_degrees, options_.retry_window_max_degrees)};
}

bool IncrementalLocalizer::Retry(std::span<const Eigen::Vector2d> source, const core::Pose2& guess,
                                 size_t index, MatchResult* match, LocalizedPose* result) {
  if (!retry_matcher_) return false;
  retry_matcher_->set_search_window(RetryWindow());
  retry_matcher_->set_seed(core::DeriveSeed(options_.seed, "localizer/retry", index));
  MatchResult retry = retry_matcher_->Match(*reference_.prepared, source, guess);
  const double retry_overlap = Overlap(retry.pose, source);
  // The window bounds the lattice, not the refinement: on intel, whose odometry errs by up to
  // half a metre and 10° at once (heavier tails than the learned σ), the right pose lies outside
  // it, and rejecting such retries triples the relation error.
  if (retry_overlap < options_.min_overlap) return false;
  *match = std::move(retry);
  result->overlap = retry_overlap;
  result->retried = true;
  ++stats_.retried;
  return true;
}

void IncrementalLocalizer::MaybeAddKeyframe(LocalizedPose* result,
                                            std::vector<Eigen::Vector2d> points) {
  // Keyframe rule (on the estimate, against the newest keyframe).
  const core::Pose2& last_key = keyframes_.back().pose;
  if (points.size() < 2 ||
      (result->pose.TranslationDistance(last_key) < options_.keyframe_distance_meters &&
       result->pose.RotationDistance(last_key) <
           core::DegreesToRadians(options_.keyframe_angle_degrees))) {
    return;
  }
  result->keyframe = true;
  AddKeyframe(result->pose, std::move(points));
  const size_t keep = options_.mode == LocalizerMode::kScanToScan ? 1
                      : options_.kept_keyframes > 0 ? static_cast<size_t>(options_.kept_keyframes)
                                                    : keyframes_.size();
  while (keyframes_.size() > keep) keyframes_.pop_front();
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
      ScanPoints(scan, skip, options_.max_range_meters, options_.max_point_spacing_meters,
                 options_.max_incidence_degrees);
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
  accumulated_variance_ += OdometryVariance(increment);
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
      MatchResult match = matcher_->Match(*reference_.prepared, source, guess);
      const SearchWindow window = RetryWindow();
      if (retry_matcher_ && options_.presearch_window_degrees > 0.0 &&
          window.theta_degrees > options_.presearch_window_degrees) {
        retry_matcher_->set_search_window(window);
        retry_matcher_->set_seed(core::DeriveSeed(options_.seed, "localizer/presearch", index));
        const core::Pose2 start = retry_matcher_->Match(*reference_.prepared, source, guess).pose;
        ++stats_.presearches;
        MatchResult other = matcher_->Match(*reference_.prepared, source, start);
        if (other.cost < options_.presearch_cost_fraction * match.cost) {
          match = std::move(other);
          result.presearched = true;
          ++stats_.presearched;
        }
      }
      // The judge: an implausible correction or too little overlap → retry globally.
      result.mahalanobis = std::sqrt(std::max(0.0, Innovation(match.pose, guess, match)));
      result.overlap = Overlap(match.pose, source);
      const bool implausible =
          options_.judge_sigmas > 0.0 && result.mahalanobis > options_.judge_sigmas;
      const bool thin = result.overlap < options_.min_overlap;
      bool keep_match = true;
      if (implausible || thin) {
        result.doubtful = true;
        ++stats_.doubtful;
        keep_match = Retry(source, guess, index, &match, &result);
      }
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
      if (keep_match && cost_ok && jump_ok) {
        result.pose = reference_.anchor * corrected;
        result.matched = true;
        if (match.degeneracy) result.information = PoseInformation(match, reference_.anchor);
        result.cost = match.cost;
        ++stats_.matched;
        if (!degenerate) LearnOdometryNoise(corrected, guess, increment);
        accumulated_variance_.setZero();
      } else {
        ++stats_.fallbacks;  // doubtful and not recovered, too costly, or a jump
      }
    } catch (const core::InvalidInput&) {
      stats_.match_seconds += stopwatch.ElapsedSeconds();
      ++stats_.fallbacks;  // too few points in the reference: keep the prediction
    }
  } else {
    ++stats_.fallbacks;
  }

  MaybeAddKeyframe(&result, std::move(points));
  stats_.odometry_noise_m_per_sqrt_m = std::sqrt(translation_rate_);
  stats_.odometry_noise_deg_per_sqrt_deg = std::sqrt(core::RadiansToDegrees(rotation_rate_));
  trajectory_.push_back(result);
  return trajectory_.back();
}

}  // namespace omnilrf::solvers
