// Creating scan matchers by name (OpenCV's create-by-name, Cartographer's fail-on-unused-keys).
//
//   auto matcher = CreateScanMatcher("pso", "swarm_size=40,seed=7");
//   auto hybrid = CreateScanMatcher("pso+icp-line", "pso.max_iterations=30");
//
// Names: every base solver ("pso", "icp-point", "icp-line", "field-lm", "ceres", "correlative"),
// "nlopt:<ALGORITHM>" for any NLopt algorithm by its NLopt name (e.g. nlopt:GN_DIRECT_L), and
// hybrids "a+b[+c]" that run the stages in order, each from the previous stage's pose, with
// options prefixed by the stage's name. An unknown name, key or value throws
// core::InvalidOptions listing the known ones.
//
// Adding a solver: one file (options struct with Visit/Validate, a ScanMatcher subclass, a Make*
// function) plus one line in registry.cc; the conformance suite, `omnilrf solvers` and the basin
// then cover it.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "models/core/option_map.h"
#include "solvers/option_schema.h"
#include "solvers/scan_matcher.h"

namespace omnilrf::solvers {

struct SolverInfo {
  std::string name;
  std::string description;
  std::vector<OptionDoc> options;
};

// The names the registry lists: every base solver, the NLopt algorithms exercised by the tests,
// and the hybrids. These are what "every registered solver" means (conformance, basin).
std::vector<std::string> RegisteredSolverNames();
// Name, description and options (key, default, unit, why) of each registered name.
std::vector<SolverInfo> DescribeSolvers();
SolverInfo DescribeSolver(std::string_view name);

std::unique_ptr<ScanMatcher> CreateScanMatcher(std::string_view name,
                                               std::string_view options = "");
// Reads the solver's keys from `*options` and rejects the rest.
std::unique_ptr<ScanMatcher> CreateScanMatcher(std::string_view name, core::OptionMap* options);

}  // namespace omnilrf::solvers
