// pcl:icp — PCL's pcl::IterativeClosestPoint on the scans as PointXYZ clouds at z = 0
// (pcl_common.h), PCL's defaults: 10 iterations, no correspondence gate.
#include "solvers/peers/pcl/pcl_common.h"
#include "solvers/registry.h"

namespace omnilrf::solvers {
namespace peers {

struct PclIcpOptions {
  static constexpr const char* kName = "pcl:icp";
  IcpRegistrationOptions icp;

  template <typename Visitor>
  void Visit(Visitor& v) {
    icp.Visit(v);
  }
  void Validate() const { core::CheckRules(*this, kName); }
  SolverBudget Budget() const { return icp.Budget(); }
};

SearchOutcome Align(const MatchProblem& problem, const core::Pose2& start,
                    const PclIcpOptions& options) {
  return AlignWithPclIcp(problem, start, options.icp, /*non_linear=*/false);
}

}  // namespace peers

SolverEntry PclIcpSolver() {
  return SolverEntryFor<peers::PeerScanMatcher<peers::PclIcpOptions>, peers::PclIcpOptions>(
      peers::PclIcpOptions::kName,
      "[" + peers::PclVersion() + "] pcl::IterativeClosestPoint, point-to-point, SVD step (local)");
}

}  // namespace omnilrf::solvers
