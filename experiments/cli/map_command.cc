// `omnilrf map`: the occupancy grid of a CARMEN log as a PNG (white free, black occupied, gray
// unknown; thesis Table 3.1, Fig. 5.22).
#include <iostream>
#include <memory>

#include "experiments/cli/command.h"
#include "experiments/cli/progress.h"
#include "experiments/figures/plot.h"
#include "experiments/io/carmen_log.h"
#include "experiments/io/ros_bag.h"
#include "experiments/io/trajectory.h"
#include "experiments/pipelines/localize_log.h"
#include "models/core/error.h"

namespace omnilrf::experiments::cli {

void AddMapCommand(CLI::App& app) {
  struct Args {
    std::string log;
    std::string scan_topic;
    std::string out;
    std::string trajectory;
    std::string solver = "ceres";
    std::string localizer_options;
    std::string poses = "localize";
    double resolution_meters = 0.05;
  };
  auto args = std::make_shared<Args>();
  CLI::App* command = app.add_subcommand(
      "map",
      "Build the occupancy grid of a CARMEN log and write it as PNG (white free, black "
      "occupied, gray unknown)");
  command->add_option("--log", args->log, "CARMEN log (.log or .log.gz) or ROS1 .bag")->required();
  AddScanTopicOption(command, &args->scan_topic);
  command->add_option("--out", args->out, "PNG to write")->required();
  command
      ->add_option("--poses", args->poses,
                   "localize: run the incremental localiser; odometry: raw odometry; "
                   "reference: the log's reported (corrected) poses")
      ->check(CLI::IsMember({"localize", "odometry", "reference"}))
      ->capture_default_str();
  command->add_option(
      "--trajectory", args->trajectory,
      "use this trajectory file (one pose per scan; .tum, .kitti or omnilrf's format by "
      "extension) instead of --poses");
  command->add_option("--solver", args->solver, "solver for --poses localize")
      ->capture_default_str();
  command->add_option("--localizer-options", args->localizer_options,
                      "key=value,... for the localiser (as `omnilrf localize`)");
  command->add_option("--resolution", args->resolution_meters, "cell size (m)")
      ->check(Positive())
      ->capture_default_str();
  command->callback([args] {
    const io::CarmenLog log = io::ReadLaserLog(args->log, {}, args->scan_topic);
    if (log.scans.empty()) throw core::DataError(args->log, 0, "no laser scans in the log");
    std::vector<core::Pose2> poses;
    if (!args->trajectory.empty()) {
      const auto trajectory = io::ReadTrajectory(args->trajectory);
      if (trajectory.size() != log.scans.size()) {
        throw core::DataError(args->trajectory, 0,
                              std::to_string(trajectory.size()) + " poses for " +
                                  std::to_string(log.scans.size()) + " scans of " + args->log);
      }
      for (const auto& p : trajectory) poses.push_back(p.pose);
    } else if (args->poses == "localize") {
      Progress progress(ShowProgress());
      const auto run = pipelines::LocalizeLog(
          log, args->solver, "", pipelines::ParseLocalizerOptions(args->localizer_options),
          [&](double fraction) { progress.Set("localize", fraction); });
      for (const auto& p : run.trajectory) poses.push_back(p.pose);
    } else {
      for (const auto& record : log.scans) {
        poses.push_back(args->poses == "odometry" ? record.odometry_pose : record.reported_pose);
      }
    }
    std::vector<sensors::LaserScan> scans;
    scans.reserve(log.scans.size());
    for (const auto& record : log.scans) scans.push_back(record.scan);
    const maps::OccupancyGrid grid =
        pipelines::GridOfScans(scans, poses, {.resolution_meters = args->resolution_meters});
    figures::WritePng(args->out, pipelines::ToMat(grid.ToImage()));
    std::cout << args->out << ": " << grid.width() << " x " << grid.height() << " cells at "
              << args->resolution_meters << " m, " << grid.CountCells(maps::CellState::kOccupied)
              << " occupied, " << grid.CountCells(maps::CellState::kFree) << " free\n";
  });
}

}  // namespace omnilrf::experiments::cli
