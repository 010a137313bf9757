// filter-people (thesis §4.3.4): the crowded corridor with and without the detected pedestrians
// left out of scan matching and of the static map, for each solver family, end to end
// (experiments/pipelines/robot.h).
#include "experiments/tables/pedestrian_tables.h"
#include "experiments/tables/registry_entries.h"

namespace omnilrf::experiments::tables {
namespace {

// One solver per family: local point-to-line, the thesis' global PSO hybrid on the distance
// field, the exhaustive lattice.
const std::vector<std::string>& Families() {
  static const std::vector<std::string> families = {"icp-line", "pso+field-lm", "correlative"};
  return families;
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
      const pipelines::RobotRun& run = pedestrian::CachedCrowdedRun(context, solver, filter);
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
      "at some frame and away (0.1 m) from every cell a beam of the scene's structure hit at "
      "the true pose — a wall a walker brushed past is the wall's — over all its occupied "
      "cells. Dynamic map: precision = this frame's "
      "dynamic end cells within 0.2 m of a walker's body; recall = walkers in view (<= 8 m, >= 3 "
      "beams) with a dynamic end cell within 0.3 m, over all frames."};
  r.config = {
      {"scenario", "crowded"}, {"solvers", Families()}, {"frames", context.quick ? 30 : 126}};
  return r;
}

}  // namespace

Experiment FilterPeople() {
  return {"filter-people",
          "Pedestrians left out of matching and mapping (§4.3.4), crowded corridor, per solver",
          RunFilterPeople, /*cost_seconds=*/120};
}

}  // namespace omnilrf::experiments::tables
