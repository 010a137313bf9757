// The Ceres pose graph: a loop closes, wrong closures cannot bend it, same input ⇒ same graph.
#include "solvers/pose_graph.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "models/core/error.h"

namespace omnilrf::solvers {
namespace {

// A corridor loop driven three times: 4 sides of 5 m, a node every 0.5 m, the truth and an
// odometry chain that drifts in heading (so the chain alone misses the start by metres).
struct Loop {
  std::vector<core::Pose2> truth;
  std::vector<core::Pose2> odometry;  // chained measured increments
  std::vector<PoseGraphEdge> odometry_edges;
};

Loop MakeLoop(std::uint64_t seed) {
  Loop loop;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  core::Pose2 pose;
  for (int lap = 0; lap < 3; ++lap) {
    for (int side = 0; side < 4; ++side) {
      for (int step = 0; step < 10; ++step) {
        loop.truth.push_back(pose);
        pose = pose * core::Pose2(0.5, 0.0, step == 9 ? std::numbers::pi / 2 : 0.0);
      }
    }
  }
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  information.diagonal() << 1.0 / (0.02 * 0.02), 1.0 / (0.02 * 0.02), 1.0 / (0.01 * 0.01);
  loop.odometry.push_back(loop.truth.front());
  for (size_t k = 1; k < loop.truth.size(); ++k) {
    const core::Pose2 exact = core::Pose2::Between(loop.truth[k - 1], loop.truth[k]);
    const core::Pose2 measured(exact.x() + 0.02 * noise(rng), exact.y() + 0.02 * noise(rng),
                               exact.theta() + 0.01 + 0.01 * noise(rng));  // 0.01 rad bias
    loop.odometry.push_back(loop.odometry.back() * measured);
    loop.odometry_edges.push_back({.from = static_cast<int>(k - 1),
                                   .to = static_cast<int>(k),
                                   .measurement = measured,
                                   .information = information});
  }
  return loop;
}

// Closures between every node of lap 2 and 3 and the same place on lap 1, exact to 1 cm.
std::vector<PoseGraphEdge> CorrectClosures(const Loop& loop) {
  std::vector<PoseGraphEdge> closures;
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  information.diagonal() << 1e4, 1e4, 1e4;
  const int per_lap = 40;
  for (int k = per_lap; k < static_cast<int>(loop.truth.size()); k += 2) {
    const int earlier = k % per_lap;
    closures.push_back({.from = earlier,
                        .to = k,
                        .measurement = core::Pose2::Between(loop.truth[earlier], loop.truth[k]),
                        .information = information,
                        .loop_closure = true});
  }
  return closures;
}

PoseGraph Graph(const std::vector<core::Pose2>& initial, const std::vector<PoseGraphEdge>& a,
                const std::vector<PoseGraphEdge>& b = {}) {
  PoseGraph graph;
  for (size_t k = 0; k < initial.size(); ++k) graph.SetNode(static_cast<int>(k), initial[k]);
  for (const PoseGraphEdge& e : a) graph.AddEdge(e);
  for (const PoseGraphEdge& e : b) graph.AddEdge(e);
  return graph;
}

double MaxError(const PoseGraph& graph, const std::vector<core::Pose2>& truth) {
  double worst = 0.0;
  for (const auto& [id, pose] : graph.nodes()) {
    worst = std::max(worst, pose.TranslationDistance(truth[static_cast<size_t>(id)]));
  }
  return worst;
}

TEST(PoseGraph, ClosesASimulatedLoopDrivenThreeTimes) {
  const Loop loop = MakeLoop(1);
  PoseGraph open = Graph(loop.odometry, loop.odometry_edges);
  const double open_error = MaxError(open, loop.truth);
  EXPECT_GT(open_error, 1.0);  // the biased chain misses by metres
  PoseGraph closed = Graph(loop.odometry, loop.odometry_edges, CorrectClosures(loop));
  const PoseGraphSummary summary = closed.Optimize();
  EXPECT_TRUE(summary.converged) << summary.BriefReport();
  EXPECT_LT(summary.final_cost, summary.initial_cost);
  // What is left is the odometry noise spread along each lap (2 cm per step).
  EXPECT_LT(MaxError(closed, loop.truth), 0.2);
  EXPECT_LT(MaxError(closed, loop.truth), 0.1 * open_error);
}

// 20 % wrong closures (random places, confident information) added to a correct graph: the
// Cauchy loss down-weights them, and no pose moves by more than 0.10 m.
TEST(PoseGraph, TwentyPercentWrongClosuresMoveNoPoseByMoreThanTenCentimetres) {
  const Loop loop = MakeLoop(2);
  const std::vector<PoseGraphEdge> correct = CorrectClosures(loop);
  PoseGraph reference = Graph(loop.odometry, loop.odometry_edges, correct);
  reference.Optimize();
  std::vector<PoseGraphEdge> closures = correct;
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> node(0, static_cast<int>(loop.truth.size()) - 1);
  std::uniform_real_distribution<double> offset(-3.0, 3.0);
  const size_t wrong = (correct.size() + loop.odometry_edges.size()) / 5;
  for (size_t i = 0; i < wrong; ++i) {
    int a = node(rng), b = node(rng);
    if (std::abs(a - b) < 2) b = (a + 20) % static_cast<int>(loop.truth.size());
    closures.push_back({.from = a,
                        .to = b,
                        .measurement = core::Pose2(offset(rng), offset(rng), offset(rng)),
                        .information = correct.front().information,
                        .loop_closure = true});
  }
  std::vector<core::Pose2> start;
  for (const auto& [id, pose] : reference.nodes()) start.push_back(pose);
  PoseGraph polluted = Graph(start, loop.odometry_edges, closures);
  polluted.Optimize();
  double worst = 0.0;
  for (const auto& [id, pose] : polluted.nodes()) {
    worst = std::max(worst, pose.TranslationDistance(reference.nodes().at(id)));
  }
  EXPECT_LT(worst, 0.10);
}

TEST(PoseGraph, SameInputGivesTheSameGraph) {
  const Loop loop = MakeLoop(3);
  PoseGraph a = Graph(loop.odometry, loop.odometry_edges, CorrectClosures(loop));
  PoseGraph b = Graph(loop.odometry, loop.odometry_edges, CorrectClosures(loop));
  a.Optimize();
  b.Optimize();
  for (const auto& [id, pose] : a.nodes()) {
    const core::Pose2& other = b.nodes().at(id);
    EXPECT_EQ(pose.x(), other.x());
    EXPECT_EQ(pose.y(), other.y());
    EXPECT_EQ(pose.theta(), other.theta());
  }
}

TEST(PoseGraph, KeepsTheFirstNodeAndWrapsHeadingsAcrossPi) {
  PoseGraph graph;
  graph.SetNode(0, core::Pose2(1.0, 2.0, 3.1));
  graph.SetNode(1, core::Pose2(1.0, 2.0, -3.1));
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity() * 100.0;
  graph.AddEdge(
      {.from = 0, .to = 1, .measurement = core::Pose2(0.0, 0.0, 0.1), .information = information});
  graph.Optimize();
  EXPECT_TRUE(graph.nodes().at(0).IsApprox(core::Pose2(1.0, 2.0, 3.1)));
  EXPECT_NEAR(core::Pose2::Between(graph.nodes().at(0), graph.nodes().at(1)).theta(), 0.1, 1e-6);
}

TEST(PoseGraph, RejectsAMissingNodeAndAnIndefiniteInformation) {
  PoseGraph graph;
  graph.SetNode(0, core::Pose2());
  graph.SetNode(1, core::Pose2());
  EXPECT_THROW(graph.AddEdge({.from = 0, .to = 2}), core::InvalidInput);
  Eigen::Matrix3d indefinite = Eigen::Matrix3d::Identity();
  indefinite(2, 2) = -1.0;
  EXPECT_THROW(graph.AddEdge({.from = 0, .to = 1, .information = indefinite}), core::InvalidInput);
  EXPECT_FALSE(IsPositiveDefiniteInformation(indefinite));
  EXPECT_TRUE(IsPositiveDefiniteInformation(Eigen::Matrix3d::Identity()));
}

}  // namespace
}  // namespace omnilrf::solvers
