// Shared by the localisation experiments (table-5.7, table-5.8, real-relations) and the
// `omnilrf localize` / `omnilrf map` commands: run the incremental localiser over a CARMEN log or
// a simulated scenario, and turn a trajectory plus its scans into an occupancy-grid image.
#pragma once

#include <cstdint>
#include <functional>
#include <opencv2/core.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "experiments/io/carmen_log.h"
#include "experiments/io/g2o.h"
#include "experiments/io/relations.h"
#include "experiments/io/trajectory.h"
#include "experiments/metrics/relations.h"
#include "models/maps/occupancy_grid.h"
#include "models/world/robot.h"
#include "models/world/scenario.h"
#include "solvers/incremental_localizer.h"
#include "solvers/loop_closing_localizer.h"
#include "solvers/pose_graph.h"

namespace omnilrf::pipelines {

namespace io = experiments::io;
namespace metrics = experiments::metrics;

struct LocalizationRun {
  std::vector<io::TrajectoryPose> trajectory;  // one pose per scan, the scan's time
  solvers::LocalizerStats stats;               // the (front end's) incremental localiser
  // The front end's record of every scan (its own estimate, before any pose-graph optimisation,
  // and how the judge saw the match), in trajectory order.
  std::vector<solvers::LocalizedPose> scans;
  double wall_time_seconds = 0.0;
  // With loop closure: its counts and the final pose graph (keyframes as nodes).
  std::optional<solvers::LoopClosureStats> loop_closure;
  std::optional<solvers::PoseGraph> graph;
};

// Localiser options from "key=value,..." (IncrementalLocalizerOptions::Visit keys) over
// `defaults`; throws core::InvalidOptions naming an unknown key or a bad value.
solvers::IncrementalLocalizerOptions ParseLocalizerOptions(
    const std::string& text, const solvers::IncrementalLocalizerOptions& defaults = {});

// Localises every scan of `log` from its raw odometry (odometry_pose), starting at the first
// scan's odometry pose. `solver` and `solver_options` go to solvers::CreateScanMatcher.
LocalizationRun LocalizeLog(
    const io::CarmenLog& log, const std::string& solver, const std::string& solver_options,
    const solvers::IncrementalLocalizerOptions& options,
    const std::function<void(double)>& progress = [](double) {});
// The same with loop closure (solvers/loop_closing_localizer.h) when `loop_closure` is set; the
// trajectory is the optimised one.
LocalizationRun LocalizeLog(
    const io::CarmenLog& log, const std::string& solver, const std::string& solver_options,
    const solvers::IncrementalLocalizerOptions& options,
    const std::optional<solvers::LoopClosureOptions>& loop_closure,
    const std::function<void(double)>& progress = [](double) {});

// `log` with odometry that slips: each scan's odometry pose re-integrated by world::WheelOdometry
// (Pioneer 3-DX geometry, `errors`, seeded) from the log's own odometry increments taken as the
// true motion, so the log's odometry errors and these add up. Scans, times and reported poses
// stay; ODOM records are left as they were (only the scans' odometry_pose is what the localiser
// reads). Deterministic in `seed`.
io::CarmenLog WithSlippingOdometry(const io::CarmenLog& log,
                                   const world::OdometryErrorOptions& errors, std::uint64_t seed);

// Loop-closure options from "key=value,..." (LoopClosureOptions::Visit keys).
solvers::LoopClosureOptions ParseLoopClosureOptions(const std::string& text);

// The front end's per-scan record as CSV, one row per scan: time_s, its estimate (x_m, y_m,
// theta_rad), matched, keyframe, degenerate, doubtful, retried (0/1), overlap (the inlier
// fraction), mahalanobis_sigma (the first match's correction in odometry σ) and cost_m2.
std::string ScanRecordsCsv(const LocalizationRun& run);

// The pose graph as g2o vertices and edges (ids kept).
io::G2oGraph ToG2o(const solvers::PoseGraph& graph);

// The relation errors (Kümmerle et al. 2009) of `trajectory` on `log`, with `offset_seconds`
// added to the log's clock; relations whose end points fall outside the trajectory's time span
// by more than 1 s are left out, as `omnilrf evaluate relations --skip-outside` does
// (RelationErrors::count says how many were used); `interpolation` reads T(t) between scans
// (metrics/relations.h).
metrics::RelationErrors LogRelationErrors(
    const io::CarmenLog& log, std::span<const io::TrajectoryPose> trajectory,
    std::span<const io::Relation> relations, double offset_seconds,
    metrics::RelationInterpolation interpolation = metrics::RelationInterpolation::kBracket);

// Localises a simulated run from its true start pose; `drop_walkers` leaves the walkers' beams
// (the truth masks) out of matching.
LocalizationRun LocalizeScenario(
    const world::ScenarioRun& run, const std::string& solver, const std::string& solver_options,
    const solvers::IncrementalLocalizerOptions& options, bool drop_walkers = false,
    const std::optional<solvers::LoopClosureOptions>& loop_closure = std::nullopt);

// The occupancy grid of `scans` inserted at `poses` (same count), sized to the data.
maps::OccupancyGrid GridOfScans(std::span<const sensors::LaserScan> scans,
                                std::span<const core::Pose2> poses,
                                const maps::OccupancyGridOptions& options = {});

// A GrayImage as an 8-bit single-channel cv::Mat (copied).
cv::Mat ToMat(const maps::GrayImage& image);

}  // namespace omnilrf::pipelines
