// pedestrian-ablation: what each part of the pedestrian pipeline adds (laser only, + head test,
// + colour tracker, + Kalman fusion), with the hard extra case of two people dressed alike.
// The shared cases, pipeline and counting: pedestrian_tables.h.
#include "experiments/tables/pedestrian_tables.h"
#include "experiments/tables/registry_entries.h"

namespace omnilrf::experiments::tables {
namespace {

io::ResultTable RunAblation(const RunContext& context) {
  struct Row {
    const char* name;
    pipelines::PedestrianPipelineOptions options;
  };
  std::vector<Row> rows;
  pipelines::PedestrianPipelineOptions o;
  o.track_confirmation = false;
  o.image_confirmation = false;
  o.colour_tracker = false;
  o.tracker.fuse_laser_tracks = true;
  rows.push_back({"laser only (candidates + Kalman track)", o});
  o.image_confirmation = true;
  o.confirmation = people::ImageConfirmationOptions::Thesis();
  rows.push_back({"+ head test, thesis skin ranges on raw pixels", o});
  o.confirmation = {};
  rows.push_back({"+ head and skin test", o});
  o.colour_tracker = true;
  o.tracker.fuse_laser_tracks = false;
  rows.push_back({"+ colour tracker (thesis §4.4)", o});
  o.tracker.fuse_laser_tracks = true;
  rows.push_back({"+ Kalman fusion", o});
  o.track_confirmation = true;
  rows.push_back({"+ confirmation kept by the candidate's laser track (default)", o});

  io::ResultTable r;
  r.table.columns = {"case",        "pipeline",    "detection ACC (%)",     "tracking ACC (%)",
                     "tracking FP", "tracking FN", "mean head diameter (m)"};
  const std::vector<std::string> names = {"case-1", "case-2-1", "case-2-2", "case-2-1-alike"};
  size_t done = 0;
  for (const auto& name : names) {
    for (const auto& row : rows) {
      const pedestrian::CaseRun run = pedestrian::RunCase(context, name, row.options);
      r.table.AddRow({pedestrian::CaseLabel(name), std::string(row.name),
                      100.0 * run.result.detection.Accuracy(),
                      100.0 * run.result.tracking.Accuracy(), run.result.tracking.fp,
                      run.result.tracking.fn, pedestrian::MeanHeadDiameter(run.result)});
      context.progress(static_cast<double>(++done) /
                       static_cast<double>(names.size() * rows.size()));
    }
    r.seeds.push_back(pipelines::PedestrianCaseByName(name, context.seed).seed);
  }
  r.config = pedestrian::PipelineConfig();
  r.notes = {pedestrian::kSimulationNote, pedestrian::kCountingNote,
             "The thesis' skin ranges (Cb 111-170, Cr 115-195, Eq. 4.17-4.18) contain the "
             "neutral point Cb = Cr = 128, so on the raw (darkened) pixels walls, pillars and "
             "the floor pass as skin; the default normalises each pixel's brightness and uses "
             "Cb 77-127, Cr 145-173 with a surround test (people/image_confirmation.h).",
             "laser only: every laser candidate is a detection and the target is its laser "
             "track (re-taken by the nearest detection when lost); + head and skin test: the "
             "image confirmation filters the candidates; + colour tracker: the thesis' database "
             "of Y/Cb/Cr/LBP histograms with Bhattacharyya thresholds and a spatial gate, no "
             "laser track; + Kalman fusion: the colour database gated by a constant-velocity "
             "laser track per person (people/target_tracker.h)."};
  return r;
}

}  // namespace

Experiment PedestrianAblation() {
  return {
      "pedestrian-ablation",
      "Pedestrian pipeline ablation: laser only, + head test, + colour tracker, + Kalman fusion",
      RunAblation, /*cost_seconds=*/70};
}

}  // namespace omnilrf::experiments::tables
