// mrpt:icp-classic — MRPT's CICP with ICP_algorithm = icpClassic (cicp.h), MRPT's defaults.
#include "solvers/peers/mrpt/cicp.h"
#include "solvers/peers/peer_common.h"
#include "solvers/registry.h"

namespace omnilrf::solvers {
namespace peers {

struct MrptIcpClassicOptions {
  static constexpr const char* kName = "mrpt:icp-classic";
  CicpOptions cicp;

  template <typename Visitor>
  void Visit(Visitor& v) {
    cicp.VisitCommon(v);
  }
  void Validate() const { core::CheckRules(*this, kName); }
  SolverBudget Budget() const { return cicp.Budget(); }
};

SearchOutcome Align(const MatchProblem& problem, const core::Pose2& start,
                    const MrptIcpClassicOptions& options) {
  return AlignWithCicp(problem, start, options.cicp, CicpAlgorithm::kClassic);
}

}  // namespace peers

SolverEntry MrptIcpClassicSolver() {
  return SolverEntryFor<peers::PeerScanMatcher<peers::MrptIcpClassicOptions>,
                        peers::MrptIcpClassicOptions>(
      peers::MrptIcpClassicOptions::kName,
      "[" + peers::MrptVersion() + "] mrpt::slam::CICP icpClassic, point-to-point (local)");
}

}  // namespace omnilrf::solvers
