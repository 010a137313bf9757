#include "solvers/pso.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "models/core/error.h"
#include "models/sensors/synthetic_scans.h"
#include "solvers/objective.h"
#include "solvers/registry.h"

namespace omnilrf::solvers {
namespace {

TEST(PsoOptions, ValidateNamesFieldValueAndRule) {
  try {
    PsoOptions{.swarm_size = 0}.Validate();
    FAIL();
  } catch (const core::InvalidOptions& e) {
    EXPECT_STREQ(e.what(), "pso: swarm_size = 0 particles; must be >= 2");
  }
  EXPECT_THROW((PsoOptions{.constriction = true}.Validate()), core::InvalidOptions);
  EXPECT_NO_THROW((PsoOptions{.cognitive = 2.05, .social = 2.05, .constriction = true}.Validate()));
}

// A smooth bowl with its minimum at (0.3, -0.2, 0.1).
void Bowl(std::span<const double> x, std::span<const double> y, std::span<const double> t,
          std::span<double> costs) {
  for (size_t i = 0; i < x.size(); ++i) {
    costs[i] = std::pow(x[i] - 0.3, 2) + std::pow(y[i] + 0.2, 2) + 4 * std::pow(t[i] - 0.1, 2);
  }
}

TEST(MinimizeWithSwarm, FindsTheMinimumOfABowlWithEveryVariant) {
  for (const PsoOptions& options :
       {PsoOptions::Thesis(), PsoOptions{.final_inertia = 0.4},
        PsoOptions{.cognitive = 2.05, .social = 2.05, .constriction = true},
        PsoOptions{.topology = PsoTopology::kRing}}) {
    const SwarmResult r = MinimizeWithSwarm(options, {-1, -1, -1}, {1, 1, 1}, {0, 0, 0}, Bowl);
    EXPECT_NEAR(r.best[0], 0.3, 1e-2);
    EXPECT_NEAR(r.best[1], -0.2, 1e-2);
    EXPECT_NEAR(r.best[2], 0.1, 1e-2);
    EXPECT_LE(r.evaluations, options.EvaluationBudget());
  }
}

TEST(MinimizeWithSwarm, StopsWhenTheSwarmStandsStill) {
  const SwarmResult r = MinimizeWithSwarm(PsoOptions{.max_iterations = 2000}, {-1, -1, -1},
                                          {1, 1, 1}, {0, 0, 0}, Bowl);
  EXPECT_EQ(r.termination, TerminationReason::kSwarmStill);
  EXPECT_LT(r.iterations, 2000);
}

TEST(MinimizeWithSwarm, RespectsTheEvaluationBudget) {
  const PsoOptions options{.swarm_size = 10, .max_evaluations = 95};
  const SwarmResult r = MinimizeWithSwarm(options, {-1, -1, -1}, {1, 1, 1}, {0, 0, 0}, Bowl);
  EXPECT_LE(r.evaluations, 95);
  EXPECT_EQ(r.termination, TerminationReason::kMaxEvaluations);
}

TEST(MinimizeWithSwarm, StoppedSumsMoveTheSwarmExactlyAsFullOnes) {
  // The matcher's path: each particle's sum stops once it cannot beat the particle's best.
  const sensors::synthetic::ScanPair pair = sensors::synthetic::MakePair(
      sensors::synthetic::LRoom(), core::Pose2(0.5, 0.3, 0.2), core::Pose2(0.3, -0.2, 0.1));
  const Objective objective(pair.reference, pair.source);
  const PsoOptions options{.swarm_size = 37, .max_iterations = 50, .still_tolerance = 0.0};
  const std::array<double, 3> lower = {-0.5, -0.8, -0.6}, upper = {1.0, 0.6, 0.8};
  const SwarmResult full = MinimizeWithSwarm(
      options, lower, upper, {0, 0, 0},
      [&](std::span<const double> x, std::span<const double> y, std::span<const double> t,
          std::span<double> c) { objective.EvaluateBatch(x, y, t, c); });
  int stopped = 0;
  const SwarmResult bounded = MinimizeWithSwarm(
      options, lower, upper, {0, 0, 0},
      [&](std::span<const double> x, std::span<const double> y, std::span<const double> t,
          std::span<const double> bounds, std::span<double> c) {
        objective.EvaluateBatchBelow(x, y, t, bounds, c);
        std::vector<double> exact(c.size());
        objective.EvaluateBatch(x, y, t, exact);
        for (size_t k = 0; k < c.size(); ++k) stopped += c[k] != exact[k];
      });
  EXPECT_EQ(bounded.best, full.best);
  EXPECT_EQ(bounded.best_cost, full.best_cost);
  EXPECT_EQ(bounded.iterations, full.iterations);
  EXPECT_EQ(bounded.evaluations, full.evaluations);
  EXPECT_GT(stopped, 0);  // the bounds did stop sums
}

// Oracle: on a tiny window the swarm's best is no worse than an exhaustive grid's.
TEST(PsoScanMatcher, BestIsNoWorseThanAGridSearchOnATinyWindow) {
  const auto pair = sensors::synthetic::MakePair(
      sensors::synthetic::LRoom(), core::Pose2(0.2, 0.1, 0.3), core::Pose2(0.12, -0.05, 0.04));
  const core::Pose2 guess(0.1, -0.03, 0.03);
  const PsoOptions options{
      .swarm_size = 20, .max_iterations = 80, .window = {.xy_meters = 0.05, .theta_degrees = 2.0}};
  PsoScanMatcher pso(options);
  const MatchResult result = pso.Match(pair.reference, pair.source, guess);
  const Objective objective(pair.reference, pair.source);
  double grid_best = std::numeric_limits<double>::infinity();
  const int steps = 20;
  for (int i = 0; i <= steps; ++i) {
    for (int j = 0; j <= steps; ++j) {
      for (int k = 0; k <= steps; ++k) {
        const core::Pose2 pose(guess.x() - 0.05 + 0.1 * i / steps,
                               guess.y() - 0.05 + 0.1 * j / steps,
                               guess.theta() + (-2.0 + 4.0 * k / steps) * M_PI / 180);
        grid_best = std::min(grid_best, objective.Evaluate(pose));
      }
    }
  }
  // Batch evaluation is single precision: allow its rounding.
  EXPECT_LE(result.cost, grid_best + 1e-6);
}

TEST(PsoScanMatcher, RecoversALargeOffsetInTheRoom) {
  const auto pair = sensors::synthetic::MakePair(
      sensors::synthetic::LRoom(), core::Pose2(0.0, 0.0, 0.0), core::Pose2(0.1, 0.05, 0.05));
  const core::Pose2 guess(0.9, -0.4, 0.05 + 0.5);  // 1 m, ~29° off
  auto matcher = CreateScanMatcher("pso+field-lm");
  const MatchResult result = matcher->Match(pair.reference, pair.source, guess);
  EXPECT_LT(result.pose.TranslationDistance(pair.truth), 0.02) << result.BriefReport();
  EXPECT_LT(result.pose.RotationDistance(pair.truth), 0.01) << result.BriefReport();
}

}  // namespace
}  // namespace omnilrf::solvers
