#include "solvers/correlative.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "models/core/angles.h"
#include "models/core/option_schema.h"
#include "solvers/registry.h"

namespace omnilrf::solvers {

void CorrelativeOptions::Validate() const {
  core::CheckRules(*this, "correlative");
  // The lattice needs its own field: the shared one would make the step 0 or the lattice huge.
  if (!(field.resolution_meters > 0.0)) {
    throw core::InvalidOptions("correlative: field_resolution_m = " +
                               core::internal::FormatOptionValue(field.resolution_meters) +
                               " m; must be > 0 (the lattice step)");
  }
  if (field.truncation_meters < field.resolution_meters) {
    throw core::InvalidOptions("correlative: field_truncation_m = " +
                               core::internal::FormatOptionValue(field.truncation_meters) +
                               " m; must be >= field_resolution_m");
  }
  if (window.xy_meters / field.resolution_meters > 200.0) {
    throw core::InvalidOptions(
        "correlative: window_xy_m = " + core::internal::FormatOptionValue(window.xy_meters) +
        " m; must be <= 200 * field_resolution_m");
  }
  refine.Validate();
}

CorrelativeScanMatcher::CorrelativeScanMatcher(const CorrelativeOptions& options)
    : options_(options) {
  options_.Validate();
}

SearchOutcome CorrelativeScanMatcher::DoMatch(const MatchProblem& problem,
                                              const core::Pose2& start) {
  ObjectiveOptions coarse = problem.objective().options();
  coarse.resolution_meters = options_.field.resolution_meters;
  coarse.truncation_meters = options_.field.truncation_meters;
  coarse.interpolation = Interpolation::kNearest;
  const std::vector<Eigen::Vector2d> points =
      Subsample(problem.source(), options_.field.max_points);
  const Objective lattice = problem.MakeObjective(coarse, points);
  // The field may have been coarsened to fit max_cells: step by its actual cell.
  const double step_xy = lattice.field().resolution_meters();
  const int half = static_cast<int>(std::ceil(problem.window().xy_meters / step_xy));
  const int side = 2 * half + 1;
  const double step_theta = core::DegreesToRadians(options_.angular_step_degrees);
  const int half_theta = static_cast<int>(
      std::ceil(core::DegreesToRadians(problem.window().theta_degrees) / step_theta));

  const size_t per_heading = static_cast<size_t>(side) * side;
  std::vector<double> costs(per_heading * static_cast<size_t>(2 * half_theta + 1));
  for (int k = -half_theta; k <= half_theta; ++k) {
    lattice.EvaluateLattice(core::Pose2(start.x(), start.y(), start.theta() + k * step_theta), half,
                            std::span<double>(costs).subspan(
                                static_cast<size_t>(k + half_theta) * per_heading, per_heading));
  }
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
    candidates.emplace_back(start.x() + (i - half) * step_xy, start.y() + (j - half) * step_xy,
                            start.theta() + (kt - half_theta) * step_theta);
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
