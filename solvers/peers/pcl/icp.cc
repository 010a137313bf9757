// pcl:icp — PCL's pcl::IterativeClosestPoint on the scans as PointXYZ clouds at z = 0
// (pcl_common.h), PCL's defaults: 10 iterations, no correspondence gate.
#include "solvers/peers/pcl/pcl_common.h"
#include "solvers/registry.h"

namespace omnilrf::solvers {

SolverEntry PclIcpSolver() {
  using Options = peers::PclIcpFamilyOptions</*kNonLinear=*/false>;
  return SolverEntryFor<peers::PeerScanMatcher<Options>, Options>(
      Options::kName,
      "[" + peers::PclVersion() + "] pcl::IterativeClosestPoint, point-to-point, SVD step (local)");
}

}  // namespace omnilrf::solvers
