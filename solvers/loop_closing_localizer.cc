#include "solvers/loop_closing_localizer.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "models/core/angles.h"
#include "models/core/error.h"
#include "models/core/rng.h"
#include "models/core/timer.h"
#include "solvers/kd_tree.h"
#include "solvers/registry.h"

namespace omnilrf::solvers {
namespace {

// (Ω⁻¹ + F)⁻¹ = Ω (I + F Ω)⁻¹ with F = diag(σ², σ², σ_θ²): the information with a covariance
// floor, for a possibly singular Ω (a corridor's length).
Eigen::Matrix3d WithCovarianceFloor(const Eigen::Matrix3d& information, double sigma_meters,
                                    double sigma_degrees) {
  const double sigma_radians = core::DegreesToRadians(sigma_degrees);
  const Eigen::Vector3d floor(sigma_meters * sigma_meters, sigma_meters * sigma_meters,
                              sigma_radians * sigma_radians);
  const Eigen::Matrix3d m = Eigen::Matrix3d::Identity() + floor.asDiagonal() * information;
  const Eigen::Matrix3d floored = information * m.inverse();
  return 0.5 * (floored + floored.transpose());
}

Eigen::Matrix3d DiagonalInformation(double sigma_meters, double sigma_radians) {
  return Eigen::Vector3d(1.0 / (sigma_meters * sigma_meters), 1.0 / (sigma_meters * sigma_meters),
                         1.0 / (sigma_radians * sigma_radians))
      .asDiagonal();
}

}  // namespace

void LoopClosureOptions::Validate() const {
  core::CheckRules(*this, "loop closure");
  graph.Validate();
  if (search_radius_meters > search_radius_max_meters) {
    throw core::InvalidOptions(
        "loop closure: search_radius_m = " + std::to_string(search_radius_meters) +
        " m; must be <= search_radius_max_m = " + std::to_string(search_radius_max_meters) + " m");
  }
  if (search_angle_degrees > search_angle_max_degrees) {
    throw core::InvalidOptions(
        "loop closure: search_angle_deg = " + std::to_string(search_angle_degrees) +
        " deg; must be <= search_angle_max_deg = " + std::to_string(search_angle_max_degrees) +
        " deg");
  }
}

LoopClosingLocalizer::LoopClosingLocalizer(std::unique_ptr<ScanMatcher> matcher,
                                           const IncrementalLocalizerOptions& localizer_options,
                                           const LoopClosureOptions& options,
                                           const core::Pose2& start)
    : front_end_(std::move(matcher), localizer_options, start), options_(options) {
  options_.Validate();
  if (localizer_options.mode != LocalizerMode::kScanToMap ||
      localizer_options.kept_keyframes != 0) {
    throw core::InvalidOptions(
        "loop closure: the localiser must keep every keyframe (mode = map, kept_keyframes = 0)");
  }
  closure_matcher_ = CreateScanMatcher(options_.closure_solver);
  closure_matcher_->set_scoring_options(front_end_.matcher().scoring_options());
}

LoopClosingLocalizer::~LoopClosingLocalizer() = default;

const LocalizedPose& LoopClosingLocalizer::AddScan(const sensors::LaserScan& scan,
                                                   const core::Pose2& odometry,
                                                   const std::vector<bool>& skip) {
  const LocalizedPose& pose = front_end_.AddScan(scan, odometry, skip);
  if (have_last_pose_) travel_meters_ += pose.pose.TranslationDistance(last_pose_);
  last_pose_ = pose.pose;
  have_last_pose_ = true;
  if (pose.keyframe) {
    AddNode(pose);
    scans_.push_back({static_cast<int>(travel_.size()) - 1, core::Pose2()});
    const int node = scans_.back().node;
    if (!tried_ || travel_meters_ - travel_at_last_try_ >= options_.try_spacing_meters) {
      TryClosures(node);
    }
  } else if (travel_.empty()) {
    scans_.push_back({-1, pose.pose});
  } else {
    const int node = static_cast<int>(travel_.size()) - 1;
    scans_.push_back({node, core::Pose2::Between(graph_.nodes().at(node), pose.pose)});
  }
  return front_end_.trajectory().back();
}

void LoopClosingLocalizer::AddNode(const LocalizedPose& pose) {
  const int node = static_cast<int>(travel_.size());
  if (front_end_.keyframes().size() != travel_.size() + 1 ||
      front_end_.keyframes().back().id != static_cast<std::uint64_t>(node)) {
    throw core::InvalidInput("LoopClosingLocalizer: the front end's keyframes are out of step");
  }
  graph_.SetNode(node, pose.pose);
  travel_.push_back(travel_meters_);
  ++stats_.nodes;
  if (node == 0) return;
  const core::Pose2& from = graph_.nodes().at(node - 1);
  const core::Pose2 step = core::Pose2::Between(from, pose.pose);
  // The floor of every keyframe edge: what odometry alone would say over the step.
  Eigen::Matrix3d information = DiagonalInformation(
      options_.fallback_sigma_per_meter * std::max(step.TranslationDistance({}), 0.1),
      core::DegreesToRadians(options_.fallback_sigma_degrees));
  if (pose.matched && pose.information.cwiseAbs().maxCoeff() > 0.0) {
    // The match's world-frame information in the frame of `from`: Ω_f = Rᵀ Ω_w R.
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    rotation.topLeftCorner<2, 2>() = Eigen::Rotation2Dd(from.theta()).toRotationMatrix();
    information += WithCovarianceFloor(rotation.transpose() * pose.information * rotation,
                                       options_.edge_sigma_meters, options_.edge_sigma_degrees);
  }
  graph_.AddEdge({.from = node - 1, .to = node, .measurement = step, .information = information});
}

void LoopClosingLocalizer::TryClosures(int node) {
  const double since = travel_meters_ - travel_at_last_closure_;
  const double radius =
      std::min(options_.search_radius_max_meters,
               options_.search_radius_meters + options_.search_radius_per_meter * since);
  const double angle =
      std::min(options_.search_angle_max_degrees,
               options_.search_angle_degrees + options_.search_angle_per_meter * since);
  const core::Pose2& current = graph_.nodes().at(node);
  std::vector<std::pair<double, int>> candidates;
  for (int c = 0; c < node; ++c) {
    if (travel_[node] - travel_[c] < options_.min_travel_meters) break;  // travel_ ascends
    const double distance = graph_.nodes().at(c).TranslationDistance(current);
    if (distance <= radius) candidates.push_back({distance, c});
  }
  // Nearest first; a candidate within a local map's reach of a chosen one (the same place seen
  // on the same pass) is skipped, so several candidates are distinct passes.
  std::sort(candidates.begin(), candidates.end());
  std::vector<int> chosen;
  for (const auto& [distance, c] : candidates) {
    if (static_cast<int>(chosen.size()) >= options_.max_candidates) break;
    const bool near_chosen = std::any_of(chosen.begin(), chosen.end(), [&](int other) {
      return std::abs(other - c) <= options_.local_map_half_keyframes;
    });
    if (!near_chosen) chosen.push_back(c);
  }
  if (chosen.empty()) return;  // nothing to verify: the next keyframe may look again
  tried_ = true;
  travel_at_last_try_ = travel_meters_;
  int accepted = 0;
  for (const int c : chosen) {
    if (accepted >= options_.max_closures_per_try) break;
    if (Verify(node, c, radius, angle)) ++accepted;
  }
}

bool LoopClosingLocalizer::Verify(int node, int candidate, double radius_meters,
                                  double angle_degrees) {
  const core::Stopwatch stopwatch;
  ++stats_.tries;
  const core::Pose2& anchor = graph_.nodes().at(candidate);
  const std::vector<Eigen::Vector2d>& source = front_end_.keyframes()[node].points;
  bool accepted = false;
  try {
    const PreparedReference& reference = LocalMap(node, candidate);
    closure_matcher_->set_search_window(
        SearchWindow{.xy_meters = radius_meters, .theta_degrees = angle_degrees});
    closure_matcher_->set_seed(core::DeriveSeed(options_.seed, "loop-closure", node));
    const core::Pose2 guess = core::Pose2::Between(anchor, graph_.nodes().at(node));
    const MatchResult match = closure_matcher_->Match(reference, source, guess);
    const KdTree2& tree = reference.Tree();
    const double max_squared = options_.inlier_distance_meters * options_.inlier_distance_meters;
    size_t inliers = 0;
    for (const Eigen::Vector2d& p : source) {
      if (tree.Nearest(match.pose.TransformPoint(p), max_squared).index >= 0) ++inliers;
    }
    const double overlap = static_cast<double>(inliers) / static_cast<double>(source.size());
    const bool conditioned =
        match.degeneracy && match.degeneracy->condition >= options_.min_condition;
    if (overlap >= options_.min_overlap && conditioned && std::isfinite(match.cost)) {
      const Eigen::Matrix3d information =
          WithCovarianceFloor(PoseInformation(match, core::Pose2()), options_.closure_sigma_meters,
                              options_.closure_sigma_degrees);
      if (IsPositiveDefiniteInformation(information)) {
        const core::Pose2 disagreement =
            core::Pose2::Between(core::Pose2::Between(anchor, graph_.nodes().at(node)), match.pose);
        if (disagreement.TranslationDistance({}) > options_.optimize_disagreement_meters ||
            std::abs(disagreement.theta()) >
                core::DegreesToRadians(options_.optimize_disagreement_degrees)) {
          disagreement_pending_ = true;
        }
        graph_.AddEdge({.from = candidate,
                        .to = node,
                        .measurement = match.pose,
                        .information = information,
                        .loop_closure = true});
        accepted = true;
      }
    }
  } catch (const core::InvalidInput&) {
    // Fewer than two points in the local map or the scan: no closure.
  }
  stats_.closure_seconds += stopwatch.ElapsedSeconds();
  if (!accepted) return false;
  ++stats_.closures;
  travel_at_last_closure_ = travel_meters_;
  if (++closures_since_optimization_ >= options_.optimize_every_closures && disagreement_pending_) {
    Optimize();
  }
  return true;
}

const PreparedReference& LoopClosingLocalizer::LocalMap(int node, int candidate) {
  const int first = std::max(0, candidate - options_.local_map_half_keyframes);
  int last = std::min(node - 1, candidate + options_.local_map_half_keyframes);
  // travel_ ascends: the keyframes too recent to take part are the last ones of the range.
  while (last >= first && travel_[node] - travel_[last] < options_.min_travel_meters) --last;
  const auto it = local_maps_.find(candidate);
  if (it != local_maps_.end() && it->second.first == first && it->second.last == last &&
      it->second.optimizations == stats_.optimizations) {
    return *it->second.reference;
  }
  const auto& keyframes = front_end_.keyframes();
  const core::Pose2& anchor = graph_.nodes().at(candidate);
  std::vector<Eigen::Vector2d> map;
  for (int k = first; k <= last; ++k) {
    const core::Pose2 into_anchor = core::Pose2::Between(anchor, graph_.nodes().at(k));
    for (const Eigen::Vector2d& p : keyframes[k].points)
      map.push_back(into_anchor.TransformPoint(p));
  }
  // Throws core::InvalidInput for fewer than two points (the caller's: no closure).
  auto reference = std::make_unique<PreparedReference>(map, closure_matcher_->scoring_options());
  constexpr size_t kCachedLocalMaps = 16;
  if (it == local_maps_.end() && local_maps_.size() >= kCachedLocalMaps) {
    local_maps_.erase(local_maps_.begin());
  }
  CachedLocalMap& cached = local_maps_[candidate];
  cached = {.first = first,
            .last = last,
            .optimizations = stats_.optimizations,
            .reference = std::move(reference)};
  return *cached.reference;
}

void LoopClosingLocalizer::Optimize() {
  const core::Stopwatch stopwatch;
  stats_.last = graph_.Optimize(options_.graph);
  ++stats_.optimizations;
  closures_since_optimization_ = 0;
  disagreement_pending_ = false;
  std::map<std::uint64_t, core::Pose2> poses;
  for (const auto& [id, pose] : graph_.nodes()) poses[static_cast<std::uint64_t>(id)] = pose;
  const Attachment& latest = scans_.back();
  front_end_.MoveKeyframes(
      poses, latest.node < 0 ? latest.offset : graph_.nodes().at(latest.node) * latest.offset);
  stats_.optimize_seconds += stopwatch.ElapsedSeconds();
}

void LoopClosingLocalizer::Finish() {
  if (closures_since_optimization_ > 0) Optimize();
}

std::vector<core::Pose2> LoopClosingLocalizer::Poses() const {
  std::vector<core::Pose2> poses;
  poses.reserve(scans_.size());
  for (const Attachment& a : scans_) {
    poses.push_back(a.node < 0 ? a.offset : graph_.nodes().at(a.node) * a.offset);
  }
  return poses;
}

}  // namespace omnilrf::solvers
