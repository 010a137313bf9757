// open3d:icp-plane — Open3D's RegistrationICP, TransformationEstimationPointToPlane with scan-plane
// normals (open3d_registration.h), Open3D's defaults.
#include "solvers/peers/open3d/open3d_registration.h"
#include "solvers/peers/peer_common.h"
#include "solvers/registry.h"

namespace omnilrf::solvers {
namespace peers {

struct Open3dIcpPlaneOptions {
  static constexpr const char* kName = "open3d:icp-plane";
  Open3dIcpOptions icp;

  template <typename Visitor>
  void Visit(Visitor& v) {
    icp.Visit(v, Open3dMethod::kPointToPlane);
  }
  void Validate() const { core::CheckRules(*this, kName); }
  SolverBudget Budget() const { return icp.Budget(); }
};

SearchOutcome Align(const MatchProblem& problem, const core::Pose2& start,
                    const Open3dIcpPlaneOptions& options) {
  return AlignWithOpen3d(problem, start, options.icp, Open3dMethod::kPointToPlane);
}

}  // namespace peers

SolverEntry Open3dIcpPlaneSolver() {
  return SolverEntryFor<peers::PeerScanMatcher<peers::Open3dIcpPlaneOptions>,
                        peers::Open3dIcpPlaneOptions>(
      peers::Open3dIcpPlaneOptions::kName,
      "[" + peers::Open3dVersion() +
          "] open3d::pipelines::registration::RegistrationICP, "
          "TransformationEstimationPointToPlane with scan-plane normals (local)");
}

}  // namespace omnilrf::solvers
