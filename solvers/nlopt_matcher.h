// Scan matching with any NLopt algorithm (Johnson, "The NLopt nonlinear-optimization package",
// 2.7), chosen by its NLopt name: nlopt:GN_DIRECT_L (Gablonsky & Kelley 2001), nlopt:GN_CRS2_LM
// (Kaelo & Ali 2006), nlopt:GN_ISRES (Runarsson & Yao 2005), nlopt:GN_MLSL_LDS (Kan & Timmer
// 1987, with a local method, default LN_BOBYQA), nlopt:LN_SBPLX, nlopt:LD_LBFGS, ...
// Minimises the shared objective (or a wider field, see options) over a box around the guess;
// gradient-based (LD_/GD_) algorithms get Objective::EvaluateWithGradient. NLopt's global random
// generator is seeded from `seed` before each run, so stochastic algorithms repeat. Every NLopt
// exception is caught and mapped to a TerminationReason; the best point seen is returned.
// Global algorithms are followed by a short local polish (see polish_evaluations).
// NLopt types stay in the .cc. Not thread-safe (NLopt's RNG is global).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "models/core/option_map.h"
#include "models/core/option_schema.h"
#include "solvers/scan_matcher.h"

namespace omnilrf::solvers {

struct NloptOptions {
  std::string algorithm = "GN_DIRECT_L";      // NLopt's name, without the NLOPT_ prefix
  std::string local_algorithm = "LN_BOBYQA";  // for MLSL / AUGLAG-style algorithms
  // 2000 evaluations ≈ 1 ms on 180 beams; DIRECT-L resolves a 2 m × 90° box to ~2 cm with it.
  std::int64_t max_evaluations = 2000;
  int local_max_evaluations = 200;  // per local search of MLSL
  // Global algorithms (GN_/GD_) stop coarse — DIRECT and ISRES at a few centimetres after 2000
  // evaluations — so NLopt's advice is followed: polish the best point with `local_algorithm`
  // for this many evaluations (taken from max_evaluations). 0: the bare algorithm.
  int polish_evaluations = 150;
  // The box around the guess (a MatchProblem's own window replaces it).
  SearchWindow window;
  double xtol_abs = 1e-5;  // per-parameter step (m / rad) below which NLopt stops
  int population = 0;      // NLopt's population (CRS, ISRES, MLSL); 0: NLopt's default
  std::uint64_t seed = 1;
  // Search field and points (default: the shared field, every point); a wide truncation smooths
  // the landscape for global methods.
  SearchField field;

  template <typename Visitor>
  void Visit(Visitor& v) {
    v("local_algorithm", local_algorithm, "", "NLopt local method for MLSL/AUGLAG");
    v("max_evaluations", max_evaluations, "evaluations", "NLopt maxeval", core::AtLeast(1));
    v("local_max_evaluations", local_max_evaluations, "evaluations", "per local search",
      core::AtLeast(1));
    v("polish_evaluations", polish_evaluations, "evaluations",
      "local polish after a global algorithm (0: none)", core::AtLeast(0));
    window.Visit(v);
    v("xtol_abs", xtol_abs, "m|rad", "NLopt xtol_abs per parameter", core::AtLeast(0.0));
    v("population", population, "points", "NLopt population (0: default)", core::AtLeast(0));
    v("seed", seed, "", "nlopt::srand seed");
    field.Visit(v);
  }
  void Validate() const;
  static NloptOptions Default() { return {}; }
};

class NloptScanMatcher : public ScanMatcher {
 public:
  explicit NloptScanMatcher(const NloptOptions& options = NloptOptions::Default());
  std::string name() const override { return "nlopt:" + options_.algorithm; }
  SolverBudget budget() const override { return {.max_evaluations = options_.max_evaluations}; }
  void set_seed(std::uint64_t seed) override { options_.seed = seed; }
  std::optional<SearchWindow> default_window() const override { return options_.window; }

 protected:
  SearchOutcome DoMatch(const MatchProblem& problem, const core::Pose2& start) override;

 private:
  NloptOptions options_;
};

// Every algorithm name NLopt knows (without the NLOPT_ prefix).
std::vector<std::string> NloptAlgorithmNames();

}  // namespace omnilrf::solvers
