// mrpt:icp-lm — MRPT's CICP with ICP_algorithm = icpLevenbergMarquardt (cicp.h), MRPT's defaults.
#include "solvers/peers/mrpt/cicp.h"
#include "solvers/peers/peer_common.h"
#include "solvers/registry.h"

namespace omnilrf::solvers {
namespace peers {

struct MrptIcpLmOptions {
  static constexpr const char* kName = "mrpt:icp-lm";
  CicpOptions cicp;

  template <typename Visitor>
  void Visit(Visitor& v) {
    cicp.VisitCommon(v);
    cicp.VisitLevenbergMarquardt(v);
  }
  void Validate() const { core::CheckRules(*this, kName); }
  SolverBudget Budget() const { return cicp.Budget(); }
};

SearchOutcome Align(const MatchProblem& problem, const core::Pose2& start,
                    const MrptIcpLmOptions& options) {
  return AlignWithCicp(problem, start, options.cicp, CicpAlgorithm::kLevenbergMarquardt);
}

}  // namespace peers

SolverEntry MrptIcpLmSolver() {
  return SolverEntryFor<peers::PeerScanMatcher<peers::MrptIcpLmOptions>, peers::MrptIcpLmOptions>(
      peers::MrptIcpLmOptions::kName,
      "[" + peers::MrptVersion() +
          "] mrpt::slam::CICP icpLevenbergMarquardt, point-to-point (local)");
}

}  // namespace omnilrf::solvers
