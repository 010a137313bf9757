#include "solvers/kd_tree.h"

#include <gtest/gtest.h>

#include "models/core/rng.h"

namespace omnilrf::solvers {
namespace {

TEST(KdTree2, AgreesWithBruteForceOnRandomClouds) {
  core::Rng rng(42);
  for (int n : {1, 2, 3, 17, 180, 1081}) {
    std::vector<Eigen::Vector2d> points(static_cast<size_t>(n));
    for (auto& p : points) p = {rng.Uniform(-10, 10), rng.Uniform(-5, 5)};
    // Duplicates and collinear runs stress the median split.
    if (n > 10) points[3] = points[7];
    const KdTree2 tree(points);
    for (int q = 0; q < 300; ++q) {
      const Eigen::Vector2d query(rng.Uniform(-12, 12), rng.Uniform(-7, 7));
      double best = std::numeric_limits<double>::infinity();
      for (const auto& p : points) best = std::min(best, (p - query).squaredNorm());
      const KdTree2::Neighbour nn = tree.Nearest(query);
      ASSERT_GE(nn.index, 0);
      EXPECT_DOUBLE_EQ(nn.squared_distance, best);
      EXPECT_DOUBLE_EQ((points[static_cast<size_t>(nn.index)] - query).squaredNorm(), best);
      // With a gate: found exactly when the nearest is inside it.
      const double gate = 1.0;
      const KdTree2::Neighbour gated = tree.Nearest(query, gate);
      EXPECT_EQ(gated.index >= 0, best < gate);
    }
  }
}

TEST(KdTree2, EmptyTreeFindsNothing) {
  const KdTree2 tree;
  EXPECT_EQ(tree.Nearest({0, 0}).index, -1);
}

}  // namespace
}  // namespace omnilrf::solvers
