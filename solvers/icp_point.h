// Point-to-point ICP scan matcher (Besl & McKay 1992, "A method for registration of 3-D shapes";
// closed-form 2D step of Arun, Huang & Blostein 1987), with trimming (Chetverikov et al. 2002,
// "The trimmed iterative closest point algorithm"): each iteration pairs every transformed source
// point with its nearest reference point (kd-tree, KdTree2) within a gate, keeps the
// `trim_fraction` closest pairs and solves the rigid motion in closed form.
// Local method: it converges to the nearest minimum of the point-pair cost, which differs from
// the shared Objective (the returned cost is still the shared one). Deterministic.
#pragma once

#include <memory>
#include <string>

#include "models/core/option_map.h"
#include "solvers/icp_loop.h"
#include "solvers/scan_matcher.h"

namespace omnilrf::solvers {

struct IcpPointOptions {
  // 50 iterations (ICP from 0.3 m / 10° needs 10–30); trim 0.9, Chetverikov's trimmed ICP.
  IcpLoopOptions loop;

  template <typename Visitor>
  void Visit(Visitor& v) {
    loop.Visit(v, 2);
  }
  void Validate() const;
  static IcpPointOptions Default() { return {}; }
};

class IcpPointScanMatcher : public ScanMatcher {
 public:
  explicit IcpPointScanMatcher(const IcpPointOptions& options = IcpPointOptions::Default());
  std::string name() const override { return "icp-point"; }
  SolverBudget budget() const override { return options_.loop.Budget(); }

 protected:
  SearchOutcome DoMatch(const MatchProblem& problem, const core::Pose2& start) override;

 private:
  IcpPointOptions options_;
};

}  // namespace omnilrf::solvers
