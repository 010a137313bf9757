// Merging sweep task files (experiments/sweep/run.h) from one or more output folders into the
// tables an unsplit run writes. `omnilrf sweep --out DIR` ends by calling the same functions on
// DIR, so split and unsplit runs give byte-identical result files; timing goes to separate files
// (sweep-timing.json/.csv), which a comparison leaves out.
//
// Written into the output folder:
//   sweep.json, sweep.csv        one row per (log, solver configuration): the grid average over
//                                the seeds (mean, std, min, max) and the success at two cells
//   sweep-trials.csv             one row per task (its seed, grid average, cells of note)
//   sweep.md                     both tables, the figure and the failures, in Markdown
//   sweep-grid-average.png       grid average against the swept option, per log, every seed
//   sweep-timing.json/.csv       wall time and time per match of every task (not reproducible)
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiments/figures/plot.h"
#include "experiments/io/result_table.h"
#include "experiments/sweep/spec.h"

namespace omnilrf::experiments::sweep {

struct CollectedSweep {
  SweepSpec spec;
  std::vector<SweepTask> tasks;           // the spec's tasks, in order
  std::vector<nlohmann::json> documents;  // the task files' contents, same order
  std::vector<std::string> files;         // where each came from
};

// Reads DIR/sweep-spec.json (if present) and every DIR/tasks/*.json of every folder. Throws
// core::DataError naming the file or the task ids when a folder is missing, a file is malformed or
// belongs to another sweep, a task is present twice (both files named) or tasks are missing (their
// ids listed). `progress(fraction)` follows the files read.
CollectedSweep CollectTasks(const std::vector<std::string>& dirs,
                            const std::function<void(double)>& progress = {});

struct SweepTables {
  io::ResultTable results;  // id "sweep": summary as table, per-task rows as trials
  io::ResultTable timing;   // id "sweep-timing"
  figures::PlotSpec figure;
  std::string markdown;               // sweep.md
  std::vector<std::string> failures;  // one line per task with matches that threw
};

SweepTables BuildSweepTables(const CollectedSweep& sweep);

// Writes the files listed above into `out_dir` (each atomically); returns their names.
std::vector<std::string> WriteSweepTables(const SweepTables& tables, const std::string& out_dir);

}  // namespace omnilrf::experiments::sweep
