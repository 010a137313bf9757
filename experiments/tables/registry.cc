#include "experiments/tables/experiment.h"
#include "experiments/tables/registry_entries.h"

namespace omnilrf::experiments::tables {

const std::vector<Experiment>& Registry() {
  // One entry per line of experiments.def, in its (report) order.
  static const std::vector<Experiment> registry = {
#define OMNILRF_EXPERIMENT(factory) factory(),
#include "experiments/tables/experiments.def"
#undef OMNILRF_EXPERIMENT
  };
  return registry;
}

}  // namespace omnilrf::experiments::tables
