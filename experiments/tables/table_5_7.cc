// Table 5.7 (thesis §5.4): localisation error on the circle path (Eq. 5.5/5.6); the methods
// and the table: localization_paths.h.
#include "experiments/tables/localization_paths.h"
#include "experiments/tables/registry_entries.h"

namespace omnilrf::experiments::tables {

Experiment Table57() {
  return {"table-5.7", "Localisation error on the circle path (Eq. 5.5/5.6)",
          [](const RunContext& context) {
            io::ResultTable r = localization_paths::PathTable(
                "table-5.7", world::ScenarioPathKind::kCircle, context,
                localization_paths::ThesisTable(0.0788, 0.0017, 0.0288, 0.0003, 0.0553, 0.0012));
            r.thesis_source = "thesis Table 5.7";
            return r;
          }};
}

}  // namespace omnilrf::experiments::tables
