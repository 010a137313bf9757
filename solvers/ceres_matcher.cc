#include "solvers/ceres_matcher.h"

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "models/core/option_schema.h"
#include "solvers/registry.h"

namespace omnilrf::solvers {
namespace {

// Every point's residual and Jacobian row at one pose, computed once per evaluation point by
// Objective::Residuals (one sine and cosine, the batch kernel) and read by the points' residual
// blocks; the blocks stay one per point so the robust loss applies per point. Counts one pose
// evaluation per evaluation Ceres asks for, as the objective's other users do.
class SharedResiduals : public ceres::EvaluationCallback {
 public:
  SharedResiduals(const Objective* objective, const double* pose)
      : objective_(objective), pose_(pose) {}

  void PrepareForEvaluation(bool evaluate_jacobians, bool new_evaluation_point) override {
    // Ceres has copied the evaluation point into the user's parameter block (pose_).
    if (new_evaluation_point || (evaluate_jacobians && !has_jacobian_) || !AtCachedPose(pose_)) {
      Compute(pose_, evaluate_jacobians);
    } else {
      objective_->CountEvaluation();
    }
  }

  // Row `i` at `pose` (recomputed if Ceres evaluates elsewhere than announced).
  void Get(const double* pose, size_t i, double* residual, double* jacobian_row) {
    if (!AtCachedPose(pose) || (jacobian_row != nullptr && !has_jacobian_)) {
      Compute(pose, jacobian_row != nullptr);
    }
    const auto row = static_cast<Eigen::Index>(i);
    *residual = residuals_(row);
    if (jacobian_row != nullptr) {
      for (int k = 0; k < 3; ++k) jacobian_row[k] = jacobian_(row, k);
    }
  }

 private:
  bool AtCachedPose(const double* pose) const {
    return valid_ && pose[0] == cached_[0] && pose[1] == cached_[1] && pose[2] == cached_[2];
  }
  void Compute(const double* pose, bool with_jacobian) {
    objective_->Residuals(core::Pose2(pose[0], pose[1], pose[2]), &residuals_,
                          with_jacobian ? &jacobian_ : nullptr);
    cached_ = {pose[0], pose[1], pose[2]};
    valid_ = true;
    has_jacobian_ = with_jacobian;
  }

  const Objective* objective_;
  const double* pose_;
  std::array<double, 3> cached_{};
  bool valid_ = false;
  bool has_jacobian_ = false;
  Eigen::VectorXd residuals_;
  Eigen::MatrixX3d jacobian_;
};

// One point's residual: its distance-field value at the transformed point.
class PointResidual final : public ceres::SizedCostFunction<1, 3> {
 public:
  PointResidual(SharedResiduals* shared, size_t index) : shared_(shared), index_(index) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    shared_->Get(parameters[0], index_, residuals, jacobians != nullptr ? jacobians[0] : nullptr);
    return true;
  }

 private:
  SharedResiduals* shared_;
  size_t index_;
};

TerminationReason FromCeres(ceres::TerminationType type) {
  switch (type) {
    case ceres::CONVERGENCE:
    case ceres::USER_SUCCESS:
      return TerminationReason::kConverged;
    case ceres::NO_CONVERGENCE:
      return TerminationReason::kMaxIterations;
    case ceres::FAILURE:
    case ceres::USER_FAILURE:
      return TerminationReason::kNumericalFailure;
  }
  return TerminationReason::kSolverFailure;
}

SearchOutcome SolveStage(const Objective& objective, const core::Pose2& start,
                         const CeresOptions& options) {
  double pose[3] = {start.x(), start.y(), start.theta()};
  SharedResiduals shared(&objective, pose);
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.evaluation_callback = &shared;
  ceres::Problem problem(problem_options);
  std::unique_ptr<ceres::LossFunction> loss;
  if (options.loss == RobustLoss::kHuber) {
    loss = std::make_unique<ceres::HuberLoss>(options.loss_scale_meters);
  } else if (options.loss == RobustLoss::kCauchy) {
    loss = std::make_unique<ceres::CauchyLoss>(options.loss_scale_meters);
  }
  for (size_t i = 0; i < objective.source_size(); ++i) {
    problem.AddResidualBlock(new PointResidual(&shared, i), loss.get(), pose);
  }
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = options.function_tolerance;
  solver_options.parameter_tolerance = options.parameter_tolerance;
  solver_options.num_threads = 1;
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);
  SearchOutcome outcome;
  outcome.pose = core::Pose2(pose[0], pose[1], pose[2]);
  outcome.iterations = static_cast<int>(summary.iterations.size());
  outcome.termination = FromCeres(summary.termination_type);
  outcome.converged = summary.termination_type == ceres::CONVERGENCE;
  if (summary.termination_type != ceres::CONVERGENCE) outcome.message = summary.message;
  return outcome;
}

}  // namespace

const char* ToString(RobustLoss loss) {
  switch (loss) {
    case RobustLoss::kNone:
      return "none";
    case RobustLoss::kHuber:
      return "huber";
    case RobustLoss::kCauchy:
      return "cauchy";
  }
  return "?";
}

bool FromString(std::string_view text, RobustLoss* loss) {
  for (RobustLoss candidate : {RobustLoss::kNone, RobustLoss::kHuber, RobustLoss::kCauchy}) {
    if (text == ToString(candidate)) {
      *loss = candidate;
      return true;
    }
  }
  return false;
}

std::string KnownValues(RobustLoss) { return "none, huber, cauchy"; }

void CeresOptions::Validate() const { core::CheckRules(*this, "ceres"); }

CeresScanMatcher::CeresScanMatcher(const CeresOptions& options) : options_(options) {
  options_.Validate();
}

SearchOutcome CeresScanMatcher::DoMatch(const MatchProblem& problem, const core::Pose2& start) {
  SearchOutcome total;
  total.pose = start;
  if (options_.coarse_truncation_meters > 0.0) {
    ObjectiveOptions coarse = problem.objective().options();
    coarse.resolution_meters = options_.coarse_resolution_meters;
    coarse.truncation_meters =
        std::max(options_.coarse_truncation_meters, options_.coarse_resolution_meters);
    const Objective objective = problem.MakeObjective(coarse, problem.source());
    const SearchOutcome outcome = SolveStage(objective, total.pose, options_);
    total.pose = outcome.pose;
    total.iterations = outcome.iterations;
  }
  const SearchOutcome fine = SolveStage(problem.objective(), total.pose, options_);
  total.pose = fine.pose;
  total.iterations += fine.iterations;
  total.converged = fine.converged;
  total.termination = fine.termination;
  total.message = fine.message;
  return total;
}

SolverEntry CeresSolver() {
  return SolverEntryFor<CeresScanMatcher, CeresOptions>(
      "ceres", "Ceres least squares on the distance field, robust loss (local)",
      [](SolverRole role) {
        return role == SolverRole::kLaterStage ? CeresOptions::Refinement()
                                               : CeresOptions::Default();
      });
}

}  // namespace omnilrf::solvers
