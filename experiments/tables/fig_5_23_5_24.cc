// fig-5.23-5.24 (thesis §5.3.3): the static and dynamic maps of the crowded walk, end to end
// (experiments/pipelines/robot.h), with and without the detected pedestrians filtered (§4.3.4).
#include <filesystem>

#include "experiments/figures/plot.h"
#include "experiments/tables/pedestrian_tables.h"
#include "experiments/tables/registry_entries.h"

namespace omnilrf::experiments::tables {
namespace {

namespace fs = std::filesystem;

io::ResultTable RunFig523(const RunContext& context) {
  io::ResultTable r;
  r.table.columns = {"people filtered", "walker cells in the static map (%)",
                     "dynamic map precision (%)", "dynamic map recall (%)",
                     "localisation mean error (m)"};
  for (const bool filter : {false, true}) {
    const pipelines::RobotRun& run =
        pedestrian::CachedCrowdedRun(context, pipelines::RobotOptions{}.solver, filter);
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

Experiment Fig523() {
  return {"fig-5.23-5.24", "Static and dynamic maps of a walk with people (crowded corridor)",
          RunFig523};
}

}  // namespace omnilrf::experiments::tables
