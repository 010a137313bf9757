// The experiment registry behind `omnilrf reproduce`. An experiment has an id (`table-5.1`,
// `fig-5.6`, ...), a title, and a run function that measures with the library's public
// interfaces and returns a ResultTable (our numbers beside the thesis' published ones). Figures
// are written by the run function into the output directory and named in the result.
// A new experiment is one file plus one line in experiments.def (its factory, in report order).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "experiments/io/result_table.h"

namespace omnilrf::experiments::tables {

struct RunContext {
  std::string out_dir;     // where figures go; the runner writes the tables
  std::string data_dir;    // real public data (../shared/data); may be absent
  bool quick = false;      // fewer trials, for smoke tests
  bool full = false;       // the heavier variants (e.g. every solver on every real log)
  std::uint64_t seed = 1;  // base seed; trials derive theirs with core::DeriveSeed(seed, id, i)
  // Reports progress of long work (fraction in [0, 1]); never null inside a run.
  std::function<void(double fraction)> progress = [](double) {};
};

struct Experiment {
  std::string id;
  std::string title;
  std::function<io::ResultTable(const RunContext&)> run;
  // Roughly how long the default run takes relative to the others (s on a 2-core machine;
  // scheduling only: a parallel reproduction starts the costliest first, as CTest's COST does).
  double cost_seconds = 0.0;
};

// Every registered experiment, in report order.
const std::vector<Experiment>& Registry();

// Parses "id,id,..." (empty = all). Throws core::InvalidInput naming an unknown id and listing
// the known ones; duplicates are ignored.
std::vector<const Experiment*> SelectExperiments(const std::string& ids);

struct ReproduceOptions {
  std::string out_dir = "results";
  std::string data_dir;
  bool quick = false;
  bool full = false;
  std::uint64_t seed = 1;
  std::string command_line;  // recorded in manifest.json
  // Experiments run at once, each on its own thread (every experiment is a pure function of its
  // RunContext, so the files are the same bytes for any count; only the timing fields differ).
  int jobs = 1;
  // Called before each experiment starts (its index in the selection, the count, experiment) and
  // with its progress, 1 once it has finished; with jobs > 1 from the worker threads, one call at
  // a time.
  std::function<void(size_t index, size_t count, const Experiment&)> on_start =
      [](size_t, size_t, const Experiment&) {};
  std::function<void(size_t index, double fraction)> on_progress = [](size_t, double) {};
};

// Runs the experiments and writes DIR/<id>.json, DIR/<id>.csv, figures, DIR/REPORT.md and
// DIR/manifest.json. Everything is written into a staging folder beside DIR (seeded with DIR's
// current files) that replaces DIR in one atomic exchange at the end, so an interrupted run
// leaves DIR as it was and a completed one leaves it complete; staging folders of killed runs
// are removed by the next run. REPORT.md covers every experiment whose results are in DIR, so
// `--only` updates some tables and keeps the rest. Returns this run's results in run order.
std::vector<io::ResultTable> Reproduce(const std::vector<const Experiment*>& experiments,
                                       const ReproduceOptions& options);

// REPORT.md for a set of results (figures referenced relative to the report).
std::string RenderReport(const std::vector<io::ResultTable>& results,
                         const ReproduceOptions& options);

}  // namespace omnilrf::experiments::tables
