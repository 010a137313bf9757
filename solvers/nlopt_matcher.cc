#include "solvers/nlopt_matcher.h"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>
#include <stdexcept>

#include "models/core/angles.h"
#include "models/core/option_schema.h"
#include "solvers/registry.h"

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
  nlopt::algorithm parsed;
  if (!ParseAlgorithm(algorithm, &parsed)) {
    throw core::InvalidOptions("nlopt: algorithm = " + algorithm +
                               "; must be an NLopt algorithm: " + JoinedNames());
  }
  if (!ParseAlgorithm(local_algorithm, &parsed)) {
    throw core::InvalidOptions("nlopt:" + algorithm + ": local_algorithm = " + local_algorithm +
                               "; must be an NLopt algorithm: " + JoinedNames());
  }
  core::CheckRules(*this, "nlopt:" + algorithm);
  if (polish_evaluations >= max_evaluations) {
    throw core::InvalidOptions(
        "nlopt:" + algorithm + ": polish_evaluations = " + std::to_string(polish_evaluations) +
        " evaluations; must be < max_evaluations (" + std::to_string(max_evaluations) + ")");
  }
}

NloptScanMatcher::NloptScanMatcher(const NloptOptions& options) : options_(options) {
  options_.Validate();
}

SearchOutcome NloptScanMatcher::DoMatch(const MatchProblem& problem, const core::Pose2& start) {
  const std::vector<Eigen::Vector2d> points =
      Subsample(problem.source(), options_.field.max_points);
  const Objective objective =
      problem.MakeObjective(options_.field.FieldOptions(problem.objective().options()), points);

  SearchOutcome outcome;
  outcome.pose = start;
  nlopt::algorithm algorithm = nlopt::GN_DIRECT_L, local_algorithm = nlopt::LN_BOBYQA;
  ParseAlgorithm(options_.algorithm, &algorithm);
  ParseAlgorithm(options_.local_algorithm, &local_algorithm);
  const bool global = options_.algorithm.rfind("G", 0) == 0;
  const std::int64_t polish = global ? options_.polish_evaluations : 0;
  CallbackState state{&objective, options_.max_evaluations - polish};
  const std::array<double, 3> low = problem.window().Lower(start);
  const std::array<double, 3> high = problem.window().Upper(start);
  const std::vector<double> lower(low.begin(), low.end());
  const std::vector<double> upper(high.begin(), high.end());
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

SolverEntry NloptSolvers() {
  SolverEntry entry;
  entry.name = "nlopt:";
  entry.description = "NLopt {variant} on the distance field";
  entry.listed_variants = {"GN_DIRECT_L", "GN_CRS2_LM", "GN_ISRES", "GN_MLSL_LDS"};
  auto defaults = [](std::string_view algorithm) {
    NloptOptions options;
    options.algorithm = std::string(algorithm);
    return options;
  };
  entry.make = [defaults](std::string_view algorithm, core::OptionMap* options,
                          const std::string& prefix, SolverRole) -> std::unique_ptr<ScanMatcher> {
    return std::make_unique<NloptScanMatcher>(
        core::ReadOptions(options, defaults(algorithm), prefix));
  };
  entry.docs = [defaults](std::string_view algorithm, const std::string& prefix, SolverRole) {
    return core::DocumentOptions(defaults(algorithm), prefix);
  };
  return entry;
}

}  // namespace omnilrf::solvers
