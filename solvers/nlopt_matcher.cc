#include "solvers/nlopt_matcher.h"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>
#include <stdexcept>

#include "models/core/angles.h"
#include "solvers/option_schema.h"

namespace omnilrf::solvers {
namespace {

bool ParseAlgorithm(const std::string& name, nlopt::algorithm* algorithm) {
  const int value = nlopt_algorithm_from_string(name.c_str());
  if (value < 0 || value >= NLOPT_NUM_ALGORITHMS) return false;
  *algorithm = static_cast<nlopt::algorithm>(value);
  return true;
}

std::string JoinedNames() {
  std::string joined;
  for (const std::string& name : NloptAlgorithmNames())
    joined += (joined.empty() ? "" : ", ") + name;
  return joined;
}

struct CallbackState {
  const Objective* objective;
  std::int64_t budget;
  std::int64_t evaluations = 0;
  double best_cost = std::numeric_limits<double>::infinity();
  std::vector<double> best;
};

double Callback(const std::vector<double>& x, std::vector<double>& gradient, void* data) {
  auto* state = static_cast<CallbackState*>(data);
  if (state->evaluations >= state->budget) throw nlopt::forced_stop();
  ++state->evaluations;
  const core::Pose2 pose(x[0], x[1], x[2]);
  double cost;
  if (!gradient.empty()) {
    Eigen::Vector3d g;
    cost = state->objective->EvaluateWithGradient(pose, &g);
    gradient[0] = g.x();
    gradient[1] = g.y();
    gradient[2] = g.z();
  } else {
    cost = state->objective->Evaluate(pose);
  }
  if (cost < state->best_cost) {
    state->best_cost = cost;
    state->best = x;
  }
  return cost;
}

}  // namespace

std::vector<std::string> NloptAlgorithmNames() {
  std::vector<std::string> names;
  for (int k = 0; k < NLOPT_NUM_ALGORITHMS; ++k) {
    names.emplace_back(nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(k)));
  }
  return names;
}

void NloptOptions::Validate() const {
  using internal::Require;
  constexpr std::string_view kOwner = "NloptOptions";
  nlopt::algorithm parsed;
  if (!ParseAlgorithm(algorithm, &parsed)) {
    throw core::InvalidOptions("NloptOptions::algorithm = " + algorithm +
                               "; must be an NLopt algorithm: " + JoinedNames());
  }
  if (!ParseAlgorithm(local_algorithm, &parsed)) {
    throw core::InvalidOptions("NloptOptions::local_algorithm = " + local_algorithm +
                               "; must be an NLopt algorithm: " + JoinedNames());
  }
  Require(max_evaluations >= 1, kOwner, "max_evaluations", max_evaluations, ">= 1");
  Require(polish_evaluations >= 0 && polish_evaluations < max_evaluations, kOwner,
          "polish_evaluations", polish_evaluations, "in [0, max_evaluations)");
  Require(local_max_evaluations >= 1, kOwner, "local_max_evaluations", local_max_evaluations,
          ">= 1");
  Require(window_xy_meters > 0.0, kOwner, "window_xy_meters", window_xy_meters, "> 0");
  Require(window_theta_degrees > 0.0 && window_theta_degrees <= 180.0, kOwner,
          "window_theta_degrees", window_theta_degrees, "in (0, 180]");
  Require(xtol_abs >= 0.0, kOwner, "xtol_abs", xtol_abs, ">= 0");
  Require(population >= 0, kOwner, "population", population, ">= 0");
  Require(field_resolution_meters >= 0.0, kOwner, "field_resolution_meters",
          field_resolution_meters, ">= 0");
  Require(field_truncation_meters >= 0.0, kOwner, "field_truncation_meters",
          field_truncation_meters, ">= 0");
  Require(max_points >= 0, kOwner, "max_points", max_points, ">= 0");
}

NloptScanMatcher::NloptScanMatcher(const NloptOptions& options) : options_(options) {
  options_.Validate();
}

SearchOutcome NloptScanMatcher::DoMatch(const MatchProblem& problem, const core::Pose2& start) {
  ObjectiveOptions field_options = problem.objective().options();
  if (options_.field_resolution_meters > 0.0) {
    field_options.resolution_meters = options_.field_resolution_meters;
  }
  if (options_.field_truncation_meters > 0.0) {
    field_options.truncation_meters =
        std::max(options_.field_truncation_meters, field_options.resolution_meters);
  }
  const std::vector<Eigen::Vector2d> points = Subsample(problem.source(), options_.max_points);
  const Objective objective = problem.MakeObjective(field_options, points);

  SearchOutcome outcome;
  outcome.pose = start;
  nlopt::algorithm algorithm = nlopt::GN_DIRECT_L, local_algorithm = nlopt::LN_BOBYQA;
  ParseAlgorithm(options_.algorithm, &algorithm);
  ParseAlgorithm(options_.local_algorithm, &local_algorithm);
  const bool global = options_.algorithm.rfind("G", 0) == 0;
  const std::int64_t polish = global ? options_.polish_evaluations : 0;
  CallbackState state{&objective, options_.max_evaluations - polish};
  const double wt = core::DegreesToRadians(options_.window_theta_degrees);
  const std::vector<double> lower = {start.x() - options_.window_xy_meters,
                                     start.y() - options_.window_xy_meters, start.theta() - wt};
  const std::vector<double> upper = {start.x() + options_.window_xy_meters,
                                     start.y() + options_.window_xy_meters, start.theta() + wt};
  try {
    nlopt::srand(options_.seed);
    nlopt::opt opt(algorithm, 3);
    opt.set_lower_bounds(lower);
    opt.set_upper_bounds(upper);
    opt.set_min_objective(Callback, &state);
    opt.set_maxeval(
        static_cast<int>(std::min<std::int64_t>(state.budget, std::numeric_limits<int>::max())));
    opt.set_xtol_abs(options_.xtol_abs);
    if (options_.population > 0) opt.set_population(static_cast<unsigned>(options_.population));
    nlopt::opt local(local_algorithm, 3);
    local.set_xtol_abs(options_.xtol_abs);
    local.set_maxeval(options_.local_max_evaluations);
    opt.set_local_optimizer(local);
    std::vector<double> x = {start.x(), start.y(), start.theta()};
    double cost = 0.0;
    const nlopt::result result = opt.optimize(x, cost);
    outcome.message = nlopt_result_to_string(static_cast<nlopt_result>(result));
    switch (result) {
      case nlopt::MAXEVAL_REACHED:
        outcome.termination = TerminationReason::kMaxEvaluations;
        break;
      case nlopt::MAXTIME_REACHED:
        outcome.termination = TerminationReason::kMaxIterations;
        break;
      default:
        outcome.termination = TerminationReason::kConverged;
        outcome.converged = true;
        break;
    }
  } catch (const nlopt::forced_stop&) {
    outcome.termination = TerminationReason::kMaxEvaluations;
    outcome.message = "evaluation budget reached (forced stop)";
  } catch (const nlopt::roundoff_limited&) {
    outcome.termination = TerminationReason::kNumericalFailure;
    outcome.message = "NLopt: roundoff limited";
  } catch (const std::invalid_argument& e) {
    outcome.termination = TerminationReason::kSolverFailure;
    outcome.message = std::string("NLopt: invalid argument: ") + e.what();
  } catch (const std::bad_alloc&) {
    outcome.termination = TerminationReason::kSolverFailure;
    outcome.message = "NLopt: out of memory";
  } catch (const std::runtime_error& e) {
    outcome.termination = TerminationReason::kSolverFailure;
    outcome.message = std::string("NLopt: failure: ") + e.what();
  }
  if (polish > 0 && !state.best.empty() &&
      outcome.termination != TerminationReason::kSolverFailure) {
    state.budget = options_.max_evaluations;
    try {
      nlopt::opt local(local_algorithm, 3);
      local.set_lower_bounds(lower);
      local.set_upper_bounds(upper);
      local.set_min_objective(Callback, &state);
      local.set_maxeval(static_cast<int>(polish));
      local.set_xtol_abs(options_.xtol_abs);
      std::vector<double> x = state.best;
      double cost = 0.0;
      local.optimize(x, cost);
    } catch (const std::exception&) {
      // The polish is best effort: the global result stands.
    }
  }
  if (!state.best.empty()) outcome.pose = core::Pose2(state.best[0], state.best[1], state.best[2]);
  outcome.iterations = static_cast<int>(state.evaluations);
  return outcome;
}

std::unique_ptr<ScanMatcher> MakeNloptMatcher(const std::string& algorithm,
                                              core::OptionMap* options, const std::string& prefix) {
  NloptOptions defaults;
  defaults.algorithm = algorithm;
  return std::make_unique<NloptScanMatcher>(ReadOptions(options, defaults, prefix));
}

}  // namespace omnilrf::solvers
