// Experiments on the real public data of ../shared/data (RunContext::data_dir): whether a folder
// is there, and the "data not found" result an experiment returns when it is not.
#pragma once

#include <string>

#include "experiments/tables/experiment.h"

namespace omnilrf::experiments::tables {

// True when `context.data_dir`/`relative` exists (a file or a folder).
bool RealDataPresent(const RunContext& context, const std::string& relative);

// A result with status "data not found" naming the missing path.
io::ResultTable RealDataNotFound(const RunContext& context, const std::string& relative);

}  // namespace omnilrf::experiments::tables
