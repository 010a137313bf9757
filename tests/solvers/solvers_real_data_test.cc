// The solvers on real scan pairs: the convergence-basin protocol's intel pairs
// (../shared/data/README.md). Skips without the data.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "experiments/io/carmen_log.h"
#include "experiments/metrics/basin.h"
#include "solvers/bnb.h"
#include "tests/support/test_support.h"

namespace omnilrf::solvers {
namespace {

namespace metrics = experiments::metrics;

std::vector<Eigen::Vector2d> FinitePoints(const sensors::LaserScan& scan) {
  std::vector<Eigen::Vector2d> points;
  for (const Eigen::Vector2d& p : scan.ToPoints()) {
    if (std::isfinite(p.x()) && std::isfinite(p.y())) points.push_back(p);
  }
  return points;
}

TEST(BranchAndBoundOnIntel, EveryBasinPairGetsTheExhaustiveLatticesBestPose) {
  OMNILRF_SKIP_WITHOUT_REAL_DATA("carmen");
  const auto log = experiments::io::ReadCarmenLog(
      (testing::RealDataDir() / "carmen" / "intel-corrected.log.gz").string());
  const std::vector<metrics::PosedScan> scans = metrics::PosedScansOf(log);
  metrics::BasinProtocol protocol;
  protocol.stride = 3;
  const std::vector<metrics::BasinPair> pairs = metrics::MakeBasinPairs(scans, protocol);
  ASSERT_EQ(pairs.size(), 303u);
  const BnbOptions options;
  std::int64_t searched = 0, lattice_poses = 0;
  for (size_t p = 0; p < pairs.size(); ++p) {
    const std::vector<Eigen::Vector2d> reference = FinitePoints(*pairs[p].reference);
    const std::vector<Eigen::Vector2d> source = FinitePoints(*pairs[p].source);
    // Two cells of the basin's grid: (1.0 m, 30°), where only global methods work, and
    // (0.3 m, 10°).
    for (const auto& [t_index, r_index] : {std::pair<size_t, size_t>{5, 4}, {3, 2}}) {
      const core::Pose2 guess =
          metrics::BasinInitialGuess(pairs[p].truth, protocol, p, t_index, r_index);
      const MatchProblem problem(reference, source, guess, ObjectiveOptions{},
                                 options.lattice.window);
      const Objective objective = MakeLatticeObjective(problem, options.lattice.field);
      const Lattice lattice =
          MakeLattice(objective, problem.window(), options.lattice.angular_step_degrees, guess);
      std::vector<double> costs(lattice.size());
      EvaluateWholeLattice(objective, lattice, costs);
      const size_t expected =
          static_cast<size_t>(std::min_element(costs.begin(), costs.end()) - costs.begin());
      const LatticeSearch found = BranchAndBoundLattice(objective, lattice, options.depth);
      ASSERT_EQ(found.index, expected) << "pair " << p << " cell " << t_index << "," << r_index;
      ASSERT_EQ(found.cost, costs[expected]) << "pair " << p;
      searched += found.bounds + found.poses;
      lattice_poses += static_cast<std::int64_t>(lattice.size());
    }
  }
  // Branch and bound scores a small part of what the exhaustive scan does.
  EXPECT_LT(searched, lattice_poses / 5);
  std::cout << "bnb: " << searched << " blocks and poses for " << lattice_poses
            << " lattice poses\n";
}

}  // namespace
}  // namespace omnilrf::solvers
