// pcl:icp-nl — PCL's pcl::IterativeClosestPointNonLinear on the scans as PointXYZ clouds at z = 0
// (pcl_common.h), PCL's defaults: 10 iterations, no correspondence gate.
#include "solvers/peers/pcl/pcl_common.h"
#include "solvers/registry.h"

namespace omnilrf::solvers {
namespace peers {

struct PclIcpNlOptions {
  static constexpr const char* kName = "pcl:icp-nl";
  IcpRegistrationOptions icp;

  template <typename Visitor>
  void Visit(Visitor& v) {
    icp.Visit(v);
  }
  void Validate() const { core::CheckRules(*this, kName); }
  SolverBudget Budget() const { return icp.Budget(); }
};

SearchOutcome Align(const MatchProblem& problem, const core::Pose2& start,
                    const PclIcpNlOptions& options) {
  return AlignWithPclIcp(problem, start, options.icp, /*non_linear=*/true);
}

}  // namespace peers

SolverEntry PclIcpNlSolver() {
  SolverEntry entry =
      SolverEntryFor<peers::PeerScanMatcher<peers::PclIcpNlOptions>, peers::PclIcpNlOptions>(
          peers::PclIcpNlOptions::kName,
          "[" + peers::PclVersion() +
              "] pcl::IterativeClosestPointNonLinear, point-to-point, Levenberg-Marquardt step "
              "(local)");
  entry.not_applicable = {
      {"RecoversAKnownOffsetInARoom",
       "with PCL's default 10 iterations its Levenberg-Marquardt step (TransformationEstimationLM, "
       "6-DoF warp on float points) covers only part of the 0.15 m / 3.4 deg offset and PCL stops "
       "at CONVERGENCE_CRITERIA_ITERATIONS"}};
  return entry;
}

}  // namespace omnilrf::solvers
