// Shared fixture of real-basin-intel and real-basin-aces: the convergence basin of omnilrf's scan
// matchers on the real GMapping-corrected CARMEN logs (issue 3; protocol in
// ../shared/data/README.md, implemented once in experiments/metrics/basin.h). One row per solver:
// grid average over the 36 cells of initial error, the success rate at (1 m, 30°) and
// (0.3 m, 10°), and the median wall time per match on one thread (reference preparation
// included). The figure shows each solver's success rate over the (t, r) grid as a heat map.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "experiments/io/result_table.h"
#include "experiments/metrics/basin.h"
#include "experiments/tables/experiment.h"

namespace omnilrf::experiments::tables::real_basin {

struct BasinLog {
  std::string id;    // experiment id
  std::string file;  // under data_dir
  std::string name;  // for titles
  int stride = 1;
  int full_pairs = 0;  // what the protocol gives on the whole log (for the notes)
};

// A solver of a basin table: a registry name and its options.
struct SolverSpec {
  std::string name;
  std::string options;  // key=value,... ("" = the registry's defaults)
};
// The default solvers of every basin table: the best global + local combinations and the best
// local ones, short enough that `omnilrf reproduce` stays quick (every registered solver:
// `omnilrf match basin`).
const std::vector<SolverSpec>& DefaultSolvers();

// Each solver's basin on `pairs`, in order; `progress` gets the fraction done over all of them.
std::vector<metrics::BasinSolverResult> RunSolvers(const std::vector<SolverSpec>& specs,
                                                   const std::vector<metrics::BasinPair>& pairs,
                                                   const metrics::BasinProtocol& protocol,
                                                   const std::function<void(double)>& progress);

// The success rate of the cell (t_m, r_deg), NaN if the protocol has no such cell.
double RateAt(const metrics::BasinSolverResult& result, double t_m, double r_deg);

// The basin table of the default solvers on one log, and its heat-map figure.
io::ResultTable RunBasinExperiment(const BasinLog& log, const RunContext& context);

}  // namespace omnilrf::experiments::tables::real_basin
