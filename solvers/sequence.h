// A hybrid scan matcher: stages run in order, each starting from the previous stage's pose, on
// one MatchProblem (so fields are built once and every evaluation is counted once). "pso+icp-line"
// is the thesis' PSO as a global step refined by PLICP; "pso+ceres" and "pso+field-lm" refine on
// the distance field instead. The result's iterations sum the stages; termination, converged
// and the final pose are the last stage's.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "solvers/scan_matcher.h"

namespace omnilrf::solvers {

class SequenceScanMatcher : public ScanMatcher {
 public:
  explicit SequenceScanMatcher(std::vector<std::unique_ptr<ScanMatcher>> stages);
  std::string name() const override;
  SolverBudget budget() const override;
  void set_seed(std::uint64_t seed) override;
  // The first stage's window that has one (the global stage of a hybrid).
  std::optional<SearchWindow> default_window() const override;

 protected:
  SearchOutcome DoMatch(const MatchProblem& problem, const core::Pose2& start) override;

 private:
  std::vector<std::unique_ptr<ScanMatcher>> stages_;
};

}  // namespace omnilrf::solvers
