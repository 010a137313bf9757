// table-5.11 (thesis §5.5.3): pedestrian detection ACC (Eq. 5.9) with a newcomer near the target
// (Case I, simulated), and a frame like Fig. 5.37.
// The shared cases, pipeline and counting: pedestrian_tables.h.
#include "experiments/tables/pedestrian_tables.h"
#include "experiments/tables/registry_entries.h"

namespace omnilrf::experiments::tables {
namespace {

io::ResultTable RunTable511(const RunContext& context) {
  std::vector<pedestrian::CaseRun> runs;
  io::ResultTable r = pedestrian::CountsTable(context, {"case-1"}, false, &runs);
  r.thesis = io::Table{{"case", "ACC (%)", "true : false"}, {{"Case I", 74.0, "110 : 37"}}};
  r.thesis_source = "thesis Table 5.11 (§5.5.3)";
  // Fig. 5.37: one frame's boxes with the head test's verdicts.
  const pedestrian::CaseRun& run = runs[0];
  size_t busiest = 0;
  for (size_t k = 0; k < run.result.frames.size(); ++k) {
    if (run.result.frames[k].candidates.size() > run.result.frames[busiest].candidates.size()) {
      busiest = k;
    }
  }
  r.figures = {pedestrian::WriteStrips(context, "table-5.11-fig-5.37.png", run, {busiest})};
  r.figure_captions = {
      "Like Fig. 5.37: the panorama (equalised) of the Case I frame with the "
      "most laser candidates; green = confirmed by the head and skin tests, red "
      "= rejected, yellow = the tracked target (only the boxes are rendered)"};
  return r;
}

}  // namespace

Experiment Table511() {
  return {"table-5.11",
          "Pedestrian detection ACC with a newcomer near the target (Case I, simulated)",
          RunTable511, /*cost_seconds=*/30};
}

}  // namespace omnilrf::experiments::tables
