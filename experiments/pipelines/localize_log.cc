#include "experiments/pipelines/localize_log.h"

#include <algorithm>

#include "models/core/error.h"
#include "models/core/option_schema.h"
#include "models/core/timer.h"
#include "solvers/registry.h"

namespace omnilrf::pipelines {
namespace {

// Relation end points up to this far outside the trajectory still count (their pose is moved
// along the odometry), as in `omnilrf evaluate relations`.
constexpr double kSpanToleranceSeconds = 1.0;

}  // namespace

solvers::IncrementalLocalizerOptions ParseLocalizerOptions(
    const std::string& text, const solvers::IncrementalLocalizerOptions& defaults) {
  return core::ParseOptions(text, defaults, "the localizer");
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

metrics::RelationErrors LogRelationErrors(const io::CarmenLog& log,
                                          std::span<const io::TrajectoryPose> trajectory,
                                          std::span<const io::Relation> relations,
                                          double offset_seconds) {
  if (trajectory.empty()) throw core::InvalidInput(log.path + ": empty trajectory");
  std::vector<metrics::TimedPose> timed;
  timed.reserve(trajectory.size());
  double begin = trajectory.front().time_seconds, end = begin;
  for (const io::TrajectoryPose& p : trajectory) {
    timed.push_back({p.time_seconds, p.pose});
    begin = std::min(begin, p.time_seconds);
    end = std::max(end, p.time_seconds);
  }
  std::vector<io::Relation> inside;
  for (const io::Relation& r : relations) {
    const double t1 = r.t1_seconds - offset_seconds, t2 = r.t2_seconds - offset_seconds;
    if (t1 >= begin - kSpanToleranceSeconds && t1 <= end + kSpanToleranceSeconds &&
        t2 >= begin - kSpanToleranceSeconds && t2 <= end + kSpanToleranceSeconds) {
      inside.push_back(r);
    }
  }
  const metrics::RelationPoseLookup lookup(timed, log.odometry_track);
  return metrics::EvaluateRelations(lookup, inside, {.time_offset_seconds = offset_seconds});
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

}  // namespace omnilrf::pipelines
