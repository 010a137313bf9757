#include "solvers/scan_matcher.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>

#include "models/core/angles.h"
#include "models/core/error.h"
#include "solvers/kd_tree.h"

namespace omnilrf::solvers {
namespace {

std::vector<Eigen::Vector2d> FinitePoints(std::span<const Eigen::Vector2d> points,
                                          const char* what) {
  std::vector<Eigen::Vector2d> finite;
  finite.reserve(points.size());
  for (const Eigen::Vector2d& p : points) {
    if (std::isfinite(p.x()) && std::isfinite(p.y())) finite.push_back(p);
  }
  if (finite.size() < 2) {
    throw core::InvalidInput(std::string("ScanMatcher::Match: the ") + what + " has " +
                             std::to_string(finite.size()) + " finite point" +
                             (finite.size() == 1 ? "" : "s") + " (of " +
                             std::to_string(points.size()) + "); need at least 2");
  }
  return finite;
}

void RequireFiniteGuess(const core::Pose2& initial_guess) {
  if (!std::isfinite(initial_guess.x()) || !std::isfinite(initial_guess.y()) ||
      !std::isfinite(initial_guess.theta())) {
    throw core::InvalidInput("ScanMatcher::Match: initial guess " + initial_guess.ToString() +
                             " is not finite");
  }
}

}  // namespace

const char* ToString(TerminationReason reason) {
  switch (reason) {
    case TerminationReason::kConverged:
      return "converged";
    case TerminationReason::kSwarmStill:
      return "swarm-still";
    case TerminationReason::kMaxIterations:
      return "max-iterations";
    case TerminationReason::kMaxEvaluations:
      return "max-evaluations";
    case TerminationReason::kNoCorrespondences:
      return "no-correspondences";
    case TerminationReason::kNumericalFailure:
      return "numerical-failure";
    case TerminationReason::kSolverFailure:
      return "solver-failure";
  }
  return "?";
}

std::string MatchResult::BriefReport() const {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer),
                "pose (%.4f m, %.4f m, %.3f deg) cost %.3g (from %.3g) iterations %d "
                "evaluations %lld %s%s %.3f ms",
                pose.x(), pose.y(), pose.theta() * 180.0 / 3.14159265358979323846, cost,
                initial_cost, iterations, static_cast<long long>(evaluations),
                ToString(termination), degeneracy && degeneracy->degenerate ? " degenerate" : "",
                wall_time_seconds * 1e3);
  return buffer;
}

MatchProblem::MatchProblem(std::span<const Eigen::Vector2d> reference,
                           std::span<const Eigen::Vector2d> source,
                           const core::Pose2& initial_guess, const ObjectiveOptions& options,
                           const SearchWindow& window)
    : reference_(reference), source_(source), initial_guess_(initial_guess), window_(window) {
  objective_ = std::make_unique<Objective>(&Field(options), source, options, &counter_);
}

MatchProblem::MatchProblem(const PreparedReference& reference,
                           std::span<const Eigen::Vector2d> source,
                           const core::Pose2& initial_guess, const SearchWindow& window)
    : reference_(reference.points()),
      source_(source),
      initial_guess_(initial_guess),
      window_(window),
      prepared_(&reference) {
  objective_ =
      std::make_unique<Objective>(&reference.field(), source, reference.options(), &counter_);
}

PreparedReference::PreparedReference(std::span<const Eigen::Vector2d> reference,
                                     const ObjectiveOptions& options)
    : points_(FinitePoints(reference, "reference")), options_(options) {
  options_.Validate();
  fields_.emplace_back(options_, std::make_unique<DistanceField>(points_, options_));
}

PreparedReference::PreparedReference(PreparedReference&&) noexcept = default;
PreparedReference& PreparedReference::operator=(PreparedReference&&) noexcept = default;
PreparedReference::~PreparedReference() = default;
MatchProblem::~MatchProblem() = default;

const KdTree2& PreparedReference::Tree() const {
  if (!tree_) tree_ = std::make_unique<KdTree2>(points_);
  return *tree_;
}

const KdTree2& MatchProblem::Tree() const {
  if (prepared_ != nullptr) return prepared_->Tree();
  if (!tree_) tree_ = std::make_unique<KdTree2>(reference_);
  return *tree_;
}

void MatchProblem::CountCorrespondencePass() const {
  counter_.pose_evaluations += 1;
  counter_.point_evaluations += static_cast<std::int64_t>(source_.size());
}

std::array<double, 3> SearchWindow::Lower(const core::Pose2& centre) const {
  return {centre.x() - xy_meters, centre.y() - xy_meters,
          centre.theta() - core::DegreesToRadians(theta_degrees)};
}

std::array<double, 3> SearchWindow::Upper(const core::Pose2& centre) const {
  return {centre.x() + xy_meters, centre.y() + xy_meters,
          centre.theta() + core::DegreesToRadians(theta_degrees)};
}

ObjectiveOptions SearchField::FieldOptions(const ObjectiveOptions& shared) const {
  ObjectiveOptions options = shared;
  if (resolution_meters > 0.0) options.resolution_meters = resolution_meters;
  if (truncation_meters > 0.0) {
    options.truncation_meters = std::max(truncation_meters, options.resolution_meters);
  }
  return options;
}

SearchWindow ScanMatcher::EffectiveWindow() const {
  if (search_window_) return *search_window_;
  return default_window().value_or(SearchWindow{});
}

const DistanceField& PreparedReference::Field(const ObjectiveOptions& options) const {
  for (const auto& [key, field] : fields_) {
    if (key == options) return *field;
  }
  fields_.emplace_back(options, std::make_unique<DistanceField>(points_, options));
  return *fields_.back().second;
}

const DistanceField& MatchProblem::Field(const ObjectiveOptions& options) const {
  if (prepared_ != nullptr) return prepared_->Field(options);
  for (const auto& [key, field] : fields_) {
    if (key == options) return *field;
  }
  fields_.emplace_back(options, std::make_unique<DistanceField>(reference_, options));
  return *fields_.back().second;
}

Objective MatchProblem::MakeObjective(const ObjectiveOptions& options,
                                      std::span<const Eigen::Vector2d> source) const {
  return Objective(&Field(options), source, options, &counter_);
}

MatchResult ScanMatcher::Match(const sensors::LaserScan& reference,
                               const sensors::LaserScan& source, const core::Pose2& initial_guess) {
  const std::vector<Eigen::Vector2d> reference_points = reference.ToPoints();
  const std::vector<Eigen::Vector2d> source_points = source.ToPoints();
  return Match(reference_points, source_points, initial_guess);
}

MatchResult ScanMatcher::Match(std::span<const Eigen::Vector2d> reference,
                               std::span<const Eigen::Vector2d> source,
                               const core::Pose2& initial_guess) {
  core::Stopwatch stopwatch;
  RequireFiniteGuess(initial_guess);
  const std::vector<Eigen::Vector2d> reference_points = FinitePoints(reference, "reference");
  const std::vector<Eigen::Vector2d> source_points = FinitePoints(source, "source");
  const MatchProblem problem(reference_points, source_points, initial_guess, scoring_options_,
                             EffectiveWindow());
  return Run(problem, source_points, initial_guess, stopwatch);
}

MatchResult ScanMatcher::Match(const PreparedReference& reference,
                               std::span<const Eigen::Vector2d> source,
                               const core::Pose2& initial_guess) {
  core::Stopwatch stopwatch;
  if (!(reference.options() == scoring_options_)) {
    throw core::InvalidInput(
        "ScanMatcher::Match: the prepared reference was built with other objective options "
        "than this matcher's scoring options");
  }
  RequireFiniteGuess(initial_guess);
  const std::vector<Eigen::Vector2d> source_points = FinitePoints(source, "source");
  const MatchProblem problem(reference, source_points, initial_guess, EffectiveWindow());
  return Run(problem, source_points, initial_guess, stopwatch);
}

MatchResult ScanMatcher::Run(const MatchProblem& problem,
                             std::span<const Eigen::Vector2d> source_points,
                             const core::Pose2& initial_guess, const core::Stopwatch& stopwatch) {
  // Scoring shares the field but not the counter: re-scoring is not the search's work.
  const Objective scorer(&problem.objective().field(), source_points, scoring_options_);

  MatchResult result;
  result.initial_cost = scorer.Evaluate(initial_guess);
  SearchOutcome outcome = DoMatch(problem, initial_guess);
  result.evaluations = problem.counter().pose_evaluations;
  if (!std::isfinite(outcome.pose.x()) || !std::isfinite(outcome.pose.y()) ||
      !std::isfinite(outcome.pose.theta())) {
    outcome.pose = initial_guess;
    outcome.converged = false;
    outcome.termination = TerminationReason::kNumericalFailure;
    outcome.message += (outcome.message.empty() ? "" : "; ") +
                       std::string("non-finite pose replaced by the initial guess");
  }
  result.pose = outcome.pose;
  result.iterations = outcome.iterations;
  result.converged = outcome.converged;
  result.termination = outcome.termination;
  result.message = std::move(outcome.message);
  result.cost = scorer.Evaluate(result.pose);
  result.degeneracy = AnalyzeDegeneracy(scorer, result.pose);
  result.wall_time_seconds = stopwatch.ElapsedSeconds();
  return result;
}

std::vector<Eigen::Vector2d> Subsample(std::span<const Eigen::Vector2d> points, int max_points) {
  if (max_points <= 0 || points.size() <= static_cast<size_t>(max_points)) {
    return {points.begin(), points.end()};
  }
  std::vector<Eigen::Vector2d> subset;
  subset.reserve(static_cast<size_t>(max_points));
  const double stride = static_cast<double>(points.size()) / max_points;
  for (int k = 0; k < max_points; ++k) {
    subset.push_back(points[static_cast<size_t>(k * stride)]);
  }
  return subset;
}

Degeneracy AnalyzeDegeneracy(const Objective& objective, const core::Pose2& pose) {
  objective.CountEvaluation();
  const DistanceField& field = objective.field();
  const double h = 1.5 * field.resolution_meters();
  const double matched = 0.5 * field.truncation_meters();
  const Eigen::Matrix2d rotation = pose.RotationMatrix();
  double radius2 = 0.0;
  for (const Eigen::Vector2d& p : objective.source()) radius2 += p.squaredNorm();
  const double radius =
      std::max(1e-3, std::sqrt(radius2 / static_cast<double>(objective.source_size())));
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector2d& p : objective.source()) {
    const Eigen::Vector2d rotated = rotation * p;
    const Eigen::Vector2d q = rotated + pose.translation();
    if (field.Interpolate(q.x(), q.y(), Interpolation::kBilinear) > matched) continue;
    Eigen::Vector2d normal(field.Interpolate(q.x() + h, q.y(), Interpolation::kBilinear) -
                               field.Interpolate(q.x() - h, q.y(), Interpolation::kBilinear),
                           field.Interpolate(q.x(), q.y() + h, Interpolation::kBilinear) -
                               field.Interpolate(q.x(), q.y() - h, Interpolation::kBilinear));
    normal /= 2.0 * h;
    if (normal.norm() < 0.5) continue;  // on a ridge of the field: no reliable direction
    normal.normalize();
    const Eigen::Vector3d j(normal.x(), normal.y(),
                            normal.dot(Eigen::Vector2d(-rotated.y(), rotated.x())) / radius);
    information += j * j.transpose();
  }
  Degeneracy degeneracy;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(information);
  const Eigen::Vector3d values = eigen.eigenvalues();  // ascending
  degeneracy.condition = values(2) > 0.0 ? std::max(0.0, values(0)) / values(2) : 0.0;
  degeneracy.weakest_direction = eigen.eigenvectors().col(0);
  degeneracy.degenerate = degeneracy.condition < Degeneracy::kDegenerateCondition;
  degeneracy.information = information;
  degeneracy.radius_meters = radius;
  return degeneracy;
}

}  // namespace omnilrf::solvers
