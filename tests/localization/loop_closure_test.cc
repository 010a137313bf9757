// The loop-closing localiser on a simulated loop: a ring corridor driven twice with odometry that
// slips (and a wheel-base error), so the incremental localiser's map bends and it comes back off;
// the graph closes the loop.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "experiments/pipelines/localize_log.h"
#include "models/core/error.h"
#include "models/world/scenario.h"
#include "models/world/scene_io.h"
#include "solvers/loop_closing_localizer.h"
#include "solvers/registry.h"
#include "tests/localization/scenario_errors.h"

namespace omnilrf {
namespace {

// A 2.4 m wide corridor around a 7.6 m block; the path is the 10 m square down its middle. A few
// boxes and pillars along the walls, irregularly spaced, so the corners can be told apart.
constexpr const char* kRingCorridor = R"({
  "name": "ring-corridor", "sensor": "lms100",
  "sensor_pose": {"x_meters": 0, "y_meters": 0, "theta_degrees": 0},
  "sensor_height_meters": 0.6,
  "elements": [
    {"type": "wall", "material": "matte", "height_meters": 3.0,
     "points_meters": [[-1.2, -1.2], [11.2, -1.2], [11.2, 11.2], [-1.2, 11.2], [-1.2, -1.2]]},
    {"type": "box", "material": "matte", "height_meters": 3.0, "center_meters": [5.0, 5.0],
     "size_meters": [7.6, 7.6]},
    {"type": "box", "material": "matte", "height_meters": 2.0, "center_meters": [2.7, -1.0],
     "size_meters": [0.6, 0.4]},
    {"type": "pillar", "material": "matte", "height_meters": 3.0, "center_meters": [7.1, 1.0],
     "radius_meters": 0.2},
    {"type": "box", "material": "matte", "height_meters": 2.0, "center_meters": [11.0, 3.4],
     "size_meters": [0.4, 1.0]},
    {"type": "pillar", "material": "matte", "height_meters": 3.0, "center_meters": [9.0, 8.2],
     "radius_meters": 0.15},
    {"type": "box", "material": "matte", "height_meters": 2.0, "center_meters": [4.4, 11.0],
     "size_meters": [1.2, 0.4]},
    {"type": "box", "material": "matte", "height_meters": 2.0, "center_meters": [-1.0, 6.3],
     "size_meters": [0.4, 0.5]},
    {"type": "pillar", "material": "matte", "height_meters": 3.0, "center_meters": [1.0, 2.2],
     "radius_meters": 0.2}
  ]})";

world::ScenarioRun Laps(std::uint64_t seed, int laps, double scan_period_seconds) {
  const world::Scene scene = world::ParseScene(kRingCorridor, "ring-corridor");
  world::ScenarioOptions options;
  options.path = world::ScenarioPathKind::kSquare;
  options.path_options.start_x_meters = 0.0;
  options.path_options.start_y_meters = 0.0;
  options.path_options.square_side_meters = 10.0;
  options.path_options.speed_meters_per_second = 0.8;
  options.path_options.turn_rate_radians_per_second = 1.0;
  options.path_options.laps = laps;
  options.scan_period_seconds = scan_period_seconds;
  // Odometry that slips: three times the thesis Pioneer's, and a wheel-base error.
  options.odometry.wheel_base_scale = 0.97;
  options.odometry.wheel_slip_sigma_per_sqrt_meter = 0.01;
  options.odometry.heading_slip_sigma_per_sqrt_radian = 0.03;
  return world::RunScenario(scene, options, seed);
}

TEST(LoopClosingLocalizer, ClosesARingCorridorDrivenTwiceAndBeatsIncremental) {
  const world::ScenarioRun run = Laps(11, 2, 0.25);
  const auto incremental = pipelines::LocalizeScenario(run, "ceres", "", {});
  const auto closed =
      pipelines::LocalizeScenario(run, "ceres", "", {}, false, solvers::LoopClosureOptions{});
  ASSERT_TRUE(closed.loop_closure.has_value());
  const double incremental_error = MeanError(incremental, run);
  const double closed_error = MeanError(closed, run);
  std::printf("incremental %.4f loop closure %.4f (%d closures of %d, %d nodes)\n",
              incremental_error, closed_error, closed.loop_closure->closures,
              closed.loop_closure->tries, closed.loop_closure->nodes);
  EXPECT_GE(closed.loop_closure->closures, 3);
  EXPECT_GE(closed.loop_closure->optimizations, 1);
  EXPECT_LT(closed_error, 0.5 * incremental_error);
}

TEST(LoopClosingLocalizer, SameSeedGivesTheSameGraph) {
  const world::ScenarioRun run = Laps(12, 2, 0.5);
  const auto a =
      pipelines::LocalizeScenario(run, "ceres", "", {}, false, solvers::LoopClosureOptions{});
  const auto b =
      pipelines::LocalizeScenario(run, "ceres", "", {}, false, solvers::LoopClosureOptions{});
  ASSERT_TRUE(a.graph && b.graph);
  ASSERT_EQ(a.graph->nodes().size(), b.graph->nodes().size());
  ASSERT_EQ(a.graph->edges().size(), b.graph->edges().size());
  for (const auto& [id, pose] : a.graph->nodes()) {
    const core::Pose2& other = b.graph->nodes().at(id);
    EXPECT_EQ(pose.x(), other.x());
    EXPECT_EQ(pose.y(), other.y());
    EXPECT_EQ(pose.theta(), other.theta());
  }
  for (size_t i = 0; i < a.graph->edges().size(); ++i) {
    EXPECT_EQ(a.graph->edges()[i].from, b.graph->edges()[i].from);
    EXPECT_EQ(a.graph->edges()[i].to, b.graph->edges()[i].to);
    EXPECT_EQ(a.graph->edges()[i].information, b.graph->edges()[i].information);
  }
  // The graph written as g2o keeps every node and edge.
  const auto g2o = pipelines::ToG2o(*a.graph);
  EXPECT_EQ(g2o.vertices.size(), a.graph->nodes().size());
  EXPECT_EQ(g2o.edges.size(), a.graph->edges().size());
}

TEST(LoopClosureOptions, NeedAMapThatKeepsEveryKeyframeAndRejectBadValues) {
  solvers::IncrementalLocalizerOptions forgetful;
  forgetful.kept_keyframes = 10;
  EXPECT_THROW(solvers::LoopClosingLocalizer(solvers::CreateScanMatcher("ceres"), forgetful),
               core::InvalidOptions);
  EXPECT_THROW(pipelines::ParseLoopClosureOptions("no_such_key=1"), core::InvalidOptions);
  EXPECT_THROW(pipelines::ParseLoopClosureOptions("search_radius_m=5,search_radius_max_m=3"),
               core::InvalidOptions);
  solvers::LoopClosureOptions unknown;
  unknown.closure_solver = "no-such-solver";
  EXPECT_THROW(solvers::LoopClosingLocalizer(solvers::CreateScanMatcher("ceres"), {}, unknown),
               core::InvalidOptions);
  EXPECT_EQ(pipelines::ParseLoopClosureOptions("min_overlap=0.8").min_overlap, 0.8);
}

}  // namespace
}  // namespace omnilrf
