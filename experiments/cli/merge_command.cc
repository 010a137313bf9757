// `omnilrf merge DIR... [--out OUT]`: joins the task files of a sweep run in slices (on one or
// many machines) into the tables of an unsplit run (experiments/sweep/merge.h).
#include <cstdio>
#include <memory>

#include "experiments/cli/command.h"
#include "experiments/cli/progress.h"
#include "experiments/sweep/merge.h"

namespace omnilrf::experiments::cli {

void MergeSweepFolders(const std::vector<std::string>& dirs, const std::string& out_dir) {
  Progress progress(ShowProgress());
  const sweep::CollectedSweep collected = sweep::CollectTasks(
      dirs, [&](double fraction) { progress.Set("merge: reading tasks", fraction); });
  progress.Finish();
  std::printf("merge: %zu tasks of sweep %s from %zu folder%s, all present once\n",
              collected.tasks.size(), collected.spec.Hash().c_str(), dirs.size(),
              dirs.size() == 1 ? "" : "s");
  const sweep::SweepTables tables = sweep::BuildSweepTables(collected);
  if (tables.failures.empty()) {
    std::printf("merge: failures: none (no task missing, no match threw)\n");
  } else {
    std::printf("merge: failures: %zu of %zu tasks had matches that threw:\n",
                tables.failures.size(), collected.tasks.size());
    for (const std::string& line : tables.failures) std::printf("  %s\n", line.c_str());
  }
  for (const std::string& name : sweep::WriteSweepTables(tables, out_dir)) {
    std::printf("wrote %s/%s\n", out_dir.c_str(), name.c_str());
  }
  std::fflush(stdout);
}

void AddMergeCommand(CLI::App& app) {
  struct Args {
    std::vector<std::string> dirs;
    std::string out;
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = app.add_subcommand(
      "merge",
      "Merge the task files of a sweep run in slices (DIR/tasks/*.json of each DIR) into the "
      "tables of an unsplit run: sweep.json/.csv, sweep-trials.csv, sweep.md, "
      "sweep-grid-average.png, and the timing apart in sweep-timing.json/.csv. Fails, naming "
      "them, if a task of the spec is missing or present twice.");
  command->add_option("dirs", args->dirs, "sweep output folders (each as given to sweep --out)")
      ->required();
  command->add_option("--out", args->out, "write the tables here (default: the first DIR)");
  command->callback([args] {
    MergeSweepFolders(args->dirs, args->out.empty() ? args->dirs.front() : args->out);
  });
}

}  // namespace omnilrf::experiments::cli
