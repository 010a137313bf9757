// filter-people (thesis §4.3.4): the crowded corridor with and without the detected pedestrians
// left out of scan matching and of the static map, for each solver family, end to end
// (experiments/pipelines/robot.h); and fig-5.23-5.24: the static and dynamic maps of that walk.
#include <filesystem>

#include "experiments/figures/plot.h"
#include "experiments/tables/pedestrian_tables.h"
#include "experiments/tables/registry_entries.h"

namespace omnilrf::experiments::tables {
namespace {

namespace fs = std::filesystem;

// One solver per family: local point-to-line, local on the distance field, the thesis' global
// PSO hybrid, the exhaustive lattice.
const std::vector<std::string>& Families() {
  static const std::vector<std::string> families = {"icp-line", "field-lm", "pso+field-lm",
                                                    "correlative"};
  return families;
}

pipelines::RobotRun RunCrowded(const RunContext& context, const std::string& solver,
                               bool filter) {
  pipelines::RobotOptions options;
  options.solver = solver;
  options.filter_people = filter;
  options.full_images = false;
  options.max_frames = context.quick ? pedestrian::kQuickFrames : 0;
  const auto c = pipelines::PedestrianCaseByName("crowded", context.seed);
  // The truth rig: this experiment is about matching and mapping; the calibrated rig's part is
  // in table-5.11 … table-5.14.
  return pipelines::RunRobot(c, pipelines::PedestrianRig(), options);
}

io::ResultTable RunFilterPeople(const RunContext& context) {
  io::ResultTable r;
  r.table.columns = {"solver",
                     "people filtered",
                     "localisation mean error (m)",
                     "localisation max error (m)",
                     "walker cells in the static map (%)",
                     "dynamic map precision (%)",
                     "dynamic map recall (%)",
                     "tracking ACC (%)",
                     "time per frame (ms)"};
  r.timing_columns = {"time per frame (ms)"};
  size_t done = 0;
  for (const std::string& solver : Families()) {
    for (const bool filter : {true, false}) {
      const pipelines::RobotRun run = RunCrowded(context, solver, filter);
      r.table.AddRow({solver, std::string(filter ? "yes" : "no"), run.localisation.mean_meters,
                      run.localisation.max_meters, 100.0 * run.walker_cell_share(),
                      100.0 * run.dynamic_map.precision(), 100.0 * run.dynamic_map.recall(),
                      100.0 * run.people.tracking.Accuracy(),
                      1e3 * run.pipeline_seconds_per_frame});
      context.progress(static_cast<double>(++done) /
                       (2.0 * static_cast<double>(Families().size())));
    }
  }
  r.seeds = {pipelines::PedestrianCaseByName("crowded", context.seed).seed};
  r.notes = {
      "The crowded corridor (`omnilrf run --scenario crowded`): the robot follows the target "
      "east while eight people cross just ahead of it and two walk west past it. End to end "
      "(estimated pose, slipping odometry, the follow controller on the tracker's estimate), "
      "with the renderer's own rig (the calibrated rig's effect is in table-5.11 ... "
      "table-5.14). 'people filtered': the confirmed pedestrians' beams are left out of "
      "matching and never become static (§4.3.4); without it the plain Wolf & Sukhatme model "
      "and every beam in matching.",
      "Walker cells: the static map's occupied cells (p >= 0.8) within 0.1 m of a walker's body "
      "at some frame, over all its occupied cells. Dynamic map: precision = this frame's "
      "dynamic end cells within 0.2 m of a walker's body; recall = walkers in view (<= 8 m, >= 3 "
      "beams) with a dynamic end cell within 0.3 m, over all frames."};
  r.config = {{"scenario", "crowded"}, {"solvers", Families()}, {"frames", context.quick ? 30 : 126}};
  return r;
}

io::ResultTable RunFig523(const RunContext& context) {
  io::ResultTable r;
  r.table.columns = {"people filtered", "walker cells in the static map (%)",
                     "dynamic map precision (%)", "dynamic map recall (%)",
                     "localisation mean error (m)"};
  for (const bool filter : {false, true}) {
    const pipelines::RobotRun run = RunCrowded(context, pipelines::RobotOptions{}.solver, filter);
    r.table.AddRow({std::string(filter ? "yes" : "no"), 100.0 * run.walker_cell_share(),
                    100.0 * run.dynamic_map.precision(), 100.0 * run.dynamic_map.recall(),
                    run.localisation.mean_meters});
    const std::string tag = filter ? "filtered" : "unfiltered";
    for (const auto& [kind, image] :
         {std::pair{std::string("static"), pipelines::DrawStaticMap(run)},
          std::pair{std::string("dynamic"), pipelines::DrawDynamicMap(run)}}) {
      const std::string file = "fig-5.23-5.24-" + kind + "-" + tag + ".png";
      figures::WritePng((fs::path(context.out_dir) / file).string(), image);
      r.figures.push_back(file);
      r.figure_captions.push_back(
          "Like Fig. 5." + std::string(kind == "static" ? "23" : "24") + ": the " + kind +
          " map of the crowded walk, people " + (filter ? "filtered (§4.3.4)" : "not filtered") +
          "; walkers' true paths light blue, true trajectory green, estimate red" +
          (kind == "dynamic" ? ", cells ever dynamic (p >= 0.8) red" : ""));
    }
    context.progress(filter ? 1.0 : 0.5);
  }
  r.notes = {
      "The static map (Wolf & Sukhatme's complementary model) and the dynamic map (Table 3.2, "
      "Eq. 3.7) of the crowded walk, end to end with the default solver. Unfiltered, a walker "
      "first seen in unknown space - ahead of the robot - is taken as static (the model's known "
      "failure, thesis Fig. 3.5/5.24); filtered, the detector's confirmed pedestrians never "
      "become static and are dynamic."};
  r.seeds = {pipelines::PedestrianCaseByName("crowded", context.seed).seed};
  return r;
}

}  // namespace

Experiment FilterPeople() {
  return {"filter-people",
          "Pedestrians left out of matching and mapping (§4.3.4), crowded corridor, per solver",
          RunFilterPeople};
}

Experiment Fig523() {
  return {"fig-5.23-5.24", "Static and dynamic maps of a walk with people (crowded corridor)",
          RunFig523};
}

}  // namespace omnilrf::experiments::tables
