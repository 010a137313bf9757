// Table 5.8 (thesis §5.4): localisation error on the square path (Eq. 5.5/5.6); the methods
// and the table: localization_paths.h.
#include "experiments/tables/localization_paths.h"
#include "experiments/tables/registry_entries.h"

namespace omnilrf::experiments::tables {

Experiment Table58() {
  return {"table-5.8", "Localisation error on the square path (Eq. 5.5/5.6)",
          [](const RunContext& context) {
            io::ResultTable r = localization_paths::PathTable(
                "table-5.8", world::ScenarioPathKind::kSquare, context,
                localization_paths::ThesisTable(0.3814, 0.0656, 0.3652, 0.0718, 0.1053, 0.0038));
            r.thesis_source = "thesis Table 5.8";
            return r;
          }};
}

}  // namespace omnilrf::experiments::tables
