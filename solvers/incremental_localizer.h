// Incremental scan-matching localisation (thesis §3.2 and §5.3.1: the robot's encoder pose
// corrected scan by scan with PSO or ICP; no loop closure). Works with any ScanMatcher of the
// registry, so every solver is compared on the same pipeline.
//
// Per scan k with odometry o_k: the odometry increment Δ = o_{k−1}⁻¹ o_k predicts the pose
// P = T_{k−1} Δ, and the solver matches scan k against a reference moved into P's frame, from
// the identity as initial guess. The reference is
//  - kScanToScan: the newest keyframe's scan;
//  - kScanToMap: the points of the `local_map_keyframes` keyframes nearest to the prediction P
//    among all kept keyframes (a growing map: when the robot comes back to a place it matches
//    against what it saw there before, as Hector mapping's scan-to-map matching does, Kohlbrecher
//    et al. 2011; there is no loop closure, no pose is ever changed afterwards). With
//    `kept_keyframes` = `local_map_keyframes` it is the map of the recent scans (the submap of
//    Hess et al. 2016 without its probability grid).
// A scan becomes a keyframe when it is `keyframe_distance_meters` or `keyframe_angle_degrees`
// away from the previous keyframe (Konolige & Agrawal 2008's keyframe rule), so a slow or
// standing robot does not drift by matching noise against noise.
//
// Guarding against bad matches (a motion prior in its simplest form):
//  - cost above max_cost_fraction·τ² (τ the shared objective's truncation), a correction of the
//    prediction beyond max_correction_meters + max_correction_per_meter·|Δ| or
//    max_correction_degrees, or a solver error → the prediction is kept (fallback to odometry);
//  - a degenerate match (MatchResult::degeneracy, e.g. a featureless corridor) is counted and
//    flagged; with project_degenerate it keeps the solver's correction only across the weakest
//    direction, the odometry along it (off by default: on the real logs it put odometry's
//    heading errors back in);
//  - with odometry_sigma_per_meter > 0 the match is fused with the odometry increment as two
//    Gaussian measurements of the correction: the match's information is Degeneracy's
//    Σ JᵢᵀJᵢ over its mean squared residual, the odometry's diagonal from its σ's; the fused
//    correction (Ω_match + Ω_odometry)⁻¹ Ω_match δ_match keeps the odometry exactly where the
//    scan says nothing (a corridor's length) and the match where it is sure (its width, the
//    heading), with every direction in between weighed instead of a yes/no degeneracy test.
//
// Judging each match (a doubtful match is retried by a global matcher, then kept or dropped):
//  - the odometry's noise is learned from the log: every accepted, well-conditioned match's
//    correction of the prediction is a sample of the odometry's error over that increment, and
//    the variance rates (m² per metre travelled, rad² per radian turned) follow their running
//    mean from a prior (`odometry_noise_*`), each sample winsorised at 3σ so one bad match
//    cannot inflate them; the variance accumulates over scans without an accepted match;
//  - a match is doubtful when its correction c is implausible for the odometry,
//    cᵀ (Σ_odometry + Ω_match⁻¹)⁻¹ c > judge_sigmas² (the innovation test of a Kalman filter;
//    Ω_match the match's information, so a corridor's free direction is not held against it),
//    or fewer than `min_overlap` of its points lie within `inlier_distance_meters` of the map;
//  - a doubtful match is retried by `retry_solver` (a global matcher of the registry) over a
//    window of retry_window_sigmas σ of the accumulated odometry uncertainty around the
//    prediction (Olson 2009's correlative search, sized as Cartographer's real-time correlative
//    matcher is, by what odometry cannot rule out); the retry is kept when its overlap passes,
//    otherwise the prediction is (and the uncertainty keeps growing until a match is accepted);
//  - before judging, when that window's heading half-width exceeds presearch_window_deg (a start
//    the odometry cannot place inside a local matcher's basin), the retry solver searches the
//    window and the local matcher runs from its answer too; the clearly cheaper match is judged.
//
// Poses are of the sensor; with the LRF at the robot centre (the simulator, the benchmark logs)
// they are the robot's. Deterministic for deterministic solvers; stochastic solvers are
// re-seeded per scan from (seed, scan index). Not thread-safe.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "models/core/pose2.h"
#include "models/sensors/laser_scan.h"
#include "solvers/kd_tree.h"
#include "solvers/scan_matcher.h"

namespace omnilrf::solvers {

enum class LocalizerMode { kScanToScan, kScanToMap };
// "scan", "map".
const char* ToString(LocalizerMode mode);
// Throws core::InvalidOptions for another name.
LocalizerMode LocalizerModeFromString(std::string_view name);
// The option-reader forms (solvers/option_schema.h).
bool FromString(std::string_view text, LocalizerMode* mode);
std::string KnownValues(LocalizerMode);

struct IncrementalLocalizerOptions {
  LocalizerMode mode = LocalizerMode::kScanToMap;
  // 1 m / 5°. Each keyframe freezes the error of the match that made it, so the map's drift is
  // a random walk with one step per keyframe, and the `local_map_keyframes` nearest keyframes
  // span that many keyframe distances of path. At 0.2 m the 15-keyframe map covered 3 m of a
  // corridor and FR079's heading drifted 20° over the log (relation error 0.62 m); from 0.75 m
  // up to 2 m the three benchmark logs stay within 0.044-0.070 m (intel's scans are 0.55 m
  // apart, so every scan is a keyframe at any of these).
  double keyframe_distance_meters = 1.0;
  double keyframe_angle_degrees = 5.0;
  // Map mode: keyframes in the reference, the nearest to the prediction. 15 (≈ 8 m of intel's
  // travel, 15 m of a corridor): on the intel relations 12, 15 and 20 give the same error, 7
  // fails at turns.
  int local_map_keyframes = 15;
  // Map mode: the reference (its merged points, distance field and overlap kd-tree) is rebuilt
  // when this many of the keyframes nearest to the prediction are not in it (1 = whenever the
  // nearest set changes; 0 = for every scan, in its prediction's frame); until then scans match
  // against the prepared reference, moved into their prediction's frame. Building the fields of
  // ~15 keyframes is most of a scan's time.
  int map_rebuild_keyframes = 1;
  // Map mode: keyframes remembered (the newest; 0 = all, a growing map). On intel, the growing
  // map halves the relation error of the recent-keyframes map (10 kept).
  int kept_keyframes = 0;
  // A match costing more than this fraction of τ² (the cost of a point with no counterpart) is
  // rejected. 1 = never: a fallback to wheel odometry costs more than a poor match (intel's
  // odometry errs by 2.7° per step on average), and points newly seen outside the map's
  // coverage raise a good match's cost as much as misalignment does.
  double max_cost_fraction = 1.0;
  // Corrections of the odometry prediction beyond max_correction_meters +
  // max_correction_per_meter · |odometry increment| or max_correction_degrees are rejected as
  // jumps. 1 m / 30° by default: on intel (scans 0.55 m apart, odometry off by up to 0.22 m and
  // 10°) every fallback to odometry costs more than a match does, and a tighter gate (0.1 m +
  // 0.3 per metre) triples the relation error; dense scans, where a larger correction can only
  // be a match sliding along a corridor, want the tight gate (table-5.7/5.8 use it).
  double max_correction_meters = 1.0;
  double max_correction_per_meter = 0.0;
  double max_correction_degrees = 30.0;
  // Keep odometry along the weakest direction of a degenerate match. Off: the weakest direction
  // is often mostly rotation, and restoring odometry's heading there is worse than the match
  // (on intel it doubles the relation error).
  bool project_degenerate = false;
  // A match is degenerate when Degeneracy::condition (λ_min / λ_max) is below this.
  double degenerate_condition = Degeneracy::kDegenerateCondition;
  // Fusion with the odometry increment (0 = off): the match's information (Degeneracy, scaled by
  // the match's mean squared residual) and the odometry's, σ = odometry_sigma + this · |Δ| for
  // translation and odometry_sigma_degrees + odometry_sigma_per_degree · |Δθ| for the heading,
  // are combined direction by direction, so a direction the scan does not constrain keeps the
  // odometry and the others the match.
  double odometry_sigma_per_meter = 0.0;
  double odometry_sigma_meters = 0.002;
  double odometry_sigma_degrees = 0.5;
  double odometry_sigma_per_degree = 0.2;
  // Source points farther than this from every reference point at the initial guess are left
  // out of the match (0 = keep all). The shared objective charges an unmatched point τ², so in
  // a corridor the points the robot newly sees ahead (outside the reference's coverage) pull
  // the match back towards the reference pose by whole decimetres; trimming them at the guess
  // removes that pull (the overlap trimming of Chetverikov et al. 2002's trimmed ICP). 1 m
  // keeps the points of a prediction a few degrees off (0.3 m lost them at intel's turns).
  double overlap_trim_meters = 1.0;
  // Points beyond this range are not used (0 = all): at grazing incidence far wall samples are
  // metres apart and alias the distance field.
  double max_range_meters = 0.0;
  // Points whose nearer scan neighbour is farther than this are not used (0 = all). A wall seen
  // at grazing incidence is sampled at the beam angles, r·Δα/cos(incidence) apart: beyond the
  // field's segment gap the samples stay dots, and a scan taken elsewhere along the wall puts
  // its own dots at the same beam angles, so the objective prefers the reference's pose and a
  // corridor drive is lost scan by scan (table-5.8: every solver kept 0-1 cm of each 4.5 cm
  // step). Depth edges keep their near side, whose neighbour is close.
  double max_point_spacing_meters = 0.0;
  // The same rule scaled by the beam spacing: a point whose nearer scan neighbour is farther
  // than r·Δα / cos(max_incidence) lies on a surface seen more obliquely than this (0 = off).
  // Unlike the fixed spacing it keeps far walls of a 1° scan and drops near grazing ones of a
  // 0.5° scan alike.
  double max_incidence_degrees = 0.0;
  // Source points per match (evenly strided; 0 = all): bounds the cost of 0.25° scans.
  int max_source_points = 0;
  // The odometry noise prior (σ over one metre travelled, over one radian turned, and the
  // heading's σ per metre of travel): generous, since a too-small prior judges good matches
  // doubtful until the rates are learned; learn_rate the running mean's weight (0 = keep the
  // prior). The floor terms keep a standing robot's σ above the matches' own noise.
  double odometry_noise_m_per_sqrt_m = 0.1;
  double odometry_noise_deg_per_sqrt_deg = 1.0;
  double odometry_noise_learn_rate = 0.05;
  // Innovation gate: a correction beyond this Mahalanobis distance is doubtful (4: χ²(3) 0.1 %).
  double judge_sigmas = 4.0;
  // Overlap gate: the fraction of a match's source points within inlier_distance of the map.
  // 0 = off.
  // 0.5: a good match of intel's scans, 0.55 m apart, keeps ≥ 0.6 of its points within 0.1 m
  // (median 0.94); a match slid 0.7 m along fr079's corridor keeps 0.37.
  double min_overlap = 0.5;
  double inlier_distance_meters = 0.1;
  // Presearch: when the retry window's heading half-width (retry_window_sigmas σ of the
  // odometry's heading uncertainty) exceeds this, the odometry cannot rule out a start outside a
  // local matcher's basin — about 10° (real-basin-intel: the local field matcher converges from
  // 0.3 m / 10° in 95 % of intel's pairs, from 1 m / 30° in 59 %) — so the retry solver searches
  // that window first and the local matcher is also run from its answer; the second match
  // replaces the first only when it costs less than presearch_cost_fraction of it (an order of
  // magnitude: along a corridor, or among clutter, two starts give matches within a few times
  // each other's cost, and there the one from the odometry stands — at 0.5 a few such swaps on
  // intel's recorded odometry cost 2 mm of relation error). Measured on intel with slipping
  // odometry, seed 7: a turn predicted 15° off converged to a match with half its points
  // unmatched (cost 47× the log's median) that bent the rest of the map (0.80 m relation error;
  // 0.065 m with the presearch; every other seed of 0-10 on intel and 0-6 on aces, and fr079,
  // the same or better). 0 = off.
  double presearch_window_degrees = 10.0;
  double presearch_cost_fraction = 0.1;
  // The global matcher retrying a doubtful match ("" = none: a doubtful match falls back to the
  // prediction). Created from the registry with its defaults.
  std::string retry_solver = "correlative";
  // The retry's window: this many σ of the accumulated odometry uncertainty, within the bounds.
  double retry_window_sigmas = 4.0;
  double retry_window_min_meters = 0.1;
  double retry_window_max_meters = 2.0;
  double retry_window_min_degrees = 2.0;
  double retry_window_max_degrees = 45.0;
  // Base seed of stochastic solvers; scan k uses core::DeriveSeed(seed, "localizer", k).
  std::uint64_t seed = 1;
  template <typename Visitor>
  void Visit(Visitor& v) {
    v("mode", mode, "", "scan: scan-to-keyframe | map: scan-to-map");
    v({"keyframe_distance_m", "keyframe_distance"}, keyframe_distance_meters, "m",
      "new keyframe after this travel", core::AtLeast(0.0));
    v({"keyframe_angle_deg", "keyframe_angle"}, keyframe_angle_degrees, "deg",
      "new keyframe after this turn", core::AtLeast(0.0));
    v("local_map_keyframes", local_map_keyframes, "keyframes",
      "map mode: keyframes nearest to the prediction in the reference", core::AtLeast(1));
    v("map_rebuild_keyframes", map_rebuild_keyframes, "keyframes",
      "map mode: rebuild the reference when this many nearest keyframes are new", core::AtLeast(0));
    v("kept_keyframes", kept_keyframes, "keyframes", "map mode: keyframes kept (0 = all)",
      core::AtLeast(0));
    v("max_cost_fraction", max_cost_fraction, "", "reject matches costing more than this tau^2",
      core::InHalfOpenRange(0.0, 1.0));
    v({"max_correction_m", "max_correction"}, max_correction_meters, "m",
      "reject larger corrections of odometry", core::GreaterThan(0.0));
    v({"max_correction_m_per_m", "max_correction_per_meter"}, max_correction_per_meter, "m/m",
      "... plus this per metre of odometry", core::AtLeast(0.0));
    v({"max_correction_deg", "max_correction_angle"}, max_correction_degrees, "deg",
      "reject larger corrections of odometry", core::GreaterThan(0.0));
    v("project_degenerate", project_degenerate, "", "keep odometry along a degenerate direction");
    v("degenerate_condition", degenerate_condition, "", "degenerate below this condition",
      core::InRange(0.0, 1.0));
    v({"odometry_sigma_m_per_m", "odometry_sigma_per_meter"}, odometry_sigma_per_meter, "m/m",
      "fuse with odometry: its translation sigma per metre (0 = no fusion)", core::AtLeast(0.0));
    v({"odometry_sigma_m", "odometry_sigma"}, odometry_sigma_meters, "m",
      "fusion: odometry translation sigma floor", core::GreaterThan(0.0));
    v({"odometry_sigma_deg", "odometry_sigma_angle"}, odometry_sigma_degrees, "deg",
      "fusion: odometry heading sigma floor", core::GreaterThan(0.0));
    v({"odometry_sigma_deg_per_deg", "odometry_sigma_per_degree"}, odometry_sigma_per_degree,
      "deg/deg", "fusion: odometry heading sigma per degree turned", core::AtLeast(0.0));
    v({"overlap_trim_m", "overlap_trim"}, overlap_trim_meters, "m",
      "drop source points this far from the reference", core::AtLeast(0.0));
    v({"max_range_m", "max_range"}, max_range_meters, "m", "ignore farther readings (0 = none)",
      core::AtLeast(0.0));
    v({"max_point_spacing_m", "max_point_spacing"}, max_point_spacing_meters, "m",
      "ignore readings this far from both scan neighbours (0 = none)", core::AtLeast(0.0));
    v("max_incidence_deg", max_incidence_degrees, "deg",
      "ignore readings on surfaces seen more obliquely than this (0 = none)",
      core::InRange(0.0, 90.0));
    v("max_source_points", max_source_points, "points", "source points per match (0 = all)",
      core::AtLeast(0));
    v("odometry_noise_m_per_sqrt_m", odometry_noise_m_per_sqrt_m, "m/sqrt(m)",
      "judge: prior odometry translation sigma over 1 m", core::GreaterThan(0.0));
    v("odometry_noise_deg_per_sqrt_deg", odometry_noise_deg_per_sqrt_deg, "deg/sqrt(deg)",
      "judge: prior odometry heading sigma over 1 deg", core::GreaterThan(0.0));
    v("odometry_noise_learn_rate", odometry_noise_learn_rate, "",
      "judge: weight of each match in the learned odometry noise (0 = prior)",
      core::InRange(0.0, 1.0));
    v("judge_sigmas", judge_sigmas, "sigma",
      "judge: a correction beyond this Mahalanobis distance is doubtful (0 = never)",
      core::AtLeast(0.0));
    v("min_overlap", min_overlap, "", "judge: doubtful below this fraction of inliers (0 = off)",
      core::InRange(0.0, 1.0));
    v("inlier_distance_m", inlier_distance_meters, "m", "judge: an inlier is this near the map",
      core::GreaterThan(0.0));
    v("presearch_window_deg", presearch_window_degrees, "deg",
      "presearch: the retry solver searches first above this heading window (0 = off)",
      core::AtLeast(0.0));
    v("presearch_cost_fraction", presearch_cost_fraction, "",
      "presearch: its match replaces the odometry's below this fraction of its cost",
      core::InRange(0.0, 1.0));
    v("retry_solver", retry_solver, "", "global matcher retrying a doubtful match (\"\" = none)");
    v("retry_window_sigmas", retry_window_sigmas, "sigma",
      "retry window: odometry sigmas since the last accepted match", core::GreaterThan(0.0));
    v("retry_window_min_m", retry_window_min_meters, "m", "retry window: x/y half-width floor",
      core::GreaterThan(0.0));
    v("retry_window_max_m", retry_window_max_meters, "m", "retry window: x/y half-width cap",
      core::GreaterThan(0.0));
    v("retry_window_min_deg", retry_window_min_degrees, "deg",
      "retry window: heading half-width floor", core::InRange(0.0, 180.0));
    v("retry_window_max_deg", retry_window_max_degrees, "deg",
      "retry window: heading half-width cap", core::InRange(0.0, 180.0));
    v("seed", seed, "", "base seed of stochastic solvers");
  }
  // Throws core::InvalidOptions naming the key, value, unit and rule.
  void Validate() const;
};

struct LocalizedPose {
  double time_seconds = 0.0;
  core::Pose2 pose;         // estimate, world (= first odometry) frame
  bool matched = false;     // false: the odometry prediction was kept
  bool degenerate = false;  // the match was degenerate (projected with project_degenerate)
  bool keyframe = false;
  double cost = 0.0;         // the match's shared-objective cost (m²), 0 when not matched
  bool doubtful = false;     // the first match failed the judge (see the class comment)
  bool retried = false;      // ... and the retry solver's match was kept
  bool presearched = false;  // the match came from the presearch's start (see the options)
  double overlap = 0.0;      // the kept (or last tried) match's inlier fraction
  double mahalanobis = 0.0;  // the first match's correction, in odometry σ (innovation test)
  // The kept match's information of the pose's (x, y, θ) in the world frame (m⁻², m⁻¹rad⁻¹,
  // rad⁻²): Degeneracy's Σ JᵢᵀJᵢ over the match's mean squared residual; zero when not matched.
  // A pose graph weighs the keyframe edges with it (solvers/loop_closing_localizer.h).
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
};

struct LocalizerStats {
  int scans = 0;
  int matched = 0;
  int fallbacks = 0;  // rejected matches and solver errors
  int degenerate = 0;
  int keyframes = 0;
  int reference_builds = 0;  // references (fields) built
  int doubtful = 0;          // matches the judge doubted (retried when a retry solver is set)
  int retried = 0;           // doubtful matches replaced by the retry solver's
  int presearches = 0;       // presearches run (presearch_window_deg)
  int presearched = 0;       // ... whose match replaced the one from the odometry's start
  // The learned odometry noise at the end (σ over 1 m travelled, σ over 1° turned).
  double odometry_noise_m_per_sqrt_m = 0.0;
  double odometry_noise_deg_per_sqrt_deg = 0.0;
  double match_seconds = 0.0;
};

// A match's information of the pose's (x, y, θ) (m⁻², m⁻¹rad⁻¹, rad⁻²), in the frame the
// reference is expressed relative to `reference_frame` (the world, when the reference's points are
// in `reference_frame`'s frame): Degeneracy's Σ JᵢᵀJᵢ over the match's mean squared residual
// (floored at 5 mm). Zero without a degeneracy.
Eigen::Matrix3d PoseInformation(const MatchResult& match, const core::Pose2& reference_frame);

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

  struct Keyframe {
    core::Pose2 pose;
    std::vector<Eigen::Vector2d> points;  // sensor frame
    std::uint64_t id = 0;                 // in order of creation, from 0
  };
  // The kept keyframes, oldest first (the map).
  const std::deque<Keyframe>& keyframes() const { return keyframes_; }
  // Moves the map: every kept keyframe whose id is in `poses` takes that pose, and the latest
  // scan's pose (from which the next scan is predicted) becomes `latest_pose`; the reference is
  // rebuilt at the next scan. A pose graph calls this after an optimisation.
  void MoveKeyframes(const std::map<std::uint64_t, core::Pose2>& poses,
                     const core::Pose2& latest_pose);

 private:
  // The reference: the chosen keyframes' points merged in the frame of `anchor` (the prediction
  // of the scan that built it) and their prepared reference, whose kd-tree serves the overlap
  // trim and any ICP matcher alike.
  struct Reference {
    std::vector<std::uint64_t> keyframe_ids;  // ascending
    core::Pose2 anchor;
    std::unique_ptr<PreparedReference> prepared;
  };
  // The keyframes the reference of a scan predicted at `prediction` is made of (ascending ids).
  std::vector<std::uint64_t> ChooseKeyframes(const core::Pose2& prediction) const;
  // Rebuilds reference_ when map_rebuild_keyframes of the chosen keyframes are not in it; false
  // when the reference has fewer than two points.
  bool UpdateReference(const core::Pose2& prediction);
  void AddKeyframe(const core::Pose2& pose, std::vector<Eigen::Vector2d> points);
  // The retry solver's window: retry_window_sigmas σ of the odometry's uncertainty since the last
  // accepted match, within the options' bounds.
  SearchWindow RetryWindow() const;
  // A doubtful match retried by the retry solver over the odometry's uncertainty window; true
  // (and `match`, `result` updated) when the retry's overlap passes.
  bool Retry(std::span<const Eigen::Vector2d> source, const core::Pose2& guess, size_t index,
             MatchResult* match, LocalizedPose* result);
  // The keyframe rule on `result`'s estimate; keeps the newest keyframes the mode asks for.
  void MaybeAddKeyframe(LocalizedPose* result, std::vector<Eigen::Vector2d> points);

  // The odometry's variance over `increment`: translation per axis (m²) and heading (rad²).
  Eigen::Vector2d OdometryVariance(const core::Pose2& increment) const;
  // Innovation test statistic (squared Mahalanobis distance) of a match's correction.
  double Innovation(const core::Pose2& corrected, const core::Pose2& guess,
                    const MatchResult& match) const;
  double Overlap(const core::Pose2& pose, std::span<const Eigen::Vector2d> source) const;
  void LearnOdometryNoise(const core::Pose2& corrected, const core::Pose2& guess,
                          const core::Pose2& increment);

  std::unique_ptr<ScanMatcher> matcher_;
  std::unique_ptr<ScanMatcher> retry_matcher_;  // null without a retry solver
  IncrementalLocalizerOptions options_;
  // Learned variance rates: m² per metre (per axis), rad² per radian.
  double translation_rate_ = 0.0;
  double rotation_rate_ = 0.0;
  // The odometry's variance since the last accepted match (m² per axis, rad²).
  Eigen::Vector2d accumulated_variance_ = Eigen::Vector2d::Zero();
  core::Pose2 start_;
  core::Pose2 previous_odometry_;
  std::deque<Keyframe> keyframes_;  // oldest first
  std::uint64_t next_keyframe_id_ = 0;
  Reference reference_;
  std::vector<LocalizedPose> trajectory_;
  LocalizerStats stats_;
};

}  // namespace omnilrf::solvers
