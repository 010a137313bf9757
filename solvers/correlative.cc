#include "solvers/correlative.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "models/core/option_schema.h"
#include "solvers/registry.h"

namespace omnilrf::solvers {

void CorrelativeOptions::Validate() const {
  core::CheckRules(*this, "correlative");
  lattice.Validate("correlative");
  refine.Validate();
}

CorrelativeScanMatcher::CorrelativeScanMatcher(const CorrelativeOptions& options)
    : options_(options) {
  options_.Validate();
}

SearchOutcome CorrelativeScanMatcher::DoMatch(const MatchProblem& problem,
                                              const core::Pose2& start) {
  const Objective lattice_objective = MakeLatticeObjective(problem, options_.lattice.field);
  const Lattice lattice = MakeLattice(lattice_objective, problem.window(),
                                      options_.lattice.angular_step_degrees, start);
  std::vector<double> costs(lattice.size());
  EvaluateWholeLattice(lattice_objective, lattice, costs);
  const int side = lattice.side(), half_theta = lattice.half_headings;
  const size_t per_heading = lattice.per_heading();
  // Best lattice poses, each suppressing its neighbourhood (±2 cells, ±2 headings).
  std::vector<core::Pose2> candidates;
  std::vector<char> suppressed(costs.size(), 0);
  for (int c = 0; c < options_.candidates; ++c) {
    size_t best = costs.size();
    double best_cost = std::numeric_limits<double>::infinity();
    for (size_t idx = 0; idx < costs.size(); ++idx) {
      if (!suppressed[idx] && costs[idx] < best_cost) {
        best_cost = costs[idx];
        best = idx;
      }
    }
    if (best == costs.size()) break;
    const int kt = static_cast<int>(best / per_heading);
    const int rest = static_cast<int>(best % per_heading);
    const int j = rest / side, i = rest % side;
    candidates.push_back(lattice.PoseAt(best));
    for (int dk = -2; dk <= 2; ++dk) {
      const int kk = kt + dk;
      if (kk < 0 || kk > 2 * half_theta) continue;
      for (int dj = -2; dj <= 2; ++dj) {
        for (int di = -2; di <= 2; ++di) {
          const int jj = j + dj, ii = i + di;
          if (jj < 0 || ii < 0 || jj >= side || ii >= side) continue;
          suppressed[static_cast<size_t>(kk) * per_heading + static_cast<size_t>(jj) * side +
                     static_cast<size_t>(ii)] = 1;
        }
      }
    }
  }
  SearchOutcome best;
  best.pose = start;
  double best_cost = std::numeric_limits<double>::infinity();
  int iterations = 0;
  for (const core::Pose2& candidate : candidates) {
    SearchOutcome refined = RefineOnField(problem, candidate, options_.refine, problem.source());
    iterations += refined.iterations;
    const double cost = problem.objective().Evaluate(refined.pose);
    if (cost < best_cost) {
      best_cost = cost;
      best = std::move(refined);
    }
  }
  best.iterations = iterations;
  best.message = std::to_string(candidates.size()) + " lattice candidates of " +
                 std::to_string(costs.size()) + " poses refined";
  return best;
}

SolverEntry CorrelativeSolver() {
  return SolverEntryFor<CorrelativeScanMatcher, CorrelativeOptions>(
      "correlative", "exhaustive lattice on a coarse field + field refinement (global)");
}

}  // namespace omnilrf::solvers
