// Open3D's ICP family (open3d::pipelines::registration, Open3D 0.16) behind ScanMatcher, shared
// by open3d:icp-point (TransformationEstimationPointToPoint; Besl & McKay 1992), open3d:icp-plane
// (TransformationEstimationPointToPlane; Chen & Medioni 1992) and open3d:gicp
// (RegistrationGeneralizedICP; Segal et al. 2009): the options under Open3D's names with Open3D's
// defaults (ICPConvergenceCriteria: relative fitness and RMSE 1e-6, 30 iterations; normals from
// the 30 nearest neighbours, EstimateNormals' KDTreeSearchParamKNN default; GICP ε = 1e-3). No
// Open3D type here: Open3D is included by open3d_registration.cc only.
//
// Deviations, and why:
// - Open3D has no default correspondence distance (RegistrationICP requires one); 1.0 m is
//   omnilrf icp-point's gate.
// - Normals (point-to-plane's target, GICP's covariances, which Open3D builds from normals as
//   planes with variance ε along the normal) are the scan-plane normals of the k nearest
//   neighbours found with Open3D's KDTreeFlann (peer_common.h): EstimateNormals on a scan at
//   z = 0 returns (0, 0, 1) for every point.
// - Open3D runs its loops with OpenMP on every core; the adapter runs them on one thread (the
//   harness times every solver on one), restoring the caller's setting afterwards.
// - Open3D's RegistrationResult has no iteration count or convergence flag: iterations are the
//   calls of the transformation estimation (one per iteration), and converged means the loop
//   ended before max_iteration by Open3D's relative fitness / RMSE test.
#pragma once

#include <string>

#include "models/core/option_schema.h"
#include "solvers/scan_matcher.h"

namespace omnilrf::solvers::peers {

enum class Open3dMethod { kPointToPoint, kPointToPlane, kGeneralized };

struct Open3dIcpOptions {
  double max_correspondence_distance_meters = 1.0;
  int max_iteration = 30;
  double relative_fitness = 1e-6;
  double relative_rmse_meters = 1e-6;
  int normal_knn = 30;        // point-to-plane and GICP
  double epsilon = 1e-3;      // GICP
  bool with_scaling = false;  // point-to-point

  template <typename Visitor>
  void Visit(Visitor& v, Open3dMethod method) {
    v("max_correspondence_distance_m", max_correspondence_distance_meters, "m",
      "Open3D max_correspondence_distance (no Open3D default)", core::GreaterThan(0.0));
    v("max_iteration", max_iteration, "iterations", "Open3D ICPConvergenceCriteria max_iteration",
      core::AtLeast(1));
    v("relative_fitness", relative_fitness, "",
      "Open3D ICPConvergenceCriteria relative_fitness: stop when the inlier fraction changes less",
      core::AtLeast(0.0));
    v("relative_rmse_m", relative_rmse_meters, "m",
      "Open3D ICPConvergenceCriteria relative_rmse: and the inlier RMSE changes less",
      core::AtLeast(0.0));
    if (method == Open3dMethod::kPointToPoint) {
      v("with_scaling", with_scaling, "",
        "Open3D TransformationEstimationPointToPoint with_scaling (a similarity, not rigid)");
    } else {
      v("normal_knn", normal_knn, "points", "neighbours per normal (Open3D KDTreeSearchParamKNN)",
        core::AtLeast(2));
    }
    if (method == Open3dMethod::kGeneralized) {
      v("epsilon", epsilon, "", "Open3D GICP epsilon: covariance along the normal",
        core::GreaterThan(0.0));
    }
  }
  // Open3D pairs once before its loop and once per iteration.
  SolverBudget Budget() const {
    return {.max_iterations = max_iteration, .max_evaluations = max_iteration + 1};
  }
};

SearchOutcome AlignWithOpen3d(const MatchProblem& problem, const core::Pose2& start,
                              const Open3dIcpOptions& options, Open3dMethod method);

// "Open3D 0.16.1".
std::string Open3dVersion();

}  // namespace omnilrf::solvers::peers
