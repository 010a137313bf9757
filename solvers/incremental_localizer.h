// Incremental scan-matching localisation (thesis §3.2 and §5.3.1: the robot's encoder pose
// corrected scan by scan with PSO or ICP; no loop closure). Works with any ScanMatcher of the
// registry, so every solver is compared on the same pipeline.
//
// Per scan k with odometry o_k: the odometry increment Δ = o_{k−1}⁻¹ o_k predicts the pose
// P = T_{k−1} Δ, and the solver matches scan k against a reference from the initial guess
// K⁻¹ P (K the newest keyframe's pose). The reference is
//  - kScanToScan: the newest keyframe's scan;
//  - kScanToMap: the points of the newest `local_map_keyframes` keyframes, moved into K's frame
//    (a local map; "the recent scans" of the issue, the submap of Hess et al. 2016 without its
//    probability grid).
// A scan becomes a keyframe when it is `keyframe_distance_meters` or `keyframe_angle_degrees`
// away from the previous keyframe (Konolige & Agrawal 2008's keyframe rule), so a slow or
// standing robot does not drift by matching noise against noise.
//
// Guarding against bad matches (a motion prior in its simplest form):
//  - cost above max_cost_fraction·τ² (τ the shared objective's truncation), a correction of the
//    prediction beyond max_correction_{meters,degrees}, or a solver error → the prediction is
//    kept (fallback to odometry);
//  - a degenerate match (MatchResult::degeneracy, e.g. a featureless corridor) keeps the
//    solver's correction only across the weakest direction, the odometry along it.
//
// Poses are of the sensor; with the LRF at the robot centre (the simulator, the benchmark logs)
// they are the robot's. Deterministic for deterministic solvers; stochastic solvers are
// re-seeded per scan from (seed, scan index). Not thread-safe.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <string_view>
#include <vector>

#include "models/core/pose2.h"
#include "models/sensors/laser_scan.h"
#include "solvers/scan_matcher.h"

namespace omnilrf::solvers {

enum class LocalizerMode { kScanToScan, kScanToMap };
// "scan", "map".
std::string_view ToString(LocalizerMode mode);
// Throws core::InvalidOptions for another name.
LocalizerMode LocalizerModeFromString(std::string_view name);

struct IncrementalLocalizerOptions {
  LocalizerMode mode = LocalizerMode::kScanToMap;
  // 0.2 m / 5°: close enough that consecutive keyframes overlap almost completely, far enough
  // that their noise is independent.
  double keyframe_distance_meters = 0.2;
  double keyframe_angle_degrees = 5.0;
  // Map mode: 10 keyframes ≈ 2 m of travel, as much as odometry-free drift stays consistent.
  int local_map_keyframes = 10;
  // A match costing more than this fraction of τ² (the cost of a point with no counterpart) is
  // rejected: most points then lie far from the reference.
  double max_cost_fraction = 0.4;
  // Corrections of the odometry prediction beyond these are rejected as jumps: wheel odometry
  // does not err by a metre or 30° between two scans.
  double max_correction_meters = 1.0;
  double max_correction_degrees = 30.0;
  // Keep odometry along the weakest direction of a degenerate match.
  bool project_degenerate = true;
  // Source points farther than this from every reference point at the initial guess are left
  // out of the match (0 = keep all). The shared objective charges an unmatched point τ², so in
  // a corridor the points the robot newly sees ahead (outside the reference's coverage) pull
  // the match back towards the reference pose by whole decimetres; trimming them at the guess
  // removes that pull (the overlap trimming of Chetverikov et al. 2002's trimmed ICP).
  double overlap_trim_meters = 0.3;
  // Points beyond this range are not used (0 = all): at grazing incidence far wall samples are
  // metres apart and alias the distance field.
  double max_range_meters = 0.0;
  // Source points per match (evenly strided; 0 = all): bounds the cost of 0.25° scans.
  int max_source_points = 0;
  // Base seed of stochastic solvers; scan k uses core::DeriveSeed(seed, "localizer", k).
  std::uint64_t seed = 1;
  // Throws core::InvalidOptions("IncrementalLocalizerOptions::<field> = <value>; must be ...").
  void Validate() const;
};

struct LocalizedPose {
  double time_seconds = 0.0;
  core::Pose2 pose;         // estimate, world (= first odometry) frame
  bool matched = false;     // false: the odometry prediction was kept
  bool degenerate = false;  // the match was degenerate (projected)
  bool keyframe = false;
  double cost = 0.0;  // the match's shared-objective cost (m²), 0 when not matched
};

struct LocalizerStats {
  int scans = 0;
  int matched = 0;
  int fallbacks = 0;  // rejected matches and solver errors
  int degenerate = 0;
  int keyframes = 0;
  double match_seconds = 0.0;
};

class IncrementalLocalizer {
 public:
  // `start` is the pose given to the first scan (usually its odometry or the known start).
  IncrementalLocalizer(std::unique_ptr<ScanMatcher> matcher,
                       const IncrementalLocalizerOptions& options = {},
                       const core::Pose2& start = core::Pose2());

  // Localises the next scan. `odometry` is the raw odometry at the scan's time; `skip` (empty or
  // one per beam) drops beams from both matching and the keyframes (e.g. pedestrians).
  const LocalizedPose& AddScan(const sensors::LaserScan& scan, const core::Pose2& odometry,
                               const std::vector<bool>& skip = {});

  const std::vector<LocalizedPose>& trajectory() const { return trajectory_; }
  const LocalizerStats& stats() const { return stats_; }
  const ScanMatcher& matcher() const { return *matcher_; }

 private:
  struct Keyframe {
    core::Pose2 pose;
    std::vector<Eigen::Vector2d> points;  // sensor frame
  };
  std::vector<Eigen::Vector2d> Reference() const;

  std::unique_ptr<ScanMatcher> matcher_;
  IncrementalLocalizerOptions options_;
  core::Pose2 start_;
  core::Pose2 previous_odometry_;
  std::deque<Keyframe> keyframes_;
  std::vector<LocalizedPose> trajectory_;
  LocalizerStats stats_;
};

}  // namespace omnilrf::solvers
