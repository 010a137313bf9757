#include "experiments/pipelines/localize_log.h"

#include <algorithm>
#include <memory>
#include <optional>
#include <string>

#include "experiments/io/line_reader.h"
#include "models/core/error.h"
#include "models/core/option_schema.h"
#include "models/core/timer.h"
#include "solvers/registry.h"

namespace omnilrf::pipelines {
namespace {

// Relation end points up to this far outside the trajectory still count (their pose is moved
// along the odometry), as in `omnilrf evaluate relations`.
constexpr double kSpanToleranceSeconds = 1.0;

struct Step {
  const sensors::LaserScan* scan;
  core::Pose2 odometry;
  const std::vector<bool>* skip;  // null: every beam
  double time_seconds;
};

// Runs the incremental localiser, or the loop-closing one when `loop_closure` is set, over
// `count` steps from `start`.
LocalizationRun Localize(
    size_t count, const core::Pose2& start, const std::string& solver,
    const std::string& solver_options, const solvers::IncrementalLocalizerOptions& options,
    const std::optional<solvers::LoopClosureOptions>& loop_closure,
    const std::function<Step(size_t)>& step,
    const std::function<void(double)>& progress = [](double) {}) {
  std::unique_ptr<solvers::ScanMatcher> matcher =
      solvers::CreateScanMatcher(solver, solver_options);
  std::optional<solvers::IncrementalLocalizer> incremental;
  std::optional<solvers::LoopClosingLocalizer> closing;
  if (loop_closure) {
    closing.emplace(std::move(matcher), options, *loop_closure, start);
  } else {
    incremental.emplace(std::move(matcher), options, start);
  }
  static const std::vector<bool> kEveryBeam;
  LocalizationRun run;
  const core::Stopwatch stopwatch;
  run.trajectory.reserve(count);
  for (size_t k = 0; k < count; ++k) {
    const Step s = step(k);
    const std::vector<bool>& skip = s.skip ? *s.skip : kEveryBeam;
    const solvers::LocalizedPose& pose = closing ? closing->AddScan(*s.scan, s.odometry, skip)
                                                 : incremental->AddScan(*s.scan, s.odometry, skip);
    run.trajectory.push_back({s.time_seconds, pose.pose});
    if (k % 64 == 0) progress(static_cast<double>(k) / static_cast<double>(count));
  }
  if (closing) {
    closing->Finish();
    const std::vector<core::Pose2> poses = closing->Poses();
    for (size_t k = 0; k < poses.size(); ++k) run.trajectory[k].pose = poses[k];
    run.loop_closure = closing->stats();
    run.graph = closing->graph();
  }
  run.wall_time_seconds = stopwatch.ElapsedSeconds();
  run.stats = closing ? closing->front_end().stats() : incremental->stats();
  run.scans = closing ? closing->front_end().trajectory() : incremental->trajectory();
  progress(1.0);
  return run;
}

}  // namespace

solvers::IncrementalLocalizerOptions ParseLocalizerOptions(
    const std::string& text, const solvers::IncrementalLocalizerOptions& defaults) {
  return core::ParseOptions(text, defaults, "the localizer");
}

LocalizationRun LocalizeLog(const io::CarmenLog& log, const std::string& solver,
                            const std::string& solver_options,
                            const solvers::IncrementalLocalizerOptions& options,
                            const std::function<void(double)>& progress) {
  return LocalizeLog(log, solver, solver_options, options, std::nullopt, progress);
}

LocalizationRun LocalizeLog(const io::CarmenLog& log, const std::string& solver,
                            const std::string& solver_options,
                            const solvers::IncrementalLocalizerOptions& options,
                            const std::optional<solvers::LoopClosureOptions>& loop_closure,
                            const std::function<void(double)>& progress) {
  if (log.scans.empty()) throw core::InvalidInput(log.path + ": the log has no laser scans");
  return Localize(
      log.scans.size(), log.scans.front().odometry_pose, solver, solver_options, options,
      loop_closure,
      [&](size_t k) {
        const io::CarmenLaserRecord& record = log.scans[k];
        return Step{&record.scan, record.odometry_pose, nullptr, record.scan.time};
      },
      progress);
}

io::CarmenLog WithSlippingOdometry(const io::CarmenLog& log,
                                   const world::OdometryErrorOptions& errors, std::uint64_t seed) {
  io::CarmenLog slipping = log;
  if (log.scans.empty()) return slipping;
  world::WheelOdometry wheels(world::DifferentialDriveGeometry::Pioneer3Dx(), errors,
                              log.scans.front().odometry_pose, seed);
  for (size_t k = 1; k < log.scans.size(); ++k) {
    slipping.scans[k].odometry_pose =
        wheels.Step(log.scans[k - 1].odometry_pose, log.scans[k].odometry_pose);
  }
  return slipping;
}

solvers::LoopClosureOptions ParseLoopClosureOptions(const std::string& text) {
  return core::ParseOptions(text, solvers::LoopClosureOptions{}, "loop closure");
}

std::string ScanRecordsCsv(const LocalizationRun& run) {
  std::string csv =
      "time_s,x_m,y_m,theta_rad,matched,keyframe,degenerate,doubtful,retried,overlap,"
      "mahalanobis_sigma,cost_m2,presearched\n";
  const auto flag = [](bool b) { return b ? std::string("1,") : std::string("0,"); };
  for (size_t k = 0; k < run.scans.size(); ++k) {
    const solvers::LocalizedPose& p = run.scans[k];
    const double time = k < run.trajectory.size() ? run.trajectory[k].time_seconds : p.time_seconds;
    csv += io::ShortestNumber(time) + "," + io::ShortestNumber(p.pose.x()) + "," +
           io::ShortestNumber(p.pose.y()) + "," + io::ShortestNumber(p.pose.theta()) + "," +
           flag(p.matched) + flag(p.keyframe) + flag(p.degenerate) + flag(p.doubtful) +
           flag(p.retried) + io::ShortestNumber(p.overlap) + "," +
           io::ShortestNumber(p.mahalanobis) + "," + io::ShortestNumber(p.cost) + "," +
           (p.presearched ? "1" : "0") + "\n";
  }
  return csv;
}

io::G2oGraph ToG2o(const solvers::PoseGraph& graph) {
  io::G2oGraph g2o;
  for (const auto& [id, pose] : graph.nodes()) g2o.vertices.push_back({.id = id, .pose = pose});
  for (const solvers::PoseGraphEdge& e : graph.edges()) {
    g2o.edges.push_back(
        {.from = e.from, .to = e.to, .measurement = e.measurement, .information = e.information});
  }
  return g2o;
}

metrics::RelationErrors LogRelationErrors(const io::CarmenLog& log,
                                          std::span<const io::TrajectoryPose> trajectory,
                                          std::span<const io::Relation> relations,
                                          double offset_seconds,
                                          metrics::RelationInterpolation interpolation) {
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
  const metrics::RelationPoseLookup lookup(timed, log.odometry_track, interpolation);
  return metrics::EvaluateRelations(lookup, inside, {.time_offset_seconds = offset_seconds});
}

LocalizationRun LocalizeScenario(const world::ScenarioRun& scenario, const std::string& solver,
                                 const std::string& solver_options,
                                 const solvers::IncrementalLocalizerOptions& options,
                                 bool drop_walkers,
                                 const std::optional<solvers::LoopClosureOptions>& loop_closure) {
  if (scenario.frames.empty()) throw core::InvalidInput("LocalizeScenario: no frames");
  return Localize(scenario.frames.size(), scenario.frames.front().truth, solver, solver_options,
                  options, loop_closure, [&](size_t k) {
                    const world::ScenarioFrame& frame = scenario.frames[k];
                    return Step{&frame.scan, frame.odometry,
                                drop_walkers ? &frame.walker_beams : nullptr, frame.time_seconds};
                  });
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
