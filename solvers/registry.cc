#include "solvers/registry.h"

#include <mutex>

#include "models/core/error.h"
#include "solvers/sequence.h"

namespace omnilrf::solvers {

// Each solver file defines its entry function; solvers.def lists them, and the generated
// peers.def the adapters of the peer libraries this build found (solvers/peers/CMakeLists.txt).
#define OMNILRF_SOLVER(entry_function) SolverEntry entry_function();
#include "solvers/peers.def"
#include "solvers/solvers.def"
#undef OMNILRF_SOLVER

namespace {

struct Table {
  std::mutex mutex;
  std::vector<SolverEntry> entries;
};

Table& Solvers() {
  static Table* table = [] {
    auto* t = new Table;
#define OMNILRF_SOLVER(entry_function) t->entries.push_back(entry_function());
    // Listing order: omnilrf's own solvers, then the peers.
    // clang-format off
#include "solvers/solvers.def"
#undef OMNILRF_SOLVER
#define OMNILRF_SOLVER(entry_function) \
  t->entries.push_back(entry_function());  \
  t->entries.back().peer = true;
#include "solvers/peers.def"
    // clang-format on
#undef OMNILRF_SOLVER
    return t;
  }();
  return *table;
}

// A copy of the table (registration may add entries while another thread reads).
std::vector<SolverEntry> Entries() {
  Table& table = Solvers();
  const std::lock_guard<std::mutex> lock(table.mutex);
  return table.entries;
}

bool IsFamily(const SolverEntry& entry) { return !entry.name.empty() && entry.name.back() == ':'; }

std::string KnownNames(const std::vector<SolverEntry>& entries) {
  std::string joined;
  for (const SolverEntry& entry : entries) {
    joined += (joined.empty() ? "" : ", ") + entry.name + (IsFamily(entry) ? "<VARIANT>" : "");
  }
  return joined + ", and hybrids a+b (e.g. pso+icp-line)";
}

// The entry serving base name `name` and the variant part ("" unless a family).
std::pair<SolverEntry, std::string> Find(const std::string& name) {
  const std::vector<SolverEntry> entries = Entries();
  for (const SolverEntry& entry : entries) {
    if (IsFamily(entry) ? name.rfind(entry.name, 0) == 0 : entry.name == name) {
      return {entry, IsFamily(entry) ? name.substr(entry.name.size()) : std::string()};
    }
  }
  throw core::InvalidOptions("unknown solver '" + name + "'; known: " + KnownNames(entries));
}

std::vector<std::string> SplitStages(std::string_view name) {
  std::vector<std::string> stages;
  size_t begin = 0;
  while (true) {
    const size_t plus = name.find('+', begin);
    stages.emplace_back(
        name.substr(begin, plus == std::string_view::npos ? name.size() - begin : plus - begin));
    if (plus == std::string_view::npos) break;
    begin = plus + 1;
  }
  return stages;
}

SolverRole RoleOf(size_t stage, size_t stages) {
  if (stages == 1) return SolverRole::kAlone;
  return stage == 0 ? SolverRole::kFirstStage : SolverRole::kLaterStage;
}

std::string Describe(const SolverEntry& entry, const std::string& variant) {
  std::string text = entry.description;
  const size_t at = text.find("{variant}");
  if (at != std::string::npos) text.replace(at, 9, variant);
  return text;
}

}  // namespace

void RegisterSolver(SolverEntry entry) {
  Table& table = Solvers();
  const std::lock_guard<std::mutex> lock(table.mutex);
  for (const SolverEntry& existing : table.entries) {
    if (existing.name == entry.name) {
      throw core::InvalidOptions("solver '" + entry.name + "' is registered twice");
    }
  }
  if (entry.name.empty() || entry.name.find('+') != std::string::npos || !entry.make ||
      !entry.docs) {
    throw core::InvalidOptions("solver entry '" + entry.name +
                               "' needs a name without '+', a make and a docs function");
  }
  table.entries.push_back(std::move(entry));
}

std::vector<std::string> RegisteredSolverNames() {
  std::vector<std::string> names, hybrids;
  for (const SolverEntry& entry : Entries()) {
    if (IsFamily(entry)) {
      for (const std::string& variant : entry.listed_variants)
        names.push_back(entry.name + variant);
    } else {
      names.push_back(entry.name);
    }
    hybrids.insert(hybrids.end(), entry.listed_hybrids.begin(), entry.listed_hybrids.end());
  }
  names.insert(names.end(), hybrids.begin(), hybrids.end());
  return names;
}

std::vector<std::string> PeerSolverNames() {
  std::vector<std::string> names;
  for (const SolverEntry& entry : Entries()) {
    if (entry.peer) names.push_back(entry.name);
  }
  return names;
}

SolverInfo DescribeSolver(std::string_view name) {
  const std::vector<std::string> stages = SplitStages(name);
  SolverInfo info;
  info.name = std::string(name);
  for (size_t k = 0; k < stages.size(); ++k) {
    const auto [entry, variant] = Find(stages[k]);
    const std::string prefix = stages.size() == 1 ? "" : stages[k] + ".";
    if (stages.size() == 1) {
      info.description = Describe(entry, variant);
      info.not_applicable = entry.not_applicable;
    } else {
      info.description += (k ? ", then " : "hybrid: ") + stages[k];
    }
    std::vector<core::OptionDoc> docs = entry.docs(variant, prefix, RoleOf(k, stages.size()));
    info.options.insert(info.options.end(), docs.begin(), docs.end());
  }
  return info;
}

std::vector<SolverInfo> DescribeSolvers() {
  std::vector<SolverInfo> infos;
  for (const std::string& name : RegisteredSolverNames()) infos.push_back(DescribeSolver(name));
  return infos;
}

std::unique_ptr<ScanMatcher> CreateScanMatcher(std::string_view name, core::OptionMap* options) {
  const std::vector<std::string> stages = SplitStages(name);
  std::vector<std::unique_ptr<ScanMatcher>> made;
  for (size_t k = 0; k < stages.size(); ++k) {
    if (stages[k].empty()) {
      throw core::InvalidOptions("solver name '" + std::string(name) + "' has an empty stage");
    }
    const auto [entry, variant] = Find(stages[k]);
    made.push_back(entry.make(variant, options, stages.size() == 1 ? "" : stages[k] + ".",
                              RoleOf(k, stages.size())));
  }
  std::unique_ptr<ScanMatcher> matcher =
      made.size() == 1 ? std::move(made.front())
                       : std::make_unique<SequenceScanMatcher>(std::move(made));
  options->RejectUnknown();
  return matcher;
}

std::unique_ptr<ScanMatcher> CreateScanMatcher(std::string_view name, std::string_view options) {
  core::OptionMap map = core::OptionMap::Parse(options, "solver '" + std::string(name) + "'");
  return CreateScanMatcher(name, &map);
}

}  // namespace omnilrf::solvers
