// `omnilrf solvers`: every registered scan matcher, a one-line description, and its options
// with default and unit (the same text the registry validates against).
#include <cstdio>

#include "experiments/cli/command.h"
#include "models/core/option_schema.h"
#include "solvers/registry.h"

namespace omnilrf::experiments::cli {

void AddSolversCommand(CLI::App& app) {
  auto name = std::make_shared<std::string>();
  CLI::App* command = app.add_subcommand(
      "solvers", "List the scan matchers (registry names), their options, defaults and units");
  command->add_option("name", *name,
                      "show only this solver (any registry name, e.g. "
                      "nlopt:LN_SBPLX or pso+ceres)");
  command->callback([name] {
    std::vector<solvers::SolverInfo> infos;
    if (name->empty()) {
      infos = solvers::DescribeSolvers();
    } else {
      solvers::CreateScanMatcher(*name);  // throws, listing the known names, when unknown
      infos.push_back(solvers::DescribeSolver(*name));
    }
    for (const solvers::SolverInfo& info : infos) {
      std::printf("%s — %s\n", info.name.c_str(), info.description.c_str());
      std::fputs(core::FormatOptionDocs(info.options, "    ").c_str(), stdout);
      for (const solvers::NotApplicable& na : info.not_applicable) {
        std::printf("    conformance: %s does not apply: %s\n", na.property.c_str(),
                    na.reason.c_str());
      }
    }
    if (name->empty()) {
      std::printf(
          "\nAlso: nlopt:<ALGORITHM> for any NLopt algorithm name, and hybrids a+b[+c] "
          "whose options are prefixed by the stage name (e.g. pso.swarm_size=20).\n"
          "Options are given as key=value,key=value; each line reads key=default unit (rule): "
          "what it does.\n");
    }
  });
}

}  // namespace omnilrf::experiments::cli
