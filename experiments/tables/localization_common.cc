#include "experiments/tables/localization_common.h"

#include "models/core/error.h"
#include "models/core/timer.h"
#include "solvers/option_schema.h"
#include "solvers/registry.h"

namespace omnilrf::experiments::tables {

solvers::IncrementalLocalizerOptions ParseLocalizerOptions(
    const std::string& text, const solvers::IncrementalLocalizerOptions& defaults) {
  core::OptionMap map = core::OptionMap::Parse(text, "the localizer");
  const solvers::IncrementalLocalizerOptions options = solvers::ReadOptions(&map, defaults);
  map.RejectUnknown();
  return options;
}

LocalizationRun LocalizeLog(const io::CarmenLog& log, const std::string& solver,
                            const std::string& solver_options,
                            const solvers::IncrementalLocalizerOptions& options,
                            const std::function<void(double)>& progress) {
  if (log.scans.empty()) throw core::InvalidInput(log.path + ": the log has no laser scans");
  solvers::IncrementalLocalizer localizer(solvers::CreateScanMatcher(solver, solver_options),
                                          options, log.scans.front().odometry_pose);
  LocalizationRun run;
  const core::Stopwatch stopwatch;
  run.trajectory.reserve(log.scans.size());
  for (size_t k = 0; k < log.scans.size(); ++k) {
    const io::CarmenLaserRecord& record = log.scans[k];
    const solvers::LocalizedPose& pose = localizer.AddScan(record.scan, record.odometry_pose);
    run.trajectory.push_back({record.scan.time, pose.pose});
    if (k % 64 == 0) progress(static_cast<double>(k) / static_cast<double>(log.scans.size()));
  }
  run.wall_time_seconds = stopwatch.ElapsedSeconds();
  run.stats = localizer.stats();
  progress(1.0);
  return run;
}

LocalizationRun LocalizeScenario(const world::ScenarioRun& scenario, const std::string& solver,
                                 const std::string& solver_options,
                                 const solvers::IncrementalLocalizerOptions& options,
                                 bool drop_walkers) {
  if (scenario.frames.empty()) throw core::InvalidInput("LocalizeScenario: no frames");
  solvers::IncrementalLocalizer localizer(solvers::CreateScanMatcher(solver, solver_options),
                                          options, scenario.frames.front().truth);
  LocalizationRun run;
  const core::Stopwatch stopwatch;
  for (const world::ScenarioFrame& frame : scenario.frames) {
    const solvers::LocalizedPose& pose = localizer.AddScan(
        frame.scan, frame.odometry, drop_walkers ? frame.walker_beams : std::vector<bool>{});
    run.trajectory.push_back({frame.time_seconds, pose.pose});
  }
  run.wall_time_seconds = stopwatch.ElapsedSeconds();
  run.stats = localizer.stats();
  return run;
}

maps::OccupancyGrid GridOfScans(std::span<const sensors::LaserScan> scans,
                                std::span<const core::Pose2> poses,
                                const maps::OccupancyGridOptions& options) {
  maps::OccupancyGrid grid = maps::OccupancyGrid::ForScans(scans, poses, options);
  for (size_t k = 0; k < scans.size(); ++k) grid.InsertScan(scans[k], poses[k]);
  return grid;
}

cv::Mat ToMat(const maps::GrayImage& image) {
  cv::Mat mat(image.height, image.width, CV_8UC1);
  std::copy(image.pixels.begin(), image.pixels.end(), mat.data);
  return mat;
}

}  // namespace omnilrf::experiments::tables
