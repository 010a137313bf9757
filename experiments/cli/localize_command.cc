// `omnilrf localize`: incremental scan matching (optionally with loop closure) over a CARMEN log
// → trajectory file (and the pose graph as g2o).
#include <cstdint>
#include <iostream>
#include <memory>
#include <optional>

#include "experiments/cli/command.h"
#include "experiments/cli/progress.h"
#include "experiments/io/atomic_file.h"
#include "experiments/io/carmen_log.h"
#include "experiments/io/g2o.h"
#include "experiments/io/ros_bag.h"
#include "experiments/io/trajectory.h"
#include "experiments/pipelines/localize_log.h"
#include "models/core/error.h"
#include "models/core/option_schema.h"
#include "models/world/robot.h"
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
    bool loop_closure = false;
    std::string loop_closure_options;
    std::string graph;
    std::string scans;
    std::uint64_t slipping_odometry = 0;
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = app.add_subcommand(
      "localize",
      "Correct a CARMEN log's raw odometry by incremental scan matching (with --loop-closure: and "
      "a pose graph of its keyframes closing loops) and write the trajectory (one pose per scan, "
      "in the format of --out's extension)");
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
  command->add_flag("--loop-closure", args->loop_closure,
                    "close loops: keyframes as pose-graph nodes, candidates verified by a global "
                    "match, the graph optimised with Ceres (default off: incremental only)");
  command->add_option("--loop-closure-options", args->loop_closure_options,
                      "key=value,... for loop closure (listed below; needs --loop-closure)");
  command->add_option("--graph", args->graph,
                      "with --loop-closure: write the optimised pose graph as g2o (VERTEX_SE2 / "
                      "EDGE_SE2)");
  command->add_option(
      "--scans", args->scans,
      "write the front end's record of every scan as CSV here (its estimate, "
      "matched, keyframe, degenerate, doubtful, retried, overlap, "
      "mahalanobis_sigma, cost_m2, presearched): where and why a match was doubted");
  command->add_option(
      "--slipping-odometry", args->slipping_odometry,
      "seed N > 0: localise on the log's odometry made to slip (re-integrated as a "
      "Pioneer 3-DX's wheel odometry on a slippery floor: wheel base 3 % short, turn "
      "skid, random slip drawn from N), to check settings on odometry they were not "
      "tuned on (0 = the log's odometry)");
  command->footer(
      "Localiser options (key=default unit (rule): what it does):\n" +
      core::FormatOptionDocs(core::DocumentOptions(solvers::IncrementalLocalizerOptions{})) +
      "\nLoop-closure options (key=default unit (rule): what it does):\n" +
      core::FormatOptionDocs(core::DocumentOptions(solvers::LoopClosureOptions{})));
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
    if (!args->loop_closure && (!args->graph.empty() || !args->loop_closure_options.empty())) {
      throw core::InvalidOptions("--graph and --loop-closure-options need --loop-closure");
    }
    std::optional<solvers::LoopClosureOptions> loop_closure;
    if (args->loop_closure) {
      loop_closure = pipelines::ParseLoopClosureOptions(args->loop_closure_options);
    }
    io::CarmenReadOptions read_options;
    if (args->max_range_meters > 0) read_options.max_range_meters = args->max_range_meters;
    io::CarmenLog log = io::ReadLaserLog(args->log, read_options, args->scan_topic);
    if (args->slipping_odometry > 0) {
      log = pipelines::WithSlippingOdometry(log, world::OdometryErrorOptions::SlipperyFloor(),
                                            args->slipping_odometry);
    }
    solvers::IncrementalLocalizerOptions defaults;
    defaults.mode = solvers::LocalizerModeFromString(args->mode);
    const solvers::IncrementalLocalizerOptions options =
        pipelines::ParseLocalizerOptions(args->localizer_options, defaults);
    Progress progress(ShowProgress());
    const pipelines::LocalizationRun run =
        pipelines::LocalizeLog(log, args->solver, args->solver_options, options, loop_closure,
                               [&](double fraction) { progress.Set("localize", fraction); });
    progress.Finish();
    if (!args->graph.empty()) io::WriteG2o(args->graph, pipelines::ToG2o(*run.graph));
    io::WriteTrajectory(args->out, run.trajectory);
    if (!args->scans.empty()) io::WriteFileAtomically(args->scans, pipelines::ScanRecordsCsv(run));
    std::cout << args->out << ": " << run.trajectory.size() << " poses (" << run.stats.matched
              << " matched, " << run.stats.fallbacks << " odometry fallbacks, "
              << run.stats.degenerate << " degenerate, " << run.stats.doubtful << " doubtful, "
              << run.stats.retried << " retried, " << run.stats.presearched << " of "
              << run.stats.presearches << " presearches kept, " << run.stats.keyframes
              << " keyframes; odometry " << run.stats.odometry_noise_m_per_sqrt_m << " m/sqrt(m), "
              << run.stats.odometry_noise_deg_per_sqrt_deg << " deg/sqrt(deg)) in "
              << run.wall_time_seconds << " s\n";
    if (run.loop_closure) {
      const solvers::LoopClosureStats& lc = *run.loop_closure;
      std::cout << "loop closure: " << lc.nodes << " nodes, " << lc.closures << " closures of "
                << lc.tries << " candidates, " << lc.optimizations << " optimisations ("
                << lc.closure_seconds << " s verifying, " << lc.optimize_seconds
                << " s optimising); last: " << lc.last.BriefReport() << "\n";
      if (!args->graph.empty()) std::cout << args->graph << ": pose graph\n";
    }
  });
}

}  // namespace omnilrf::experiments::cli
