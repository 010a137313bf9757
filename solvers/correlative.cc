#include "solvers/correlative.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "models/core/angles.h"
#include "solvers/option_schema.h"

namespace omnilrf::solvers {

void CorrelativeOptions::Validate() const {
  using internal::Require;
  constexpr std::string_view kOwner = "CorrelativeOptions";
  Require(window_xy_meters >= 0.0, kOwner, "window_xy_meters", window_xy_meters, ">= 0");
  Require(window_theta_degrees >= 0.0 && window_theta_degrees <= 180.0, kOwner,
          "window_theta_degrees", window_theta_degrees, "in [0, 180]");
  Require(resolution_meters > 0.0, kOwner, "resolution_meters", resolution_meters, "> 0");
  Require(truncation_meters >= resolution_meters, kOwner, "truncation_meters", truncation_meters,
          ">= resolution_meters");
  Require(angular_step_degrees > 0.0, kOwner, "angular_step_degrees", angular_step_degrees, "> 0");
  Require(window_xy_meters / resolution_meters <= 200.0, kOwner, "window_xy_meters",
          window_xy_meters, "<= 200 * resolution_meters");
  Require(max_points >= 0, kOwner, "max_points", max_points, ">= 0");
  Require(candidates >= 1, kOwner, "candidates", candidates, ">= 1");
  refine.Validate();
}

CorrelativeScanMatcher::CorrelativeScanMatcher(const CorrelativeOptions& options)
    : options_(options) {
  options_.Validate();
}

SearchOutcome CorrelativeScanMatcher::DoMatch(const MatchProblem& problem,
                                              const core::Pose2& start) {
  ObjectiveOptions coarse = problem.objective().options();
  coarse.resolution_meters = options_.resolution_meters;
  coarse.truncation_meters = options_.truncation_meters;
  coarse.interpolation = Interpolation::kNearest;
  const std::vector<Eigen::Vector2d> points = Subsample(problem.source(), options_.max_points);
  const Objective lattice = problem.MakeObjective(coarse, points);
  // The field may have been coarsened to fit max_cells: step by its actual cell.
  const double step_xy = lattice.field().resolution_meters();
  const int half = static_cast<int>(std::ceil(options_.window_xy_meters / step_xy));
  const int side = 2 * half + 1;
  const double step_theta = core::DegreesToRadians(options_.angular_step_degrees);
  const int half_theta = static_cast<int>(
      std::ceil(core::DegreesToRadians(options_.window_theta_degrees) / step_theta));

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

std::unique_ptr<ScanMatcher> MakeCorrelativeMatcher(core::OptionMap* options,
                                                    const std::string& prefix) {
  return std::make_unique<CorrelativeScanMatcher>(
      ReadOptions(options, CorrelativeOptions::Default(), prefix));
}

}  // namespace omnilrf::solvers
