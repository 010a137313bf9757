// Shared fixture of real-basin-intel and real-basin-aces: the convergence basin of omnilrf's scan
// matchers on the real GMapping-corrected CARMEN logs (issue 3; protocol in
// ../shared/data/README.md, implemented once in experiments/metrics/basin.h). One row per solver:
// grid average over the 36 cells of initial error, the success rate at (1 m, 30°) and
// (0.3 m, 10°), and the median wall time per match on one thread (reference preparation
// included). The figure shows each solver's success rate over the (t, r) grid as a heat map.
#pragma once

#include <string>

#include "experiments/io/result_table.h"
#include "experiments/tables/experiment.h"

namespace omnilrf::experiments::tables::real_basin {

struct BasinLog {
  std::string id;    // experiment id
  std::string file;  // under data_dir
  std::string name;  // for titles
  int stride = 1;
  int full_pairs = 0;  // what the protocol gives on the whole log (for the notes)
};

// The basin table of the default solvers on one log, and its heat-map figure.
io::ResultTable RunBasinExperiment(const BasinLog& log, const RunContext& context);

}  // namespace omnilrf::experiments::tables::real_basin
