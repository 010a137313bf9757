// Shared fixture of Tables 5.7 / 5.8 (thesis §5.4): the position error (Eq. 5.5, 5.6) of the
// encoder and of incremental scan matching with every solver family on the circle and square
// paths in the Ming-Da 4F corridor, against the simulator's truth (the thesis used a stationary
// URG-04LX).
#pragma once

#include <string>

#include "experiments/io/result_table.h"
#include "experiments/tables/experiment.h"
#include "models/world/scenario.h"

namespace omnilrf::experiments::tables::localization_paths {

// The error table of every method on one path, beside the thesis' `thesis` table.
io::ResultTable PathTable(const std::string& id, world::ScenarioPathKind path,
                          const RunContext& context, io::Table thesis);

// The thesis' table: Encoder / ICP / PSO columns, Mean / SD rows.
io::Table ThesisTable(double encoder_mean, double encoder_sd, double icp_mean, double icp_sd,
                      double pso_mean, double pso_sd);

}  // namespace omnilrf::experiments::tables::localization_paths
