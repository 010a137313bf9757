#include "solvers/field_lm.h"

#include <Eigen/Cholesky>
#include <cmath>

#include "models/core/option_schema.h"
#include "solvers/registry.h"

namespace omnilrf::solvers {
namespace {

double HuberCost(const Eigen::VectorXd& r, double k) {
  double sum = 0.0;
  for (Eigen::Index i = 0; i < r.size(); ++i) {
    const double a = std::abs(r(i));
    sum += a <= k ? 0.5 * a * a : k * (a - 0.5 * k);
  }
  return sum;
}

}  // namespace

void FieldLmOptions::Validate() const { core::CheckRules(*this, "field-lm"); }

SearchOutcome RefineOnObjective(const Objective& objective, const core::Pose2& start,
                                const FieldLmOptions& options) {
  const double k = options.huber_fraction * objective.options().truncation_meters;
  Eigen::VectorXd r, r_try;
  Eigen::MatrixX3d j, j_try;
  SearchOutcome outcome;
  outcome.pose = start;
  outcome.termination = TerminationReason::kMaxIterations;
  objective.Residuals(start, &r, &j);
  double cost = HuberCost(r, k);
  double lambda = options.initial_damping;
  for (int iteration = 0; iteration < options.max_iterations_per_stage; ++iteration) {
    outcome.iterations = iteration + 1;
    // IRLS form of the Huber loss: weight min(1, k/|r|).
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (Eigen::Index i = 0; i < r.size(); ++i) {
      const double a = std::abs(r(i));
      const double w = a <= k ? 1.0 : k / a;
      const Eigen::Vector3d ji = j.row(i).transpose();
      h.noalias() += w * ji * ji.transpose();
      b.noalias() += w * r(i) * ji;
    }
    if (!(h.trace() > 0.0)) {
      outcome.termination = TerminationReason::kNoCorrespondences;
      outcome.message = "no point within the field's truncation";
      return outcome;
    }
    bool improved = false;
    for (int attempt = 0; attempt < 8 && !improved; ++attempt) {
      Eigen::Matrix3d damped = h;
      damped.diagonal() += lambda * h.diagonal() + Eigen::Vector3d::Constant(1e-12);
      const Eigen::Vector3d step = -damped.ldlt().solve(b);
      if (!step.allFinite()) break;
      const core::Pose2 next(outcome.pose.x() + step.x(), outcome.pose.y() + step.y(),
                             outcome.pose.theta() + step.z());
      // With the Jacobian: a kept step's residuals and Jacobian are those the next iteration
      // needs (the same values a second pass at the new pose would give, one pass fewer).
      objective.Residuals(next, &r_try, &j_try);
      const double next_cost = HuberCost(r_try, k);
      if (next_cost <= cost) {
        const bool small = std::hypot(step.x(), step.y()) < options.translation_tolerance_meters &&
                           std::abs(step.z()) < options.rotation_tolerance_radians;
        outcome.pose = next;
        cost = next_cost;
        lambda = std::max(1e-9, lambda * 0.3);
        improved = true;
        if (small) {
          outcome.converged = true;
          outcome.termination = TerminationReason::kConverged;
          return outcome;
        }
        r.swap(r_try);
        j.swap(j_try);
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) {
      // No damped step decreases the cost: a minimum at the field's resolution.
      outcome.converged = true;
      outcome.termination = TerminationReason::kConverged;
      return outcome;
    }
  }
  return outcome;
}

SearchOutcome RefineOnField(const MatchProblem& problem, const core::Pose2& start,
                            const FieldLmOptions& options,
                            std::span<const Eigen::Vector2d> points) {
  SearchOutcome total;
  total.pose = start;
  const ObjectiveOptions fine = problem.objective().options();
  auto run_stage = [&](double truncation, double resolution) {
    ObjectiveOptions stage = fine;
    stage.truncation_meters = std::max(truncation, resolution);
    stage.resolution_meters = resolution;
    const Objective objective = problem.MakeObjective(stage, points);
    const SearchOutcome outcome = RefineOnObjective(objective, total.pose, options);
    total.pose = outcome.pose;
    total.iterations += outcome.iterations;
  };
  if (options.coarse_truncation_meters > 0.0) {
    run_stage(options.coarse_truncation_meters, options.coarse_resolution_meters);
  }
  if (options.middle_truncation_meters > 0.0) {
    run_stage(options.middle_truncation_meters, options.middle_resolution_meters);
  }
  const Objective objective = problem.MakeObjective(fine, points);
  const SearchOutcome last = RefineOnObjective(objective, total.pose, options);
  total.pose = last.pose;
  total.iterations += last.iterations;
  total.converged = last.converged;
  total.termination = last.termination;
  total.message = last.message;
  return total;
}

FieldLmScanMatcher::FieldLmScanMatcher(const FieldLmOptions& options) : options_(options) {
  options_.Validate();
}

SolverBudget FieldLmScanMatcher::budget() const {
  return {.max_iterations = 3 * options_.max_iterations_per_stage};
}

SearchOutcome FieldLmScanMatcher::DoMatch(const MatchProblem& problem, const core::Pose2& start) {
  return RefineOnField(problem, start, options_, problem.source());
}

SolverEntry FieldLmSolver() {
  return SolverEntryFor<FieldLmScanMatcher, FieldLmOptions>(
      "field-lm", "Levenberg-Marquardt on the distance field, coarse to fine (local)",
      [](SolverRole role) {
        return role == SolverRole::kLaterStage ? FieldLmOptions::FineOnly()
                                               : FieldLmOptions::Default();
      });
}

}  // namespace omnilrf::solvers
