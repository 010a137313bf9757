// table-5.14 (thesis §5.6.2): target tracking ACC with pillar occlusion (Cases II-1, II-2,
// simulated), and frames like Figs. 5.40/5.41.
// The shared cases, pipeline and counting: pedestrian_tables.h.
#include "experiments/tables/pedestrian_tables.h"
#include "experiments/tables/registry_entries.h"

namespace omnilrf::experiments::tables {
namespace {

io::ResultTable RunTable514(const RunContext& context) {
  std::vector<pedestrian::CaseRun> runs;
  io::ResultTable r = pedestrian::CountsTable(context, {"case-2-1", "case-2-2"}, true, &runs);
  r.thesis = io::Table{{"case", "ACC (%)", "true : false"},
                       {{"Case II-1", 48.0, "29 : 32"}, {"Case II-2", 53.0, "41 : 36"}}};
  r.thesis_source = "thesis Table 5.14 (§5.6.2)";
  const pedestrian::CaseRun& a = runs[0];
  const pedestrian::CaseRun& b = runs[1];
  r.figures = {
      pedestrian::WriteStrips(context, "table-5.14-fig-5.40.png", a, pedestrian::TrueFrames(a, 3)),
      pedestrian::WriteStrips(context, "table-5.14-fig-5.41.png", b, pedestrian::TrueFrames(b, 3))};
  r.figure_captions = {"Like Fig. 5.40: Case II-1 frames with the target (yellow) tracked",
                       "Like Fig. 5.41: Case II-2 frames with the target (yellow) tracked"};
  return r;
}

}  // namespace

Experiment Table514() {
  return {"table-5.14", "Target tracking ACC with pillar occlusion (Cases II-1, II-2, simulated)",
          RunTable514};
}

}  // namespace omnilrf::experiments::tables
