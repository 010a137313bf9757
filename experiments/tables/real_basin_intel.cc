// real-basin-intel: the convergence basin of the scan matchers on the intel log (stride 3);
// the protocol and the table: real_basin.h.
#include "experiments/tables/real_basin.h"
#include "experiments/tables/registry_entries.h"

namespace omnilrf::experiments::tables {

Experiment RealBasinIntel() {
  static const real_basin::BasinLog log{.id = "real-basin-intel",
                                        .file = "carmen/intel-corrected.log.gz",
                                        .name = "intel (Intel Research Lab, Seattle)",
                                        .stride = 3,
                                        .full_pairs = 303};
  return {log.id, "Convergence basin of the scan matchers on the intel log (stride 3)",
          [](const RunContext& context) { return real_basin::RunBasinExperiment(log, context); },
          /*cost_seconds=*/35};
}

}  // namespace omnilrf::experiments::tables
