// A solver defined in one file with one registration line, as a contributor would add one: the
// conformance suite (parameterised over RegisteredSolverNames()) and DescribeSolvers() — what
// `omnilrf solvers` prints — must pick it up with nothing else changed.
// It is a compass search (Hooke & Jeeves 1961 without the pattern move) on the shared objective.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>

#include "models/core/option_schema.h"
#include "solvers/registry.h"

namespace omnilrf::solvers {
namespace {

struct CompassOptions {
  double initial_step_meters = 0.1;  // first probe along x and y; θ probes step / 1 m
  double final_step_meters = 1e-5;   // stop when the step shrinks below this
  std::int64_t max_evaluations = 2000;

  template <typename Visitor>
  void Visit(Visitor& v) {
    v("initial_step_m", initial_step_meters, "m", "first probe step", core::GreaterThan(0.0));
    v("final_step_m", final_step_meters, "m", "stop below this step", core::GreaterThan(0.0));
    v("max_evaluations", max_evaluations, "evaluations", "evaluation budget", core::AtLeast(7));
  }
  void Validate() const { core::CheckRules(*this, "toy-compass"); }
};

class CompassScanMatcher : public ScanMatcher {
 public:
  explicit CompassScanMatcher(const CompassOptions& options) : options_(options) {
    options_.Validate();
  }
  std::string name() const override { return "toy-compass"; }
  SolverBudget budget() const override { return {.max_evaluations = options_.max_evaluations}; }

 protected:
  SearchOutcome DoMatch(const MatchProblem& problem, const core::Pose2& start) override {
    const Objective& objective = problem.objective();
    std::array<double, 3> x = {start.x(), start.y(), start.theta()};
    double best = objective.Evaluate(start);
    std::int64_t used = 1;
    double step = options_.initial_step_meters;
    SearchOutcome outcome;
    outcome.termination = TerminationReason::kMaxEvaluations;
    while (used + 6 <= options_.max_evaluations) {
      ++outcome.iterations;
      bool improved = false;
      for (int d = 0; d < 3; ++d) {
        for (const double sign : {1.0, -1.0}) {
          std::array<double, 3> y = x;
          y[d] += sign * step;
          const double cost = objective.Evaluate(core::Pose2(y[0], y[1], y[2]));
          ++used;
          if (cost < best) {
            best = cost;
            x = y;
            improved = true;
          }
        }
      }
      if (!improved) step *= 0.5;
      if (step < options_.final_step_meters) {
        outcome.converged = true;
        outcome.termination = TerminationReason::kConverged;
        break;
      }
    }
    outcome.pose = core::Pose2(x[0], x[1], x[2]);
    return outcome;
  }

 private:
  CompassOptions options_;
};

SolverEntry ToyCompassSolver() {
  return SolverEntryFor<CompassScanMatcher, CompassOptions>(
      "toy-compass", "compass search on the shared objective (a test's one-file solver)");
}

}  // namespace

OMNILRF_REGISTER_SOLVER(ToyCompassSolver);

namespace {

TEST(OneFileSolver, IsListedDescribedAndCreatedByName) {
  const std::vector<std::string> names = RegisteredSolverNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "toy-compass"), names.end());
  const SolverInfo info = DescribeSolver("toy-compass");
  ASSERT_EQ(info.options.size(), 3u);
  EXPECT_EQ(info.options[0].key, "initial_step_m");
  EXPECT_EQ(info.options[0].rule, "> 0");
  EXPECT_EQ(CreateScanMatcher("toy-compass+icp-line")->name(), "toy-compass+icp-line");
  EXPECT_THROW(RegisterSolver(ToyCompassSolver()), core::InvalidOptions);  // the name is taken
}

}  // namespace
}  // namespace omnilrf::solvers
