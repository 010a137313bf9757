// Experiments on the real public data of ../shared/data (RunContext::data_dir): whether a folder
// is there, and the "data not found" result an experiment returns when it is not.
#pragma once

#include <string>
#include <vector>

#include "experiments/tables/experiment.h"

namespace omnilrf::experiments::tables {

// True when `context.data_dir`/`relative` exists (a file or a folder).
bool RealDataPresent(const RunContext& context, const std::string& relative);

// A result with status "data not found" naming the missing path.
io::ResultTable RealDataNotFound(const RunContext& context, const std::string& relative);

// The real catadioptric checkerboard sets of ../shared/data/omni that the camera-model experiments
// calibrate (VMR with its reference corners, mei-gsoc2015 with corners found in the images).
struct CheckerboardSet {
  const char* name;
  const char* images;   // folder under data_dir
  const char* corners;  // corner table under data_dir ("" = found in the images)
  int columns, rows;    // inner corners
};
const std::vector<CheckerboardSet>& CatadioptricCheckerboardSets();

}  // namespace omnilrf::experiments::tables
