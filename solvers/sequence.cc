#include "solvers/sequence.h"

#include "models/core/error.h"
#include "models/core/rng.h"

namespace omnilrf::solvers {

SequenceScanMatcher::SequenceScanMatcher(std::vector<std::unique_ptr<ScanMatcher>> stages)
    : stages_(std::move(stages)) {
  if (stages_.empty()) throw core::InvalidOptions("SequenceScanMatcher: no stages");
}

std::string SequenceScanMatcher::name() const {
  std::string name;
  for (const auto& stage : stages_) name += (name.empty() ? "" : "+") + stage->name();
  return name;
}

SolverBudget SequenceScanMatcher::budget() const {
  SolverBudget total;
  bool iterations_bounded = true, evaluations_bounded = true;
  for (const auto& stage : stages_) {
    const SolverBudget b = stage->budget();
    iterations_bounded &= b.max_iterations > 0;
    evaluations_bounded &= b.max_evaluations > 0;
    total.max_iterations += b.max_iterations;
    total.max_evaluations += b.max_evaluations;
  }
  if (!iterations_bounded) total.max_iterations = 0;
  if (!evaluations_bounded) total.max_evaluations = 0;
  return total;
}

void SequenceScanMatcher::set_seed(std::uint64_t seed) {
  for (size_t k = 0; k < stages_.size(); ++k)
    stages_[k]->set_seed(core::DeriveSeed(seed, "stage", k));
}

std::optional<SearchWindow> SequenceScanMatcher::default_window() const {
  for (const auto& stage : stages_) {
    if (std::optional<SearchWindow> window = stage->default_window()) return window;
  }
  return std::nullopt;
}

SearchOutcome SequenceScanMatcher::DoMatch(const MatchProblem& problem, const core::Pose2& start) {
  SearchOutcome total;
  total.pose = start;
  for (const auto& stage : stages_) {
    SearchOutcome outcome = stage->Search(problem, total.pose);
    total.pose = outcome.pose;
    total.iterations += outcome.iterations;
    total.converged = outcome.converged;
    total.termination = outcome.termination;
    total.message += (total.message.empty() ? "" : "; ") + stage->name() + ": " +
                     ToString(outcome.termination) +
                     (outcome.message.empty() ? "" : " (" + outcome.message + ")");
  }
  return total;
}

}  // namespace omnilrf::solvers
