// open3d:gicp — Open3D's RegistrationGeneralizedICP with scan-plane normals
// (open3d_registration.h), Open3D's defaults.
#include "solvers/peers/open3d/open3d_registration.h"
#include "solvers/peers/peer_common.h"
#include "solvers/registry.h"

namespace omnilrf::solvers {
namespace peers {

struct Open3dGicpOptions {
  static constexpr const char* kName = "open3d:gicp";
  Open3dIcpOptions icp;

  template <typename Visitor>
  void Visit(Visitor& v) {
    icp.Visit(v, Open3dMethod::kGeneralized);
  }
  void Validate() const { core::CheckRules(*this, kName); }
  SolverBudget Budget() const { return icp.Budget(); }
};

SearchOutcome Align(const MatchProblem& problem, const core::Pose2& start,
                    const Open3dGicpOptions& options) {
  return AlignWithOpen3d(problem, start, options.icp, Open3dMethod::kGeneralized);
}

}  // namespace peers

SolverEntry Open3dGicpSolver() {
  return SolverEntryFor<peers::PeerScanMatcher<peers::Open3dGicpOptions>, peers::Open3dGicpOptions>(
      peers::Open3dGicpOptions::kName,
      "[" + peers::Open3dVersion() +
          "] open3d::pipelines::registration::RegistrationGeneralizedICP with scan-plane normals "
          "(local)");
}

}  // namespace omnilrf::solvers
