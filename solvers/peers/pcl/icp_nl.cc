// pcl:icp-nl — PCL's pcl::IterativeClosestPointNonLinear on the scans as PointXYZ clouds at
// z = 0 (pcl_common.h), PCL's defaults: 10 iterations, no correspondence gate.
#include "solvers/peers/pcl/pcl_common.h"
#include "solvers/registry.h"

namespace omnilrf::solvers {

SolverEntry PclIcpNlSolver() {
  using Options = peers::PclIcpFamilyOptions</*kNonLinear=*/true>;
  SolverEntry entry = SolverEntryFor<peers::PeerScanMatcher<Options>, Options>(
      Options::kName, "[" + peers::PclVersion() +
                          "] pcl::IterativeClosestPointNonLinear, point-to-point, "
                          "Levenberg-Marquardt step (local)");
  entry.not_applicable = {
      {"RecoversAKnownOffsetInARoom",
       "with PCL's default 10 iterations its Levenberg-Marquardt step (TransformationEstimationLM, "
       "6-DoF warp on float points) covers only part of the 0.15 m / 3.4 deg offset and PCL stops "
       "at CONVERGENCE_CRITERIA_ITERATIONS"}};
  return entry;
}

}  // namespace omnilrf::solvers
