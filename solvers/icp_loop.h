// The iteration both ICP variants share (Besl & McKay 1992; Censi 2008), with the trimming of
// Chetverikov et al. 2002: per iteration, pair the source points moved by the current pose with
// the reference (one correspondence pass, counted as one pose evaluation of the problem), keep
// the `trim_fraction` best pairs, solve the step in closed form, stop when the step is below
// both tolerances. A residual kind supplies the pairing and the step:
//
//   struct Kind {
//     using Pair = ...;                      // with a `double squared_error`
//     void Collect(const core::Pose2& pose, std::vector<Pair>* pairs);
//     bool Solve(std::span<const Pair> kept, const core::Pose2& pose, core::Pose2* next);
//     const char* PairsName();               // "pairs", for the no-correspondences message
//   };
#pragma once

#include <algorithm>
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "models/core/option_schema.h"
#include "solvers/scan_matcher.h"

namespace omnilrf::solvers {

// The options both ICP variants share (keys, units and rules declared once).
struct IcpLoopOptions {
  int max_iterations = 50;
  // Pairs farther apart than this are not correspondences: wide enough for the 0.3–0.5 m
  // initial errors a local method can hope to fix, narrow enough to reject most wrong pairs.
  double max_correspondence_distance_meters = 1.0;
  // Fraction of the pairs kept (best first): drops unmatched structure and dynamic objects
  // without starving the fit.
  double trim_fraction = 0.9;
  int min_correspondences = 6;  // below this the fit is not trusted
  // Stop when one iteration moves less than both tolerances.
  double translation_tolerance_meters = 1e-4;
  double rotation_tolerance_radians = 1e-4;

  template <typename Visitor>
  void Visit(Visitor& v, int least_correspondences) {
    v("max_iterations", max_iterations, "iterations", "iteration budget (one pairing pass each)",
      core::AtLeast(1));
    v({"max_correspondence_distance_m", "max_correspondence_distance"},
      max_correspondence_distance_meters, "m", "gate on point pairs", core::GreaterThan(0.0));
    v("trim_fraction", trim_fraction, "", "fraction of the best pairs kept",
      core::InHalfOpenRange(0.0, 1.0));
    v("min_correspondences", min_correspondences, "pairs", "fewer pairs end the search",
      core::AtLeast(least_correspondences));
    v({"translation_tolerance_m", "translation_tolerance"}, translation_tolerance_meters, "m",
      "convergence: step below", core::AtLeast(0.0));
    v({"rotation_tolerance_rad", "rotation_tolerance"}, rotation_tolerance_radians, "rad",
      "convergence: step below", core::AtLeast(0.0));
  }
  // Budget: one pairing pass, counted as one evaluation, per iteration.
  SolverBudget Budget() const {
    return {.max_iterations = max_iterations, .max_evaluations = max_iterations};
  }
};

template <typename Kind>
SearchOutcome RunIcpLoop(const MatchProblem& problem, const core::Pose2& start,
                         const IcpLoopOptions& options, Kind& kind) {
  std::vector<typename Kind::Pair> pairs;
  pairs.reserve(problem.source().size());
  SearchOutcome outcome;
  outcome.pose = start;
  outcome.termination = TerminationReason::kMaxIterations;
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    outcome.iterations = iteration + 1;
    pairs.clear();
    problem.CountCorrespondencePass();
    kind.Collect(outcome.pose, &pairs);
    const size_t keep =
        static_cast<size_t>(std::ceil(options.trim_fraction * static_cast<double>(pairs.size())));
    if (keep < static_cast<size_t>(options.min_correspondences)) {
      outcome.termination = TerminationReason::kNoCorrespondences;
      outcome.message = std::to_string(pairs.size()) + " " + kind.PairsName() + " within the gate";
      return outcome;
    }
    std::nth_element(
        pairs.begin(), pairs.begin() + (keep - 1), pairs.end(),
        [](const auto& a, const auto& b) { return a.squared_error < b.squared_error; });
    core::Pose2 next;
    if (!kind.Solve(std::span<const typename Kind::Pair>(pairs.data(), keep), outcome.pose,
                    &next)) {
      outcome.termination = TerminationReason::kNumericalFailure;
      outcome.message = std::string("singular ") + kind.PairsName() + " system";
      return outcome;
    }
    const bool small_step =
        next.TranslationDistance(outcome.pose) < options.translation_tolerance_meters &&
        next.RotationDistance(outcome.pose) < options.rotation_tolerance_radians;
    outcome.pose = next;
    if (small_step) {
      outcome.converged = true;
      outcome.termination = TerminationReason::kConverged;
      break;
    }
  }
  return outcome;
}

}  // namespace omnilrf::solvers
