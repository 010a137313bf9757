// The factory of every experiment, declared from experiments.def (the one list of experiments);
// each experiment file includes this and defines its own factory.
#pragma once

#include "experiments/tables/experiment.h"

namespace omnilrf::experiments::tables {

#define OMNILRF_EXPERIMENT(factory) Experiment factory();
#include "experiments/tables/experiments.def"
#undef OMNILRF_EXPERIMENT

}  // namespace omnilrf::experiments::tables
