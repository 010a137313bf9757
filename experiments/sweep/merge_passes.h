// The passes of BuildSweepTables (merge.h), one job each, in the order it runs them:
//   TaskResults          each task file's basin result
//   TaskTables           one trials row and one timing row per task, and the failures
//   GroupConfigurations  consecutive tasks of one (log, solver, options): their seeds
//   SummaryTable         one row per configuration: grid average over the seeds and success
//   SweptOption          the x axis of a figure series: the option that varies, or a number
//   SweepFigure          grid average per configuration, every seed and their mean
//   ResultsOf, TimingOf  the two result tables with their notes and config
//   SweepMarkdown        sweep.md
// Each is unit-tested on its own (tests/sweep/merge_passes_test.cc). For BuildSweepTables and
// its tests.
#pragma once

#include <string>
#include <vector>

#include "experiments/figures/plot.h"
#include "experiments/io/result_table.h"
#include "experiments/metrics/basin.h"
#include "experiments/sweep/merge.h"
#include "experiments/sweep/spec.h"

namespace omnilrf::experiments::sweep::merge_passes {

// The basin result of every task file, in task order; throws core::DataError naming the file.
std::vector<metrics::BasinSolverResult> TaskResults(const CollectedSweep& sweep);

struct TaskRows {
  io::Table trials;            // task, log, stride, solver, options, seed, pairs, grid average, ...
  io::Table timing;            // task, threads, wall time, time per match
  double total_seconds = 0.0;  // the tasks' wall times added up
  std::vector<std::string> failures;  // one line per task with matches that threw
};
TaskRows TaskTables(const CollectedSweep& sweep,
                    const std::vector<metrics::BasinSolverResult>& results);

// One solver configuration on one log: its tasks (one per seed; the spec's task order runs the
// seeds innermost, so they are consecutive).
struct Configuration {
  std::string log, solver, options;
  std::vector<size_t> tasks;  // indices into the task list
};
std::vector<Configuration> GroupConfigurations(const std::vector<SweepTask>& tasks);

// One row per configuration: the grid average's mean, std (sample), min and max over the seeds,
// the mean success at (1 m, 30°) and (0.3 m, 10°), and the matches that threw.
io::Table SummaryTable(const std::vector<SweepTask>& tasks,
                       const std::vector<metrics::BasinSolverResult>& results,
                       const std::vector<Configuration>& configurations);

struct SweepAxis {
  std::string key;             // the option's key, or "configuration (number)"
  std::vector<double> values;  // one per member
};
// The x axis of the series of `members` (indices into `configurations`): the first option
// present in every member under the same key, numeric in all and not the same in all; else the
// members numbered 1, 2, ...
SweepAxis SweptOption(const std::vector<Configuration>& configurations,
                      const std::vector<size_t>& members);

// Per (log, solver name), grid average against SweptOption, every seed as a marker and their
// mean as a line; axis limits leave room at the sides and above for the legend.
figures::PlotSpec SweepFigure(const SweepSpec& spec,
                              const std::vector<Configuration>& configurations,
                              const std::vector<metrics::BasinSolverResult>& results);

// The "sweep" result (summary as table, task rows as trials) and the "sweep-timing" one.
io::ResultTable ResultsOf(const CollectedSweep& sweep, io::Table summary, io::Table trials,
                          bool any_failure);
io::ResultTable TimingOf(const SweepSpec& spec, io::Table timing, double total_seconds);

// sweep.md: the title, notes, both tables, the figure and the failures.
std::string SweepMarkdown(const io::ResultTable& results, const std::vector<std::string>& failures);

}  // namespace omnilrf::experiments::sweep::merge_passes
