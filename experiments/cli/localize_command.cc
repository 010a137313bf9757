// `omnilrf localize`: incremental scan matching over a CARMEN log → trajectory file.
#include <iostream>
#include <memory>

#include "experiments/cli/command.h"
#include "experiments/cli/progress.h"
#include "experiments/io/carmen_log.h"
#include "experiments/io/ros_bag.h"
#include "experiments/io/trajectory.h"
#include "experiments/pipelines/localize_log.h"
#include "models/core/option_schema.h"
#include "solvers/incremental_localizer.h"

namespace omnilrf::experiments::cli {

void AddLocalizeCommand(CLI::App& app) {
  struct Args {
    std::string log;
    std::string scan_topic;
    std::string solver = "ceres";
    std::string solver_options;
    std::string mode = "map";
    std::string localizer_options;
    std::string out;
    double max_range_meters = 0.0;
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = app.add_subcommand(
      "localize",
      "Correct a CARMEN log's raw odometry by incremental scan matching (no loop closure) and "
      "write the trajectory (one pose per scan, in the format of --out's extension)");
  command->add_option("--log", args->log, "CARMEN log (.log or .log.gz) or ROS1 .bag")->required();
  AddScanTopicOption(command, &args->scan_topic);
  command->add_option("--solver", args->solver, "registered solver (see `omnilrf solvers`)")
      ->capture_default_str();
  command->add_option("--solver-options", args->solver_options, "key=value,... for the solver");
  command->add_option("--mode", args->mode, "scan: scan-to-keyframe; map: scan-to-local-map")
      ->check(CLI::IsMember({"scan", "map"}))
      ->capture_default_str();
  command->add_option("--localizer-options", args->localizer_options,
                      "key=value,... for the localiser (listed below)");
  command->footer(
      "Localiser options (key=default unit (rule): what it does):\n" +
      core::FormatOptionDocs(core::DocumentOptions(solvers::IncrementalLocalizerOptions{})));
  command
      ->add_option("--out", args->out,
                   "trajectory file to write, format by extension: .tum → TUM/evo (t_s x_m y_m "
                   "z_m qx qy qz qw), .kitti → KITTI (3×4 [R|t] row-major, m; no times), else "
                   "time_seconds x_meters y_meters theta_radians")
      ->required();
  command
      ->add_option("--max-range", args->max_range_meters,
                   "treat readings at or above this (m) as no return (default: detect)")
      ->check(Positive());
  command->callback([args] {
    io::CarmenReadOptions read_options;
    if (args->max_range_meters > 0) read_options.max_range_meters = args->max_range_meters;
    const io::CarmenLog log = io::ReadLaserLog(args->log, read_options, args->scan_topic);
    solvers::IncrementalLocalizerOptions defaults;
    defaults.mode = solvers::LocalizerModeFromString(args->mode);
    const solvers::IncrementalLocalizerOptions options =
        pipelines::ParseLocalizerOptions(args->localizer_options, defaults);
    Progress progress(ShowProgress());
    const pipelines::LocalizationRun run =
        pipelines::LocalizeLog(log, args->solver, args->solver_options, options,
                               [&](double fraction) { progress.Set("localize", fraction); });
    progress.Finish();
    io::WriteTrajectory(args->out, run.trajectory);
    std::cout << args->out << ": " << run.trajectory.size() << " poses (" << run.stats.matched
              << " matched, " << run.stats.fallbacks << " odometry fallbacks, "
              << run.stats.degenerate << " degenerate, " << run.stats.doubtful << " doubtful, "
              << run.stats.retried << " retried, " << run.stats.keyframes << " keyframes; odometry "
              << run.stats.odometry_noise_m_per_sqrt_m << " m/sqrt(m), "
              << run.stats.odometry_noise_deg_per_sqrt_deg << " deg/sqrt(deg)) in "
              << run.wall_time_seconds << " s\n";
  });
}

}  // namespace omnilrf::experiments::cli
