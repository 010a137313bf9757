// `omnilrf sweep`: a grid of independent, seeded basin tasks (experiments/sweep/spec.h), listed,
// run whole, in slices (--shard K/N) or one by one (--task ID); an unsplit run ends by merging
// its own task files through the same code as `omnilrf merge`.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <thread>

#include "experiments/cli/command.h"
#include "experiments/cli/progress.h"
#include "experiments/io/atomic_file.h"
#include "experiments/sweep/run.h"
#include "experiments/sweep/spec.h"
#include "models/core/error.h"

namespace omnilrf::experiments::cli {
namespace {

struct SweepArgs {
  std::string spec_file;
  std::string protocol = "basin";
  std::vector<std::string> logs;
  std::vector<int> strides;
  std::vector<std::string> solvers;
  std::string seeds = "1";
  int max_pairs = -1;  // -1: not given
  bool list = false;
  std::string out;
  std::vector<std::string> task_ids;
  std::string shard;
  int threads = 0;
  std::string data_dir;
};

sweep::SweepSpec SpecFromArgs(const SweepArgs& args, const CLI::App& command) {
  const bool grid_flags = command.count("--log") || command.count("--solver") ||
                          command.count("--seeds") || command.count("--stride") ||
                          command.count("--protocol");
  if (!args.spec_file.empty()) {
    if (grid_flags) {
      throw core::InvalidOptions(
          "sweep: --spec and --protocol/--log/--stride/--solver/--seeds exclude each other");
    }
    sweep::SweepSpec spec = sweep::SweepSpec::Load(args.spec_file);
    if (args.max_pairs >= 0) spec.max_pairs = args.max_pairs;
    return spec;
  }
  if (args.logs.empty() || args.solvers.empty()) {
    throw core::InvalidOptions("sweep: give --spec FILE, or --log and --solver (see --help)");
  }
  if (args.strides.size() > 1 && args.strides.size() != args.logs.size()) {
    throw core::InvalidOptions("sweep: give one --stride for all logs or one per --log (" +
                               std::to_string(args.logs.size()) + ")");
  }
  nlohmann::json logs = nlohmann::json::array();
  for (size_t k = 0; k < args.logs.size(); ++k) {
    const int stride =
        args.strides.empty() ? 1 : args.strides[std::min(k, args.strides.size() - 1)];
    logs.push_back({{"file", args.logs[k]}, {"stride", stride}});
  }
  const nlohmann::json json = {{"protocol", args.protocol},
                               {"logs", logs},
                               {"solvers", args.solvers},
                               {"seeds", args.seeds},
                               {"max_pairs", std::max(args.max_pairs, 0)}};
  return sweep::SweepSpec::FromJson(json, "omnilrf sweep flags");
}

std::vector<sweep::SweepTask> SelectTasks(const std::vector<sweep::SweepTask>& all,
                                          const SweepArgs& args) {
  if (!args.task_ids.empty() && !args.shard.empty()) {
    throw core::InvalidOptions("sweep: --task and --shard exclude each other");
  }
  if (!args.shard.empty()) return sweep::SelectShard(all, sweep::ParseShard(args.shard));
  if (args.task_ids.empty()) return all;
  std::vector<sweep::SweepTask> selected;
  for (const std::string& id : args.task_ids) {
    // A task is named by its whole id or by its hash (the id's last 8 characters).
    const auto it = std::find_if(all.begin(), all.end(), [&](const sweep::SweepTask& t) {
      return t.id == id ||
             (id.size() == 8 && t.id.size() > 8 && t.id.compare(t.id.size() - 8, 8, id) == 0);
    });
    if (it == all.end()) {
      throw core::InvalidOptions("sweep: --task " + id +
                                 " is not a task of this sweep (see `omnilrf sweep ... --list`)");
    }
    if (std::none_of(selected.begin(), selected.end(),
                     [&](const sweep::SweepTask& t) { return t.id == it->id; })) {
      selected.push_back(*it);
    }
  }
  return selected;
}

// DIR/sweep-spec.json: written once; a folder of another sweep is refused, not mixed.
void WriteOrCheckSpecFile(const sweep::SweepSpec& spec, const std::string& out_dir) {
  const std::string path = sweep::SpecFilePath(out_dir);
  if (std::filesystem::exists(path)) {
    const sweep::SweepSpec existing = sweep::SweepSpec::Load(path);
    if (existing.Hash() != spec.Hash()) {
      throw core::DataError(path, 0,
                            "this folder holds another sweep (spec hash " + existing.Hash() +
                                ", this one " + spec.Hash() + "); use another --out");
    }
    return;
  }
  io::WriteFileAtomically(path, spec.ToJson().dump(2) + "\n");
}

void RunSweepCommand(const SweepArgs& args, const CLI::App& command) {
  const sweep::SweepSpec spec = SpecFromArgs(args, command);
  const std::vector<sweep::SweepTask> all = sweep::ExpandTasks(spec);
  const std::vector<sweep::SweepTask> tasks = SelectTasks(all, args);
  if (args.list) {
    for (const sweep::SweepTask& task : tasks) {
      std::printf("%s  %s\n", task.id.c_str(), task.Describe().c_str());
    }
    return;
  }
  if (args.out.empty()) throw core::InvalidOptions("sweep: --out DIR is required (or --list)");
  int threads = args.threads;
  if (threads == 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  sweep::CheckTasks(tasks, args.data_dir);
  WriteOrCheckSpecFile(spec, args.out);

  std::printf("sweep %s: %zu of %zu tasks%s, %d thread%s each\n", spec.Hash().c_str(), tasks.size(),
              all.size(), args.shard.empty() ? "" : (" (shard " + args.shard + ")").c_str(),
              threads, threads == 1 ? "" : "s");
  std::fflush(stdout);
  Progress progress(ShowProgress());
  sweep::LogCache cache;
  for (size_t k = 0; k < tasks.size(); ++k) {
    const sweep::SweepTask& task = tasks[k];
    const std::string label =
        "[" + std::to_string(k + 1) + "/" + std::to_string(tasks.size()) + "] " + task.id;
    const nlohmann::json document =
        sweep::RunTask(spec, task, args.out,
                       {.data_dir = args.data_dir,
                        .threads = threads,
                        .progress = [&](double fraction) { progress.Set(label, fraction); }},
                       &cache);
    progress.Finish();
    const nlohmann::json& result = document["result"];
    std::printf("%s: grid %.3f, %d pairs, %d matches threw, %.1f s\n", label.c_str(),
                result["grid_average"].get<double>(), result["pairs"].get<int>(),
                result["errors"].get<int>(), document["timing"]["wall_time_seconds"].get<double>());
    std::fflush(stdout);
  }
  const bool whole =
      args.task_ids.empty() && (args.shard.empty() || sweep::ParseShard(args.shard).count == 1);
  if (whole) {
    MergeSweepFolders({args.out}, args.out);
  } else {
    std::printf("sweep: slice done; once every slice is, run `omnilrf merge %s`\n",
                args.out.c_str());
  }
}

}  // namespace

void AddSweepCommand(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* command = app.add_subcommand(
      "sweep",
      "Run a grid of independent, seeded convergence-basin tasks (logs x solver options x seeds), "
      "whole or in slices for GNU parallel or a Slurm job array (docs/sweeps.md). Each task "
      "writes OUT/tasks/<id>.json atomically; an unsplit run then writes the merged tables "
      "(as `omnilrf merge OUT`).");
  command->add_option("--spec", args->spec_file,
                      "sweep spec (JSON: protocol, logs, solvers, seeds, max_pairs; see "
                      "examples/sweeps/); or use the flags below");
  command->add_option("--protocol", args->protocol, "what each task runs (only: basin)")
      ->capture_default_str();
  command->add_option("--log", args->logs,
                      "CARMEN log (.log or .log.gz), relative to --data-dir unless absolute "
                      "(repeatable)");
  command
      ->add_option("--stride", args->strides,
                   "pair every K-th scan with its successor: one for every log, or one per "
                   "--log in order (default 1)")
      ->check(Positive());
  command->add_option("--solver", args->solvers,
                      "solver grid NAME or NAME[key=v1,v2,...,key2=w] (a value without '=' is "
                      "another value of the key before it; v1|v2 also works), e.g. "
                      "'pso[swarm_size=10,20,40]' (repeatable)");
  command->add_option("--seeds", args->seeds, "seeds of the tasks: 1-5, 1,3,7 or 1-3,10")
      ->capture_default_str();
  command
      ->add_option(
          "--max-pairs", args->max_pairs,
          "only the first N pairs of each log (0: all; overrides the spec's; part of every "
          "task id, so give the same value to every slice)")
      ->check(NonNegative());
  command->add_flag("--list", args->list,
                    "print the (selected) tasks, one line each: id and parameters; run nothing");
  command->add_option("--out", args->out,
                      "output folder: OUT/sweep-spec.json, OUT/tasks/<id>.json");
  command->add_option("--task", args->task_ids,
                      "run only this task (its id from --list, or the id's 8-hex-digit hash; "
                      "repeatable); overwrites only its own file");
  command->add_option("--shard", args->shard,
                      "run slice K of N (1 <= K <= N): the tasks whose 0-based index i has "
                      "i mod N = K-1");
  command
      ->add_option("--threads", args->threads,
                   "threads for the trials of one task (default 0: every core, " +
                       std::to_string(std::max(1u, std::thread::hardware_concurrency())) +
                       " here); results do not depend on it")
      ->check(NonNegative());
  AddDataDirOption(command, &args->data_dir);
  command->callback([args, command] { RunSweepCommand(*args, *command); });
}

}  // namespace omnilrf::experiments::cli
