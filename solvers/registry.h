// Creating scan matchers by name (OpenCV's create-by-name, Cartographer's fail-on-unused-keys).
//
//   auto matcher = CreateScanMatcher("pso", "swarm_size=40,seed=7");
//   auto hybrid = CreateScanMatcher("pso+icp-line", "pso.max_iterations=30");
//
// Names: every base solver ("pso", "icp-point", "icp-line", "field-lm", "ceres", "correlative"),
// a family's variants "nlopt:<ALGORITHM>" (any NLopt algorithm by its NLopt name, e.g.
// nlopt:GN_DIRECT_L), and hybrids "a+b[+c]" that run the stages in order, each from the previous
// stage's pose, with options prefixed by the stage's name. An unknown name, key or value throws
// core::InvalidOptions listing the known ones.
//
// Adding a solver: one file — an options struct with Visit (keys, units, rules), a ScanMatcher
// subclass, and `SolverEntry MySolver() { return SolverEntryFor<MyMatcher, MyOptions>(...); }` —
// plus one line `OMNILRF_SOLVER(MySolver)` in solvers/solvers.def. `omnilrf solvers`, the
// conformance suite and the basin then cover it. Code outside the library (a test, a plugin
// linked into a program) registers the same entry with OMNILRF_REGISTER_SOLVER(MySolver) in its
// own file instead.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "models/core/option_map.h"
#include "models/core/option_schema.h"
#include "solvers/scan_matcher.h"

namespace omnilrf::solvers {

// Where a base solver runs: alone, as the first stage of a hybrid (a global method then uses its
// global-stage preset), or as a later stage (a local method then refines on the fine field only).
enum class SolverRole { kAlone, kFirstStage, kLaterStage };

// A property of the conformance suite (tests/conformance, by its test name, e.g.
// "RecoversAKnownOffsetInARoom") that does not hold for a solver, and why. The suite reports it
// as skipped with the reason; `omnilrf solvers NAME` lists it.
struct NotApplicable {
  std::string property;
  std::string reason;
};

// One registry line: how to make and document a solver (or a family of them).
struct SolverEntry {
  // "pso"; a family's name ends with ':' ("nlopt:") and takes any variant after it.
  std::string name;
  // One line; a family's may contain "{variant}", replaced by the variant.
  std::string description;
  // A family: the variants listed (and so tested by the conformance suite and the basin).
  std::vector<std::string> listed_variants;
  // Hybrids headed by this solver that the registry lists (e.g. "pso+icp-line").
  std::vector<std::string> listed_hybrids;
  // Conformance properties that do not apply (a peer library's behaviour, stated, not hidden).
  std::vector<NotApplicable> not_applicable;
  // An adapter to another library's matcher (solvers/peers), set by the registry.
  bool peer = false;
  std::function<std::unique_ptr<ScanMatcher>(std::string_view variant, core::OptionMap* options,
                                             const std::string& prefix, SolverRole role)>
      make;
  std::function<std::vector<core::OptionDoc>(std::string_view variant, const std::string& prefix,
                                             SolverRole role)>
      docs;
};

// The entry of a solver whose matcher is constructed from its options struct; `preset` gives the
// defaults for each role (e.g. PsoOptions::Global() as a hybrid's first stage).
template <typename Matcher, typename Options>
SolverEntry SolverEntryFor(
    std::string name, std::string description,
    std::function<Options(SolverRole)> preset = [](SolverRole) { return Options{}; }) {
  SolverEntry entry;
  entry.name = std::move(name);
  entry.description = std::move(description);
  entry.make = [preset](std::string_view, core::OptionMap* options, const std::string& prefix,
                        SolverRole role) -> std::unique_ptr<ScanMatcher> {
    return std::make_unique<Matcher>(core::ReadOptions(options, preset(role), prefix));
  };
  entry.docs = [preset](std::string_view, const std::string& prefix, SolverRole role) {
    return core::DocumentOptions(preset(role), prefix);
  };
  return entry;
}

// Adds an entry at run time (or from a static SolverRegistration). Throws InvalidOptions when
// the name is taken.
void RegisterSolver(SolverEntry entry);
struct SolverRegistration {
  explicit SolverRegistration(SolverEntry (*make_entry)()) { RegisterSolver(make_entry()); }
};
#define OMNILRF_REGISTER_SOLVER(entry_function)       \
  static const ::omnilrf::solvers::SolverRegistration \
      omnilrf_solver_registration_##entry_function(&entry_function)

struct SolverInfo {
  std::string name;
  std::string description;
  std::vector<core::OptionDoc> options;
  std::vector<NotApplicable> not_applicable;  // of a single solver (hybrids: none)
};

// The names the registry lists: every base solver, the listed variants of each family, and the
// listed hybrids. These are what "every registered solver" means (conformance, basin).
std::vector<std::string> RegisteredSolverNames();
// The registered names of the peer adapters (solvers/peers: PCL, MRPT, Open3D) this build has.
std::vector<std::string> PeerSolverNames();
// Name, description and options (key, default, unit, rule, why) of each registered name.
std::vector<SolverInfo> DescribeSolvers();
SolverInfo DescribeSolver(std::string_view name);

std::unique_ptr<ScanMatcher> CreateScanMatcher(std::string_view name,
                                               std::string_view options = "");
// Reads the solver's keys from `*options` and rejects the rest.
std::unique_ptr<ScanMatcher> CreateScanMatcher(std::string_view name, core::OptionMap* options);

}  // namespace omnilrf::solvers
