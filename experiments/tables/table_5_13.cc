// table-5.13 (thesis §5.6.2): target tracking ACC with a newcomer near the target (Case I,
// simulated), and frames like Fig. 5.39.
// The shared cases, pipeline and counting: pedestrian_tables.h.
#include "experiments/tables/pedestrian_tables.h"
#include "experiments/tables/registry_entries.h"

namespace omnilrf::experiments::tables {
namespace {

io::ResultTable RunTable513(const RunContext& context) {
  std::vector<pedestrian::CaseRun> runs;
  io::ResultTable r = pedestrian::CountsTable(context, {"case-1"}, true, &runs);
  r.thesis = io::Table{{"case", "ACC (%)", "true : false"}, {{"Case I", 73.0, "84 : 31"}}};
  r.thesis_source = "thesis Table 5.13 (§5.6.2)";
  const pedestrian::CaseRun& run = runs[0];
  r.figures = {pedestrian::WriteStrips(context, "table-5.13-fig-5.39.png", run,
                                       pedestrian::TrueFrames(run, 5))};
  r.figure_captions = {"Like Fig. 5.39: Case I frames with the target (yellow) tracked"};
  return r;
}

}  // namespace

Experiment Table513() {
  return {"table-5.13", "Target tracking ACC with a newcomer near the target (Case I, simulated)",
          RunTable513};
}

}  // namespace omnilrf::experiments::tables
