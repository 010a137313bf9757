#include "solvers/bnb.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "models/core/rng.h"
#include "models/sensors/synthetic_scans.h"
#include "solvers/registry.h"

namespace omnilrf::solvers {
namespace {

// The exhaustive scan's best: the lowest cost, ties to the lowest index.
size_t ExhaustiveBest(const std::vector<double>& costs) {
  return static_cast<size_t>(std::min_element(costs.begin(), costs.end()) - costs.begin());
}

TEST(BranchAndBoundLattice, FindsTheExhaustiveBestFromManyStartsAtEveryDepth) {
  const auto pair = sensors::synthetic::MakePair(
      sensors::synthetic::LRoom(), core::Pose2(0.4, 0.3, 0.2), core::Pose2(0.25, -0.1, 0.06),
      sensors::synthetic::ScanSpec{.noise_stddev = 0.01});
  core::Rng rng(11);
  for (int trial = 0; trial < 12; ++trial) {
    const core::Pose2 start(pair.truth.x() + rng.Uniform(-1.0, 1.0),
                            pair.truth.y() + rng.Uniform(-1.0, 1.0),
                            pair.truth.theta() + rng.Uniform(-0.8, 0.8));
    const MatchProblem problem(pair.reference, pair.source, start, ObjectiveOptions{},
                               SearchWindow{.xy_meters = 0.8, .theta_degrees = 20.0});
    const Objective objective = MakeLatticeObjective(
        problem, {.resolution_meters = 0.1, .truncation_meters = 0.5, .max_points = 90});
    const Lattice lattice = MakeLattice(objective, problem.window(), 1.5, start);
    std::vector<double> costs(lattice.size());
    EvaluateWholeLattice(objective, lattice, costs);
    const size_t expected = ExhaustiveBest(costs);
    for (int depth : {1, 2, 3, 4, 5, 6}) {
      const LatticeSearch found = BranchAndBoundLattice(objective, lattice, depth);
      EXPECT_EQ(found.index, expected) << "trial " << trial << " depth " << depth;
      EXPECT_EQ(found.cost, costs[expected]) << "trial " << trial << " depth " << depth;
    }
  }
}

TEST(BranchAndBoundLattice, ScoresFewerPosesThanTheLatticeHolds) {
  const auto pair = sensors::synthetic::MakePair(
      sensors::synthetic::LRoom(), core::Pose2(0.4, 0.3, 0.2), core::Pose2(0.25, -0.1, 0.06));
  const core::Pose2 start(0.9, 0.3, 0.4);
  const MatchProblem problem(pair.reference, pair.source, start, ObjectiveOptions{});
  const Objective objective = MakeLatticeObjective(
      problem, {.resolution_meters = 0.1, .truncation_meters = 0.5, .max_points = 90});
  const Lattice lattice = MakeLattice(objective, problem.window(), 1.5, start);
  const LatticeSearch found = BranchAndBoundLattice(objective, lattice, 5);
  EXPECT_LT(found.bounds + found.poses, static_cast<std::int64_t>(lattice.size() / 10));
  EXPECT_LT(lattice.PoseAt(found.index).TranslationDistance(pair.truth), 0.1);
  EXPECT_EQ(objective.evaluations(), found.bounds + found.poses);
}

TEST(BnbScanMatcher, BadOptionsNameTheKeyAndItsUnit) {
  try {
    CreateScanMatcher("bnb", "depth=0");
    FAIL();
  } catch (const core::InvalidOptions& e) {
    EXPECT_NE(std::string(e.what()).find("depth"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("levels"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace omnilrf::solvers
