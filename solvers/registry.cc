#include "solvers/registry.h"

#include <functional>

#include "models/core/error.h"
#include "solvers/ceres_matcher.h"
#include "solvers/correlative.h"
#include "solvers/field_lm.h"
#include "solvers/icp_line.h"
#include "solvers/icp_point.h"
#include "solvers/nlopt_matcher.h"
#include "solvers/pso.h"
#include "solvers/sequence.h"

namespace omnilrf::solvers {
namespace {

// Where a base solver runs: alone, as the first stage of a hybrid (a global method then uses its
// global-stage preset), or as a later stage (a local method then refines on the fine field only).
enum class Role { kAlone, kFirstStage, kLaterStage };

struct Entry {
  std::string name;
  std::string description;
  std::function<std::unique_ptr<ScanMatcher>(core::OptionMap*, const std::string& prefix, Role)>
      make;
  std::function<std::vector<OptionDoc>(const std::string& prefix, Role)> docs;
};

PsoOptions PsoPreset(Role role) {
  return role == Role::kFirstStage ? PsoOptions::Global() : PsoOptions::Thesis();
}
FieldLmOptions FieldLmPreset(Role role) {
  return role == Role::kLaterStage ? FieldLmOptions::FineOnly() : FieldLmOptions::Default();
}
CeresOptions CeresPreset(Role role) {
  return role == Role::kLaterStage ? CeresOptions::Refinement() : CeresOptions::Default();
}

const std::vector<Entry>& BaseSolvers() {
  static const std::vector<Entry> entries = {
      {"pso", "particle swarm, thesis Eq. 3.1-3.4 (global, stochastic)",
       [](core::OptionMap* o, const std::string& p, Role r) {
         return MakePsoMatcher(o, p, PsoPreset(r));
       },
       [](const std::string& p, Role r) { return DocumentOptions(PsoPreset(r), p); }},
      {"icp-point", "point-to-point ICP, Besl-McKay with kd-tree and trimming (local)",
       [](core::OptionMap* o, const std::string& p, Role) { return MakeIcpPointMatcher(o, p); },
       [](const std::string& p, Role) { return DocumentOptions(IcpPointOptions::Default(), p); }},
      {"icp-line", "point-to-line ICP, Censi's PLICP closed-form step (local)",
       [](core::OptionMap* o, const std::string& p, Role) { return MakeIcpLineMatcher(o, p); },
       [](const std::string& p, Role) { return DocumentOptions(IcpLineOptions::Default(), p); }},
      {"field-lm", "Levenberg-Marquardt on the distance field, coarse to fine (local)",
       [](core::OptionMap* o, const std::string& p, Role r) {
         return MakeFieldLmMatcher(o, p, FieldLmPreset(r));
       },
       [](const std::string& p, Role r) { return DocumentOptions(FieldLmPreset(r), p); }},
      {"ceres", "Ceres least squares on the distance field, robust loss (local)",
       [](core::OptionMap* o, const std::string& p, Role r) {
         return MakeCeresMatcher(o, p, CeresPreset(r));
       },
       [](const std::string& p, Role r) { return DocumentOptions(CeresPreset(r), p); }},
      {"correlative", "exhaustive lattice on a coarse field + field refinement (global)",
       [](core::OptionMap* o, const std::string& p, Role) { return MakeCorrelativeMatcher(o, p); },
       [](const std::string& p, Role) {
         return DocumentOptions(CorrelativeOptions::Default(), p);
       }},
  };
  return entries;
}

constexpr std::string_view kNloptPrefix = "nlopt:";

// The listed names (base solvers, exercised NLopt algorithms, hybrids).
const std::vector<std::string>& ListedNames() {
  static const std::vector<std::string> names = {
      "pso",
      "icp-point",
      "icp-line",
      "field-lm",
      "ceres",
      "correlative",
      "nlopt:GN_DIRECT_L",
      "nlopt:GN_CRS2_LM",
      "nlopt:GN_ISRES",
      "nlopt:GN_MLSL_LDS",
      "pso+icp-line",
      "pso+ceres",
      "pso+field-lm",
  };
  return names;
}

std::string KnownNames() {
  std::string joined;
  for (const Entry& entry : BaseSolvers()) joined += entry.name + ", ";
  return joined + "nlopt:<ALGORITHM>, and hybrids a+b (e.g. pso+icp-line)";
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

std::unique_ptr<ScanMatcher> MakeBase(const std::string& name, core::OptionMap* options,
                                      const std::string& prefix, Role role) {
  if (name.rfind(kNloptPrefix, 0) == 0) {
    return MakeNloptMatcher(name.substr(kNloptPrefix.size()), options, prefix);
  }
  for (const Entry& entry : BaseSolvers()) {
    if (entry.name == name) return entry.make(options, prefix, role);
  }
  throw core::InvalidOptions("unknown solver '" + name + "'; known: " + KnownNames());
}

std::vector<OptionDoc> BaseDocs(const std::string& name, const std::string& prefix, Role role) {
  if (name.rfind(kNloptPrefix, 0) == 0) {
    NloptOptions defaults;
    defaults.algorithm = name.substr(kNloptPrefix.size());
    return DocumentOptions(defaults, prefix);
  }
  for (const Entry& entry : BaseSolvers()) {
    if (entry.name == name) return entry.docs(prefix, role);
  }
  throw core::InvalidOptions("unknown solver '" + name + "'; known: " + KnownNames());
}

std::string BaseDescription(const std::string& name) {
  if (name.rfind(kNloptPrefix, 0) == 0) {
    return "NLopt " + name.substr(kNloptPrefix.size()) + " on the distance field";
  }
  for (const Entry& entry : BaseSolvers()) {
    if (entry.name == name) return entry.description;
  }
  return "?";
}

}  // namespace

std::vector<std::string> RegisteredSolverNames() { return ListedNames(); }

SolverInfo DescribeSolver(std::string_view name) {
  const std::vector<std::string> stages = SplitStages(name);
  SolverInfo info;
  info.name = std::string(name);
  if (stages.size() == 1) {
    info.description = BaseDescription(stages[0]);
    info.options = BaseDocs(stages[0], "", Role::kAlone);
    return info;
  }
  for (size_t k = 0; k < stages.size(); ++k) {
    info.description += (k ? ", then " : "hybrid: ") + stages[k];
    std::vector<OptionDoc> docs =
        BaseDocs(stages[k], stages[k] + ".", k == 0 ? Role::kFirstStage : Role::kLaterStage);
    info.options.insert(info.options.end(), docs.begin(), docs.end());
  }
  return info;
}

std::vector<SolverInfo> DescribeSolvers() {
  std::vector<SolverInfo> infos;
  for (const std::string& name : ListedNames()) infos.push_back(DescribeSolver(name));
  return infos;
}

std::unique_ptr<ScanMatcher> CreateScanMatcher(std::string_view name, core::OptionMap* options) {
  const std::vector<std::string> stages = SplitStages(name);
  std::unique_ptr<ScanMatcher> matcher;
  if (stages.size() == 1) {
    matcher = MakeBase(stages[0], options, "", Role::kAlone);
  } else {
    std::vector<std::unique_ptr<ScanMatcher>> made;
    for (size_t k = 0; k < stages.size(); ++k) {
      if (stages[k].empty()) {
        throw core::InvalidOptions("solver name '" + std::string(name) + "' has an empty stage");
      }
      made.push_back(MakeBase(stages[k], options, stages[k] + ".",
                              k == 0 ? Role::kFirstStage : Role::kLaterStage));
    }
    matcher = std::make_unique<SequenceScanMatcher>(std::move(made));
  }
  options->RejectUnknown();
  return matcher;
}

std::unique_ptr<ScanMatcher> CreateScanMatcher(std::string_view name, std::string_view options) {
  core::OptionMap map = core::OptionMap::Parse(options, "solver '" + std::string(name) + "'");
  return CreateScanMatcher(name, &map);
}

}  // namespace omnilrf::solvers
