#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <thread>

#include "experiments/cli/command.h"
#include "experiments/cli/progress.h"
#include "experiments/tables/experiment.h"

namespace omnilrf::experiments::cli {

void AddReproduceCommand(CLI::App& app) {
  struct Args {
    std::string only;
    std::string out = "results";
    std::string data_dir;
    bool quick = false;
    bool full = false;
    std::uint64_t seed = 1;
    // Experiments at once: the machine's hardware threads, at most 8 (each holds its own scenes,
    // logs and renders).
    int jobs = static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 8u));
    bool list = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = app.add_subcommand(
      "reproduce",
      "Regenerate the thesis' tables and figures beside the thesis' values: DIR/<id>.json, "
      "DIR/<id>.csv, DIR/<id>-*.png, DIR/REPORT.md, DIR/manifest.json");
  command->add_option("--only", args->only, "comma-separated experiment ids (default: all)");
  command->add_option("--out", args->out, "output directory")->capture_default_str();
  command->add_flag("--quick", args->quick, "fewer trials (smoke test); same tables");
  command->add_flag("--full", args->full,
                    "also the heavier variants (real-relations: every solver on every log; "
                    "real-basin-*: the peer adapters PCL, MRPT, Open3D beside omnilrf's solvers)");
  command->add_option("--seed", args->seed, "base seed of every trial")->capture_default_str();
  command
      ->add_option("--jobs", args->jobs,
                   "experiments run at once (default: the hardware threads, at most 8); the "
                   "files are the same for any count, only the timings differ")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  command->add_flag("--list", args->list, "list the experiment ids and titles, run nothing");
  AddDataDirOption(command, &args->data_dir);
  command->callback([args] {
    if (args->list) {
      for (const auto& e : tables::Registry()) std::cout << e.id << "\t" << e.title << "\n";
      return;
    }
    // Validate the selection before anything is created on disk.
    const auto selected = tables::SelectExperiments(args->only);
    auto progress = std::make_shared<Progress>(ShowProgress());
    // The running experiments' progress (index → fraction) and how many have finished.
    auto running = std::make_shared<std::map<size_t, double>>();
    auto finished = std::make_shared<size_t>(0);
    auto show = [progress, running, finished, selected] {
      std::string label =
          "[" + std::to_string(*finished) + "/" + std::to_string(selected.size()) + " done]";
      double total = static_cast<double>(*finished);
      for (const auto& [i, f] : *running) {
        label += " " + selected[i]->id;
        total += f;
      }
      progress->Set(label, total / static_cast<double>(selected.size()));
    };
    tables::ReproduceOptions options;
    options.out_dir = args->out;
    options.data_dir = args->data_dir;
    options.quick = args->quick;
    options.full = args->full;
    options.seed = args->seed;
    options.command_line = CommandLine();
    options.jobs = args->jobs;
    options.on_start = [running, show](size_t i, size_t, const tables::Experiment&) {
      (*running)[i] = 0.0;
      show();
    };
    options.on_progress = [running, finished, show](size_t i, double f) {
      if (f >= 1.0 && running->erase(i) > 0) {
        ++*finished;
      } else if (f < 1.0) {
        (*running)[i] = f;
      }
      show();
    };
    const auto results = tables::Reproduce(selected, options);
    progress->Finish();
    for (const auto& r : results) {
      std::cout << r.id << "\t" << r.status << "\t" << r.wall_time_seconds << " s\n";
    }
    std::cout << "wrote " << (std::filesystem::path(args->out) / "REPORT.md").string() << "\n";
  });
}

}  // namespace omnilrf::experiments::cli
