#include <gtest/gtest.h>
#include <Eigen/LU>

#include <cmath>

#include "models/core/rng.h"
#include "models/sensors/synthetic_scans.h"
#include "solvers/icp_line.h"
#include "solvers/icp_point.h"

namespace omnilrf::solvers {
namespace {

// Oracle for the closed-form PLICP step: random lines through points moved by a known pose give
// back exactly that pose, and the step beats a fine θ sweep with t solved per θ.
TEST(SolvePointToLineStep, RecoversAnExactMotionAndBeatsAThetaSweep) {
  core::Rng rng(11);
  const core::Pose2 truth(0.4, -0.25, 0.3);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  Eigen::Vector4d g = Eigen::Vector4d::Zero();
  std::vector<std::pair<Eigen::Vector4d, double>> rows;
  for (int k = 0; k < 40; ++k) {
    const Eigen::Vector2d p(rng.Uniform(-5, 5), rng.Uniform(-5, 5));
    const double angle = rng.Uniform(0, 2 * M_PI);
    const Eigen::Vector2d n(std::cos(angle), std::sin(angle));
    const Eigen::Vector2d q =
        truth.TransformPoint(p) + rng.Uniform(-1, 1) * Eigen::Vector2d(-n.y(), n.x());
    const Eigen::Vector4d a(n.x(), n.y(), n.x() * p.x() + n.y() * p.y(),
                            n.y() * p.x() - n.x() * p.y());
    const double b = n.dot(q) + (k % 2 ? 0.01 : -0.01) * rng.Uniform();
    m += a * a.transpose();
    g += b * a;
    rows.emplace_back(a, b);
  }
  core::Pose2 pose;
  ASSERT_TRUE(SolvePointToLineStep(m, g, Eigen::Vector2d::Zero(), 0.0, &pose));
  EXPECT_NEAR(pose.x(), truth.x(), 0.01);
  EXPECT_NEAR(pose.y(), truth.y(), 0.01);
  EXPECT_NEAR(pose.theta(), truth.theta(), 0.005);
  auto cost = [&](const core::Pose2& p) {
    const Eigen::Vector4d x(p.x(), p.y(), std::cos(p.theta()), std::sin(p.theta()));
    double sum = 0;
    for (const auto& [a, b] : rows) sum += std::pow(a.dot(x) - b, 2);
    return sum;
  };
  double sweep_best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 20000; ++k) {
    const double theta = -M_PI + 2 * M_PI * k / 20000;
    const Eigen::Vector2d z(std::cos(theta), std::sin(theta));
    const Eigen::Vector2d t =
        m.topLeftCorner<2, 2>().inverse() * (g.head<2>() - m.topRightCorner<2, 2>() * z);
    sweep_best = std::min(sweep_best, cost(core::Pose2(t.x(), t.y(), theta)));
  }
  EXPECT_LE(cost(pose), sweep_best + 1e-12);
}

TEST(IcpPointScanMatcher, RecoversASmallOffsetInTheRoom) {
  const auto pair = sensors::synthetic::MakePair(
      sensors::synthetic::LRoom(), core::Pose2(0.3, 0.2, 0.1), core::Pose2(0.2, -0.1, 0.08));
  IcpPointScanMatcher icp;
  const MatchResult r = icp.Match(pair.reference, pair.source, core::Pose2());
  // Point-to-point on 1° samples is biased by the sampling; a few centimetres is its accuracy.
  EXPECT_LT(r.pose.TranslationDistance(pair.truth), 0.05) << r.BriefReport();
  EXPECT_LT(r.pose.RotationDistance(pair.truth), 0.02) << r.BriefReport();
}

TEST(IcpLineScanMatcher, RecoversASmallOffsetInTheRoomPrecisely) {
  const auto pair = sensors::synthetic::MakePair(
      sensors::synthetic::LRoom(), core::Pose2(0.3, 0.2, 0.1), core::Pose2(0.2, -0.1, 0.08));
  IcpLineScanMatcher icp;
  const MatchResult r = icp.Match(pair.reference, pair.source, core::Pose2());
  EXPECT_LT(r.pose.TranslationDistance(pair.truth), 0.005) << r.BriefReport();
  EXPECT_LT(r.pose.RotationDistance(pair.truth), 0.002) << r.BriefReport();
  EXPECT_TRUE(r.converged);
}

}  // namespace
}  // namespace omnilrf::solvers
