// table-5.12 (thesis §5.5.3): pedestrian detection ACC (Eq. 5.9) with pillar occlusion (Cases
// II-1, II-2, simulated).
// The shared cases, pipeline and counting: pedestrian_tables.h.
#include "experiments/tables/pedestrian_tables.h"
#include "experiments/tables/registry_entries.h"

namespace omnilrf::experiments::tables {
namespace {

io::ResultTable RunTable512(const RunContext& context) {
  io::ResultTable r = pedestrian::CountsTable(context, {"case-2-1", "case-2-2"}, false);
  r.thesis = io::Table{{"case", "ACC (%)", "true : false"},
                       {{"Case II-1", 58.0, "88 : 35"}, {"Case II-2", 63.0, "85 : 50"}}};
  r.thesis_source = "thesis Table 5.12 (§5.5.3)";
  return r;
}

}  // namespace

Experiment Table512() {
  return {"table-5.12",
          "Pedestrian detection ACC with pillar occlusion (Cases II-1, II-2, simulated)",
          RunTable512, /*cost_seconds=*/70};
}

}  // namespace omnilrf::experiments::tables
