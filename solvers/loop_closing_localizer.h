// Scan-to-map localisation with loop closure: the incremental localiser as the front end and a
// 2D pose graph of its keyframes as the back end (graph SLAM as in Lu & Milios 1997, Kümmerle et
// al. 2009; the candidate search and its verification by a correlative match as in Olson 2009 and
// Hess et al. 2016 §V-C, Cartographer's constraint builder).
//
// Every keyframe of the front end is a node. Consecutive keyframes are joined by an edge with
// their relative pose as the front end estimated it, weighed with the match's information
// (LocalizedPose::information) plus a covariance floor, since consecutive matches against the
// same map are not independent. At keyframes `try_spacing_m` apart along the path the older
// keyframes — at least `min_travel_meters` of path back, so not the recent ones — within the
// search radius of the current estimate are candidates; the radius grows with the path
// travelled since the last accepted closure (what the drift can have reached). The nearest
// `max_candidates` are verified, each by a global match (`closure_solver` from the registry,
// correlative by default, over the same window) of the keyframe's scan against a local map of
// the candidate's neighbouring keyframes, accepted when its overlap passes `min_overlap` and it
// is not degenerate (a corridor cannot fix its own length). An accepted closure is an edge with a
// Cauchy loss (solvers/pose_graph.h), so a wrong one that passes is down-weighted.
//
// The graph is optimised every `optimize_every_closures` closures and once at the end
// (Finish()); after an optimisation the front end's keyframes (its map) take the graph's poses,
// and every scan's pose is its keyframe's optimised pose composed with its original offset from
// that keyframe. Deterministic for deterministic solvers (stochastic ones are seeded from
// (seed, keyframe)). Not thread-safe.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "models/core/option_schema.h"
#include "models/core/pose2.h"
#include "solvers/incremental_localizer.h"
#include "solvers/pose_graph.h"

namespace omnilrf::solvers {

struct LoopClosureOptions {
  // Global matcher verifying a candidate (a registry name, with its defaults).
  std::string closure_solver = "correlative";
  // Try closing at a keyframe this far along the path from the previous try (0 = at every
  // keyframe): a distance, so logs with sparse and dense keyframes are treated alike; each try
  // costs a global match. 0: on the three benchmark logs any spacing cost accuracy.
  double try_spacing_meters = 0.0;
  // Candidates lie at least this far back along the path (the recent keyframes are the front
  // end's map already).
  double min_travel_meters = 5.0;
  // The search radius around the current estimate, and the correlative window's x/y half-width:
  // the base, plus this per metre travelled since the last accepted closure (drift), capped.
  double search_radius_meters = 1.0;
  double search_radius_per_meter = 0.02;
  double search_radius_max_meters = 3.0;
  // The window's heading half-width, growing the same way.
  double search_angle_degrees = 10.0;
  double search_angle_per_meter = 0.2;
  double search_angle_max_degrees = 30.0;
  // Candidates verified per try, nearest first (distinct passes), and closures accepted per try:
  // a place seen on several earlier passes is tied to each of them, so one bad closure is
  // outvoted and the graph is stiffer between passes (3 and 3 lowered the relation error on all
  // three benchmark logs against 1 and 1; 5 and 5 gained nothing more).
  int max_candidates = 3;
  int max_closures_per_try = 3;
  // The local map of a candidate: its keyframes within this many ids either side.
  int local_map_half_keyframes = 5;
  // Verification: fraction of the scan's points within inlier_distance of the local map.
  double min_overlap = 0.7;
  double inlier_distance_meters = 0.1;
  // A closure whose match is degenerate below this condition is rejected.
  double min_condition = Degeneracy::kDegenerateCondition;
  // Covariance floors added to the matches' own (keyframe edges, closure edges): σ in m and deg.
  // A keyframe edge's match is against a map the previous keyframes built, so consecutive edges'
  // errors are correlated and their own information overstates them; a floor of a few
  // centimetres and most of a degree (the front end's typical relative error over a keyframe
  // step, 1 m with the front end's default keyframes) lets the closures bend the chain where it
  // drifted. 5 cm: 4 to 7 cm give the same relation errors on the three benchmark logs.
  double edge_sigma_meters = 0.05;
  double edge_sigma_degrees = 0.75;
  double closure_sigma_meters = 0.03;
  double closure_sigma_degrees = 0.5;
  // A keyframe edge without a match (an odometry fallback): σ per metre of the step.
  double fallback_sigma_per_meter = 0.1;
  double fallback_sigma_degrees = 2.0;
  // Optimise the graph after this many accepted closures (and once at the end), when one of them
  // disagrees with the graph as it stands by more than these (closures that agree, as on a pass
  // along an already corrected corridor, change nothing worth an optimisation now).
  int optimize_every_closures = 5;
  double optimize_disagreement_meters = 0.05;
  double optimize_disagreement_degrees = 1.0;
  PoseGraphOptions graph;
  std::uint64_t seed = 1;

  template <typename Visitor>
  void Visit(Visitor& v) {
    v("closure_solver", closure_solver, "", "global matcher verifying a loop-closure candidate");
    v("try_spacing_m", try_spacing_meters, "m",
      "look for closures at keyframes this far apart along the path", core::AtLeast(0.0));
    v("min_travel_m", min_travel_meters, "m", "candidates lie this far back along the path",
      core::GreaterThan(0.0));
    v("search_radius_m", search_radius_meters, "m", "search radius (and window) at a closure",
      core::GreaterThan(0.0));
    v("search_radius_m_per_m", search_radius_per_meter, "m/m",
      "... growing by this per metre since the last closure", core::AtLeast(0.0));
    v("search_radius_max_m", search_radius_max_meters, "m", "... up to this",
      core::GreaterThan(0.0));
    v("search_angle_deg", search_angle_degrees, "deg", "heading window at a closure",
      core::InRange(0.0, 180.0));
    v("search_angle_deg_per_m", search_angle_per_meter, "deg/m",
      "... growing by this per metre since the last closure", core::AtLeast(0.0));
    v("search_angle_max_deg", search_angle_max_degrees, "deg", "... up to this",
      core::InRange(0.0, 180.0));
    v("max_candidates", max_candidates, "keyframes", "candidates verified per try, nearest first",
      core::AtLeast(1));
    v("max_closures_per_try", max_closures_per_try, "closures",
      "closures accepted per try (the rest of the candidates are skipped)", core::AtLeast(1));
    v("local_map_half_keyframes", local_map_half_keyframes, "keyframes",
      "a candidate's local map: keyframes within this many ids", core::AtLeast(0));
    v("min_overlap", min_overlap, "", "accept a closure with this fraction of inliers",
      core::InRange(0.0, 1.0));
    v("inlier_distance_m", inlier_distance_meters, "m", "an inlier is this near the local map",
      core::GreaterThan(0.0));
    v("min_condition", min_condition, "", "reject closures more degenerate than this",
      core::InRange(0.0, 1.0));
    v("edge_sigma_m", edge_sigma_meters, "m", "keyframe edge: translation sigma floor",
      core::GreaterThan(0.0));
    v("edge_sigma_deg", edge_sigma_degrees, "deg", "keyframe edge: heading sigma floor",
      core::GreaterThan(0.0));
    v("closure_sigma_m", closure_sigma_meters, "m", "closure edge: translation sigma floor",
      core::GreaterThan(0.0));
    v("closure_sigma_deg", closure_sigma_degrees, "deg", "closure edge: heading sigma floor",
      core::GreaterThan(0.0));
    v("fallback_sigma_m_per_m", fallback_sigma_per_meter, "m/m",
      "keyframe edge without a match: translation sigma per metre", core::GreaterThan(0.0));
    v("fallback_sigma_deg", fallback_sigma_degrees, "deg",
      "keyframe edge without a match: heading sigma", core::GreaterThan(0.0));
    v("optimize_every_closures", optimize_every_closures, "closures",
      "optimise the graph after this many closures", core::AtLeast(1));
    v("optimize_disagreement_m", optimize_disagreement_meters, "m",
      "... when a closure disagrees with the graph by more than this", core::AtLeast(0.0));
    v("optimize_disagreement_deg", optimize_disagreement_degrees, "deg", "... or by more than this",
      core::AtLeast(0.0));
    v("loss_sigmas", graph.loop_closure_loss_sigmas, "sigma",
      "Cauchy loss scale of closure edges (whitened)", core::GreaterThan(0.0));
    v("graph_max_iterations", graph.max_iterations, "iterations", "optimiser iterations per stage",
      core::AtLeast(1));
    v("seed", seed, "", "base seed of a stochastic closure solver");
  }
  // Throws core::InvalidOptions naming the key, value and rule.
  void Validate() const;
};

struct LoopClosureStats {
  int nodes = 0;
  int tries = 0;     // candidates verified
  int closures = 0;  // accepted closure edges
  int optimizations = 0;
  double closure_seconds = 0.0;  // candidate verification
  double optimize_seconds = 0.0;
  PoseGraphSummary last;  // the last optimisation
};

class LoopClosingLocalizer {
 public:
  // The front end's options must keep every keyframe (kept_keyframes = 0, map mode): node id =
  // keyframe id = index in its map. Throws core::InvalidOptions otherwise.
  LoopClosingLocalizer(std::unique_ptr<ScanMatcher> matcher,
                       const IncrementalLocalizerOptions& localizer_options = {},
                       const LoopClosureOptions& options = {},
                       const core::Pose2& start = core::Pose2());
  ~LoopClosingLocalizer();

  // As IncrementalLocalizer::AddScan; the returned pose is the front end's (before any later
  // optimisation).
  const LocalizedPose& AddScan(const sensors::LaserScan& scan, const core::Pose2& odometry,
                               const std::vector<bool>& skip = {});
  // Optimises once more (when a closure came since the last optimisation).
  void Finish();

  // One pose per scan: its keyframe's current graph pose ∘ its offset from that keyframe.
  std::vector<core::Pose2> Poses() const;
  // The graph (node ids = keyframe ids; closure edges flagged).
  const PoseGraph& graph() const { return graph_; }
  const IncrementalLocalizer& front_end() const { return front_end_; }
  const LoopClosureStats& stats() const { return stats_; }

 private:
  struct Attachment {
    int node = -1;       // -1: before the first keyframe (the pose is kept as it is)
    core::Pose2 offset;  // the scan's pose in its keyframe's frame (or its pose when node < 0)
  };
  void AddNode(const LocalizedPose& pose);
  void TryClosures(int node);
  // Verifies candidate `candidate` for node `node`; true when a closure edge was added.
  bool Verify(int node, int candidate, double radius_meters, double angle_degrees);
  void Optimize();
  // The prepared local map of `candidate` as seen from `node` (its keyframes within
  // local_map_half_keyframes, none of them recent), in the candidate's frame: built once and
  // reused while the graph is unchanged and the same keyframes take part (the next keyframes of
  // a pass along an old one verify against the same few candidates).
  const PreparedReference& LocalMap(int node, int candidate);

  struct CachedLocalMap {
    int first = 0, last = 0;  // the keyframes taken part
    int optimizations = -1;   // stats_.optimizations when it was built
    std::unique_ptr<PreparedReference> reference;
  };

  IncrementalLocalizer front_end_;
  std::unique_ptr<ScanMatcher> closure_matcher_;
  LoopClosureOptions options_;
  PoseGraph graph_;
  std::vector<double> travel_;     // path length at each node (m)
  std::vector<Attachment> scans_;  // one per scan
  double travel_meters_ = 0.0;
  double travel_at_last_closure_ = 0.0;
  double travel_at_last_try_ = 0.0;
  bool tried_ = false;
  core::Pose2 last_pose_;
  bool have_last_pose_ = false;
  int closures_since_optimization_ = 0;
  bool disagreement_pending_ = false;  // a closure since the last optimisation disagreed
  LoopClosureStats stats_;
  std::map<int, CachedLocalMap> local_maps_;  // by candidate; a few, evicted oldest id first
};

}  // namespace omnilrf::solvers
