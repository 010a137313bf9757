#include <filesystem>
#include <iostream>
#include <memory>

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
    auto label = std::make_shared<std::string>();
    tables::ReproduceOptions options;
    options.out_dir = args->out;
    options.data_dir = args->data_dir;
    options.quick = args->quick;
    options.full = args->full;
    options.seed = args->seed;
    options.command_line = CommandLine();
    options.on_start = [progress, label](size_t i, size_t n, const tables::Experiment& e) {
      *label = "[" + std::to_string(i + 1) + "/" + std::to_string(n) + "] " + e.id;
      progress->Set(*label, 0.0);
    };
    options.on_progress = [progress, label](double f) { progress->Set(*label, f); };
    const auto results = tables::Reproduce(selected, options);
    progress->Finish();
    for (const auto& r : results) {
      std::cout << r.id << "\t" << r.status << "\t" << r.wall_time_seconds << " s\n";
    }
    std::cout << "wrote " << (std::filesystem::path(args->out) / "REPORT.md").string() << "\n";
  });
}

}  // namespace omnilrf::experiments::cli
