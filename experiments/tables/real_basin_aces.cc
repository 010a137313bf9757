// real-basin-aces: the convergence basin of the scan matchers on the aces log (stride 2);
// the protocol and the table: real_basin.h.
#include "experiments/tables/real_basin.h"
#include "experiments/tables/registry_entries.h"

namespace omnilrf::experiments::tables {

Experiment RealBasinAces() {
  static const real_basin::BasinLog log{.id = "real-basin-aces",
                                        .file = "carmen/aces-corrected.log.gz",
                                        .name = "aces (ACES building, Austin)",
                                        .stride = 2,
                                        .full_pairs = 220};
  return {log.id, "Convergence basin of the scan matchers on the aces log (stride 2)",
          [](const RunContext& context) { return real_basin::RunBasinExperiment(log, context); },
          /*cost_seconds=*/35};
}

}  // namespace omnilrf::experiments::tables
