#include "solvers/icp_point.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "models/core/angles.h"
#include "solvers/kd_tree.h"
#include "solvers/registry.h"

namespace omnilrf::solvers {

void IcpPointOptions::Validate() const { core::CheckRules(*this, "icp-point"); }

IcpPointScanMatcher::IcpPointScanMatcher(const IcpPointOptions& options) : options_(options) {
  options_.Validate();
}

namespace {

// Point-to-point pairs and Arun et al.'s closed-form step.
struct PointToPoint {
  struct Pair {
    double squared_error;
    int source;
    int reference;
  };
  const MatchProblem& problem;
  const KdTree2& tree;
  double gate2;

  void Collect(const core::Pose2& pose, std::vector<Pair>* pairs) const {
    const std::span<const Eigen::Vector2d> source = problem.source();
    for (size_t i = 0; i < source.size(); ++i) {
      const KdTree2::Neighbour nn = tree.Nearest(pose.TransformPoint(source[i]), gate2);
      if (nn.index >= 0) pairs->push_back({nn.squared_distance, static_cast<int>(i), nn.index});
    }
  }

  bool Solve(std::span<const Pair> kept, const core::Pose2& /*pose*/, core::Pose2* next) const {
    const std::span<const Eigen::Vector2d> source = problem.source();
    const std::span<const Eigen::Vector2d> reference = problem.reference();
    // Centroids, then the rotation from the 2×2 cross-covariance.
    Eigen::Vector2d source_mean = Eigen::Vector2d::Zero(), reference_mean = Eigen::Vector2d::Zero();
    for (const Pair& pair : kept) {
      source_mean += source[pair.source];
      reference_mean += reference[pair.reference];
    }
    source_mean /= static_cast<double>(kept.size());
    reference_mean /= static_cast<double>(kept.size());
    double sxx = 0.0, sxy = 0.0, syx = 0.0, syy = 0.0;
    for (const Pair& pair : kept) {
      const Eigen::Vector2d p = source[pair.source] - source_mean;
      const Eigen::Vector2d q = reference[pair.reference] - reference_mean;
      sxx += p.x() * q.x();
      sxy += p.x() * q.y();
      syx += p.y() * q.x();
      syy += p.y() * q.y();
    }
    const double theta = std::atan2(sxy - syx, sxx + syy);
    const Eigen::Vector2d t =
        reference_mean - core::Pose2(0.0, 0.0, theta).RotationMatrix() * source_mean;
    *next = core::Pose2(t.x(), t.y(), theta);
    return std::isfinite(t.x()) && std::isfinite(t.y());
  }

  static const char* PairsName() { return "point pairs"; }
};

}  // namespace

SearchOutcome IcpPointScanMatcher::DoMatch(const MatchProblem& problem, const core::Pose2& start) {
  const double gate = options_.loop.max_correspondence_distance_meters;
  PointToPoint kind{problem, problem.Tree(), gate * gate};
  return RunIcpLoop(problem, start, options_.loop, kind);
}

SolverEntry IcpPointSolver() {
  return SolverEntryFor<IcpPointScanMatcher, IcpPointOptions>(
      "icp-point", "point-to-point ICP, Besl-McKay with kd-tree and trimming (local)");
}

}  // namespace omnilrf::solvers
