// open3d:icp-point — Open3D's RegistrationICP, TransformationEstimationPointToPoint
// (open3d_registration.h), Open3D's defaults.
#include "solvers/peers/open3d/open3d_registration.h"
#include "solvers/peers/peer_common.h"
#include "solvers/registry.h"

namespace omnilrf::solvers {
namespace peers {

struct Open3dIcpPointOptions {
  static constexpr const char* kName = "open3d:icp-point";
  Open3dIcpOptions icp;

  template <typename Visitor>
  void Visit(Visitor& v) {
    icp.Visit(v, Open3dMethod::kPointToPoint);
  }
  void Validate() const { core::CheckRules(*this, kName); }
  SolverBudget Budget() const { return icp.Budget(); }
};

SearchOutcome Align(const MatchProblem& problem, const core::Pose2& start,
                    const Open3dIcpPointOptions& options) {
  return AlignWithOpen3d(problem, start, options.icp, Open3dMethod::kPointToPoint);
}

}  // namespace peers

SolverEntry Open3dIcpPointSolver() {
  return SolverEntryFor<peers::PeerScanMatcher<peers::Open3dIcpPointOptions>,
                        peers::Open3dIcpPointOptions>(
      peers::Open3dIcpPointOptions::kName,
      "[" + peers::Open3dVersion() +
          "] open3d::pipelines::registration::RegistrationICP, "
          "TransformationEstimationPointToPoint (local)");
}

}  // namespace omnilrf::solvers
