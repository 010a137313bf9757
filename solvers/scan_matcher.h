// The one interface of every omnilrf scan matcher (DESIGN.md, "Scan matching").
//
// ScanMatcher::Match is non-virtual (the template-method pattern of pagmo2's problem wrapper):
// it validates the input, builds the shared Objective from the reference, times the run, counts
// evaluations, lets the solver search (DoMatch), and re-scores the returned pose with the shared
// Objective, so `cost` means the same for every solver. A solver implements only DoMatch.
//
// Poses: the result is the pose of the source scan's sensor in the reference scan's sensor frame
// (T such that reference ≈ T · source), like the initial guess.
//
// Errors: bad input (fewer than two finite points in either scan, a non-finite guess) throws
// core::InvalidInput; not converging, budgets running out and degenerate geometry are results.
// Threading: one instance is not thread-safe (solvers keep scratch buffers); separate instances
// are independent.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "models/core/pose2.h"
#include "models/core/timer.h"
#include "models/sensors/laser_scan.h"
#include "solvers/objective.h"
#include "solvers/search_window.h"

namespace omnilrf::solvers {

class KdTree2;

enum class TerminationReason {
  kConverged,          // the solver's own convergence test held (step / improvement tolerance)
  kSwarmStill,         // PSO: the swarm stood still (thesis Fig. 3.3b)
  kMaxIterations,      // iteration budget spent
  kMaxEvaluations,     // evaluation budget spent
  kNoCorrespondences,  // ICP: too few point pairs to continue
  kNumericalFailure,   // singular system, NaN, roundoff limit
  kSolverFailure,      // a third-party solver reported failure (message says which)
};
const char* ToString(TerminationReason reason);

// How well the final pose is constrained, from the Gauss–Newton information matrix of the shared
// objective at that pose, H = Σ J_iᵀ J_i with J_i = n_iᵀ [I | ∂(R p_i)/∂θ] (n_i the field's unit
// gradient at matched points) and θ scaled by the RMS point radius so the three axes share units.
struct Degeneracy {
  // λ_min / λ_max of the scaled H, in [0, 1]; a corridor (no constraint along it) gives ≈ 0.
  double condition = 0.0;
  // The least constrained direction (x, y, θ·radius), unit length.
  Eigen::Vector3d weakest_direction = Eigen::Vector3d::Zero();
  // condition < kDegenerateCondition.
  bool degenerate = false;
  // The scaled information matrix itself (Σ J_iᵀ J_i over the matched points, axes x, y, θ·radius)
  // and the radius, for callers that weigh the match against a prior direction by direction.
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  double radius_meters = 1.0;
  static constexpr double kDegenerateCondition = 0.02;
};

struct MatchResult {
  core::Pose2 pose;              // source sensor in the reference frame
  double cost = 0.0;             // shared Objective at `pose` (m²)
  double initial_cost = 0.0;     // shared Objective at the initial guess (m²)
  int iterations = 0;            // the solver's own iterations (all stages of a hybrid)
  std::int64_t evaluations = 0;  // pose evaluations the search made (any Objective)
  bool converged = false;
  TerminationReason termination = TerminationReason::kConverged;
  std::string message;             // human-readable detail (third-party status, stage summary)
  double wall_time_seconds = 0.0;  // whole Match, including building the field and kd-tree
  std::optional<Degeneracy> degeneracy;

  // One line: pose, cost, iterations, evaluations, termination, time.
  std::string BriefReport() const;
};

// Budgets a solver promises to respect; 0 means "no limit of this kind".
struct SolverBudget {
  int max_iterations = 0;
  std::int64_t max_evaluations = 0;
};

// A reference prepared once for many matches (a localiser's map between keyframe changes): its
// finite points and the shared objective's field of them, built with `options` (a matcher's
// scoring_options()), plus any other field a solver's stages ask for (a coarse field), built on
// first use and kept. Matching against it gives the same result as matching against its points,
// without rebuilding the fields every time. Throws core::InvalidInput when fewer than two points
// are finite. Not thread-safe (fields are added on first use), like a match.
class PreparedReference {
 public:
  PreparedReference(std::span<const Eigen::Vector2d> reference, const ObjectiveOptions& options);

  std::span<const Eigen::Vector2d> points() const { return points_; }
  const ObjectiveOptions& options() const { return options_; }
  // The field of options(), built at construction.
  const DistanceField& field() const { return *fields_.front().second; }
  // The field of the points with `options`, built on first use.
  const DistanceField& Field(const ObjectiveOptions& options) const;
  // A kd-tree over points() (correspondence search), built on first use.
  const KdTree2& Tree() const;

  PreparedReference(PreparedReference&&) noexcept;
  PreparedReference& operator=(PreparedReference&&) noexcept;
  ~PreparedReference();

 private:
  std::vector<Eigen::Vector2d> points_;
  ObjectiveOptions options_;
  mutable std::vector<std::pair<ObjectiveOptions, std::unique_ptr<DistanceField>>> fields_;
  mutable std::unique_ptr<KdTree2> tree_;
};

// What a solver's search sees: the validated points, the initial guess, the search window and
// the shared objective. Further objectives (a coarse field, a subsampled source) made here count
// into the same total, and so does every correspondence pass of a solver that pairs points
// without the objective (CountCorrespondencePass), so `evaluations` means the same for all.
class MatchProblem {
 public:
  MatchProblem(std::span<const Eigen::Vector2d> reference, std::span<const Eigen::Vector2d> source,
               const core::Pose2& initial_guess, const ObjectiveOptions& options,
               const SearchWindow& window = {});
  // On a prepared reference, whose fields and kd-tree serve every request (it must outlive the
  // problem).
  MatchProblem(const PreparedReference& reference, std::span<const Eigen::Vector2d> source,
               const core::Pose2& initial_guess, const SearchWindow& window = {});
  ~MatchProblem();

  std::span<const Eigen::Vector2d> reference() const { return reference_; }
  std::span<const Eigen::Vector2d> source() const { return source_; }
  const core::Pose2& initial_guess() const { return initial_guess_; }
  // The box a global search explores around its start.
  const SearchWindow& window() const { return window_; }
  // The shared objective (counted).
  const Objective& objective() const { return *objective_; }
  // A new objective on the same reference with other field options, counted in the same total.
  // Fields are cached by options, so two stages asking for the same field build it once.
  const DistanceField& Field(const ObjectiveOptions& options) const;
  Objective MakeObjective(const ObjectiveOptions& options,
                          std::span<const Eigen::Vector2d> source) const;
  // A kd-tree over reference() (the prepared reference's when there is one), built on first use.
  const KdTree2& Tree() const;
  // One pass pairing every source point with the reference (an ICP iteration): one pose
  // evaluation of source().size() points.
  void CountCorrespondencePass() const;
  EvaluationCounter& counter() const { return counter_; }
  const core::Stopwatch& stopwatch() const { return stopwatch_; }

 private:
  std::span<const Eigen::Vector2d> reference_;
  std::span<const Eigen::Vector2d> source_;
  core::Pose2 initial_guess_;
  SearchWindow window_;
  core::Stopwatch stopwatch_;
  mutable EvaluationCounter counter_;
  std::unique_ptr<Objective> objective_;
  mutable std::vector<std::pair<ObjectiveOptions, std::unique_ptr<DistanceField>>> fields_;
  mutable std::unique_ptr<KdTree2> tree_;
  const PreparedReference* prepared_ = nullptr;
};

// What DoMatch returns; Match turns it into a MatchResult.
struct SearchOutcome {
  core::Pose2 pose;
  int iterations = 0;
  bool converged = false;
  TerminationReason termination = TerminationReason::kConverged;
  std::string message;
};

class ScanMatcher {
 public:
  virtual ~ScanMatcher() = default;

  // Matches `source` against `reference` from `initial_guess`. Points in scan order (PLICP and
  // the field's segments use neighbours); non-finite points are dropped. Throws InvalidInput when
  // fewer than two finite points remain in either, or the guess is not finite.
  MatchResult Match(std::span<const Eigen::Vector2d> reference,
                    std::span<const Eigen::Vector2d> source, const core::Pose2& initial_guess);
  MatchResult Match(const sensors::LaserScan& reference, const sensors::LaserScan& source,
                    const core::Pose2& initial_guess);
  // The same against a prepared reference, whose field is reused instead of rebuilt; the result
  // equals Match(reference.points(), source, initial_guess) (wall time aside). Throws
  // core::InvalidInput when the reference was prepared with other options than
  // scoring_options(), or as above for the source and the guess.
  MatchResult Match(const PreparedReference& reference, std::span<const Eigen::Vector2d> source,
                    const core::Pose2& initial_guess);

  // The search alone from `start` on a prepared problem (used by hybrids to chain stages).
  SearchOutcome Search(const MatchProblem& problem, const core::Pose2& start) {
    return DoMatch(problem, start);
  }

  // Registry name, e.g. "pso" or "pso+icp-line".
  virtual std::string name() const = 0;
  virtual SolverBudget budget() const = 0;
  // Stochastic solvers re-seed from this before every Match (same seed ⇒ same result);
  // deterministic ones ignore it.
  virtual void set_seed(std::uint64_t /*seed*/) {}

  // The window a global search explores: the one set here (a localiser sizing it by the
  // odometry's uncertainty), else the solver's own default_window(), else SearchWindow{}.
  // Local solvers ignore it.
  void set_search_window(std::optional<SearchWindow> window) { search_window_ = window; }
  const std::optional<SearchWindow>& search_window() const { return search_window_; }
  // The window the solver's options declare (global solvers), if any.
  virtual std::optional<SearchWindow> default_window() const { return std::nullopt; }

  // The field the shared objective uses (the same defaults for every solver).
  const ObjectiveOptions& scoring_options() const { return scoring_options_; }
  void set_scoring_options(const ObjectiveOptions& options) {
    options.Validate();
    scoring_options_ = options;
  }

 protected:
  virtual SearchOutcome DoMatch(const MatchProblem& problem, const core::Pose2& start) = 0;

 private:
  // Match's body on validated points; `problem` holds the reference and the field.
  MatchResult Run(const MatchProblem& problem, std::span<const Eigen::Vector2d> source_points,
                  const core::Pose2& initial_guess, const core::Stopwatch& stopwatch);

  // The window Match hands to the problem (see set_search_window).
  SearchWindow EffectiveWindow() const;

  ObjectiveOptions scoring_options_;
  std::optional<SearchWindow> search_window_;
};

// Evenly strided subset of at most `max_points` points, in order (all when max_points <= 0).
std::vector<Eigen::Vector2d> Subsample(std::span<const Eigen::Vector2d> points, int max_points);

// Degeneracy of `pose` under `objective` (see Degeneracy). Counts one evaluation.
Degeneracy AnalyzeDegeneracy(const Objective& objective, const core::Pose2& pose);

}  // namespace omnilrf::solvers
