// Shared fixture of Figs. 5.6 and 5.9 (thesis §5.2.1): the Eq. 5.2 error of repeated readings of
// a flat matte wall against its distance, for sample counts 100 … 650, for one LRF.
#pragma once

#include <string>
#include <vector>

#include "experiments/io/result_table.h"
#include "experiments/tables/experiment.h"

namespace omnilrf::experiments::tables::lrf_error {

struct ErrorSetup {
  std::string id;
  std::string sensor;
  std::vector<double> distances_meters;
  std::string title;
};

// The error table and the figure `<id>-error.png` of one setup.
io::ResultTable ErrorAgainstDistance(const ErrorSetup& setup, const RunContext& context);

// from, from + step, ... up to `to` (inclusive, with a 1e-9 tolerance).
std::vector<double> Range(double from, double to, double step);

}  // namespace omnilrf::experiments::tables::lrf_error
