#include "solvers/peers/mrpt/cicp.h"

#include <dlfcn.h>

#include <algorithm>

#include "solvers/peers/peer_common.h"

namespace omnilrf::solvers::peers {
namespace {

// The module's entry point, loaded once (OMNILRF_MRPT_MODULE: the build tree's module, then the
// installed one); null with `*error` set when neither loads.
CicpRunFunction LoadCicp(std::string* error) {
  static std::string load_error;
  static const CicpRunFunction run = [] {
    for (const char* path : {OMNILRF_MRPT_MODULE, OMNILRF_MRPT_MODULE_INSTALLED}) {
      void* module = dlopen(path, RTLD_NOW | RTLD_LOCAL);
      if (module == nullptr) {
        load_error += std::string(load_error.empty() ? "" : "; ") + dlerror();
        continue;
      }
      if (void* symbol = dlsym(module, kCicpRunSymbol)) {
        return reinterpret_cast<CicpRunFunction>(symbol);
      }
      load_error += std::string("; ") + path + " has no " + kCicpRunSymbol;
    }
    return CicpRunFunction{nullptr};
  }();
  *error = load_error;
  return run;
}

}  // namespace

std::string MrptVersion() { return std::string("MRPT ") + OMNILRF_MRPT_VERSION; }

SearchOutcome AlignWithCicp(const MatchProblem& problem, const core::Pose2& start,
                            const CicpOptions& options, CicpAlgorithm algorithm) {
  SearchOutcome outcome;
  outcome.pose = start;
  std::string error;
  const CicpRunFunction run_cicp = LoadCicp(&error);
  if (run_cicp == nullptr) {
    CountPasses(problem, 1);
    outcome.termination = TerminationReason::kSolverFailure;
    outcome.message = "MRPT module not loaded: " + error;
    return outcome;
  }
  CicpRun run;
  run_cicp(problem.reference(), problem.source(), start, options, algorithm, &run);
  outcome.pose = run.pose;
  outcome.iterations = run.iterations;
  // A run that ends in its first pass reports 0 iterations, so at least one pass is counted.
  CountPasses(problem, std::max(1, run.iterations));
  if (run.failed) {
    outcome.termination = TerminationReason::kSolverFailure;
    outcome.message = "MRPT CICP: " + run.error;
    return outcome;
  }
  // MRPT stops early when its gate has shrunk below smallestThresholdDist or the step is below
  // minAbsStep (converged), else at maxIterations; goodness 0 means no pair was found.
  if (run.goodness <= 0.0) {
    outcome.termination = TerminationReason::kNoCorrespondences;
  } else if (run.iterations < options.max_iterations) {
    outcome.converged = true;
    outcome.termination = TerminationReason::kConverged;
  } else {
    outcome.termination = TerminationReason::kMaxIterations;
  }
  outcome.message = "MRPT CICP: " + std::to_string(run.iterations) + " iterations, goodness " +
                    std::to_string(run.goodness);
  return outcome;
}

}  // namespace omnilrf::solvers::peers
