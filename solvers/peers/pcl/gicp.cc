// pcl:gicp — PCL's pcl::GeneralizedIterativeClosestPoint (Segal, Haehnel & Thrun 2009,
// "Generalized-ICP", RSS), PCL's defaults (200 iterations, 5 m gate, 20 neighbours per
// covariance, BFGS inner optimiser).
// Deviation, and why: PCL's own covariances (computeCovariances) regularise the neighbours' 3×3
// covariance to a plane with normal = smallest eigenvector, which on a scan at z = 0 is always
// z, so every point would become the plane z = 0 and GICP would have nothing to align in the
// plane. The covariances are built here with PCL's formula — I − (1 − ε) n nᵀ, ε = 0.001 (PCL's
// gicp_epsilon_, which has no setter) — from the same k nearest neighbours (PCL's kd-tree, k =
// correspondence_randomness) but with n the normal in the scan plane (peer_common.h), i.e. each
// point lies on the vertical wall the scan cuts. They are passed with setSourceCovariances /
// setTargetCovariances, which PCL offers for covariances computed outside.
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#include <pcl/search/kdtree.h>

#include "solvers/peers/pcl/pcl_common.h"
#include "solvers/registry.h"

namespace omnilrf::solvers {
namespace peers {

struct PclGicpOptions {
  static constexpr const char* kName = "pcl:gicp";
  int maximum_iterations = 200;
  double max_correspondence_distance_meters = 5.0;
  double transformation_epsilon_meters = 5e-4;
  double rotation_epsilon = 2e-3;
  int correspondence_randomness = 20;
  int maximum_optimizer_iterations = 20;
  double translation_gradient_tolerance = 1e-2;
  double rotation_gradient_tolerance = 1e-2;

  template <typename Visitor>
  void Visit(Visitor& v) {
    v("maximum_iterations", maximum_iterations, "iterations", "PCL setMaximumIterations",
      core::AtLeast(1));
    v("max_correspondence_distance_m", max_correspondence_distance_meters, "m",
      "PCL setMaxCorrespondenceDistance", core::GreaterThan(0.0));
    v("transformation_epsilon_m", transformation_epsilon_meters, "m",
      "PCL setTransformationEpsilon: converged when every translation change is below",
      core::GreaterThan(0.0));
    v("rotation_epsilon", rotation_epsilon, "",
      "PCL setRotationEpsilon: converged when every rotation-matrix change is below",
      core::GreaterThan(0.0));
    v("correspondence_randomness", correspondence_randomness, "points",
      "PCL setCorrespondenceRandomness: neighbours per covariance", core::AtLeast(3));
    v("maximum_optimizer_iterations", maximum_optimizer_iterations, "iterations",
      "PCL setMaximumOptimizerIterations: BFGS iterations per step", core::AtLeast(1));
    v("translation_gradient_tolerance", translation_gradient_tolerance, "",
      "PCL setTranslationGradientTolerance", core::GreaterThan(0.0));
    v("rotation_gradient_tolerance", rotation_gradient_tolerance, "",
      "PCL setRotationGradientTolerance", core::GreaterThan(0.0));
  }
  void Validate() const { core::CheckRules(*this, kName); }
  // One pairing pass per iteration.
  SolverBudget Budget() const {
    return {.max_iterations = maximum_iterations, .max_evaluations = maximum_iterations};
  }
};

namespace {

using GicpCloud = pcl::PointCloud<pcl::PointXYZ>;
using Gicp = pcl::GeneralizedIterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>;

// PCL's plane-regularised covariance, I − (1 − ε) n nᵀ, with n the scan-plane normal of each
// point's k nearest neighbours.
Gicp::MatricesVectorPtr WallCovariances(const GicpCloud::Ptr& cloud, int k) {
  pcl::search::KdTree<pcl::PointXYZ> tree;
  tree.setInputCloud(cloud);
  constexpr double kGicpEpsilon = 0.001;
  auto covariances = std::make_shared<Gicp::MatricesVector>();
  covariances->reserve(cloud->size());
  pcl::Indices indices;
  std::vector<float> squared_distances;
  for (const pcl::PointXYZ& point : *cloud) {
    const int found = tree.nearestKSearch(point, k, indices, squared_distances);
    const Eigen::Vector2d n2 = ScanPlaneNormal(found, [&](int j) {
      const pcl::PointXYZ& q = (*cloud)[static_cast<size_t>(indices[static_cast<size_t>(j)])];
      return Eigen::Vector2d(q.x, q.y);
    });
    const Eigen::Vector3d n(n2.x(), n2.y(), 0.0);
    covariances->push_back(Eigen::Matrix3d::Identity() - (1.0 - kGicpEpsilon) * n * n.transpose());
  }
  return covariances;
}

}  // namespace

SearchOutcome Align(const MatchProblem& problem, const core::Pose2& start,
                    const PclGicpOptions& options) {
  QuietPcl();
  const GicpCloud::Ptr source = CloudOf<GicpCloud>(problem.source());
  const GicpCloud::Ptr reference = CloudOf<GicpCloud>(problem.reference());
  CountedRegistration<Gicp> gicp;
  gicp.setInputSource(source);
  gicp.setInputTarget(reference);
  gicp.setSourceCovariances(WallCovariances(source, options.correspondence_randomness));
  gicp.setTargetCovariances(WallCovariances(reference, options.correspondence_randomness));
  gicp.setMaximumIterations(options.maximum_iterations);
  gicp.setMaxCorrespondenceDistance(options.max_correspondence_distance_meters);
  gicp.setTransformationEpsilon(options.transformation_epsilon_meters);
  gicp.setRotationEpsilon(options.rotation_epsilon);
  gicp.setCorrespondenceRandomness(options.correspondence_randomness);
  gicp.setMaximumOptimizerIterations(options.maximum_optimizer_iterations);
  gicp.setTranslationGradientTolerance(options.translation_gradient_tolerance);
  gicp.setRotationGradientTolerance(options.rotation_gradient_tolerance);
  SearchOutcome outcome = RunRegistration(gicp, start);
  ReadConvergedFlag(problem, options.maximum_iterations, "PCL GICP", &outcome);
  return outcome;
}

}  // namespace peers

SolverEntry PclGicpSolver() {
  return SolverEntryFor<peers::PeerScanMatcher<peers::PclGicpOptions>, peers::PclGicpOptions>(
      peers::PclGicpOptions::kName,
      "[" + peers::PclVersion() +
          "] pcl::GeneralizedIterativeClosestPoint, plane-to-plane with scan-plane covariances "
          "(local)");
}

}  // namespace omnilrf::solvers
