// Fig. 5.8 (thesis §5.2.1): acceptance per beam angle of the URG-04LX in the NCSLab.
#include "experiments/tables/acceptance_common.h"
#include "experiments/tables/registry_entries.h"

namespace omnilrf::experiments::tables {

Experiment Fig58() {
  return {"fig-5.8", "Acceptance per beam angle, URG-04LX in the NCSLab (Table 5.2)",
          [](const RunContext& context) {
            io::ResultTable r =
                acceptance::AcceptancePerAngle("fig-5.8", acceptance::kLab, context,
                                               "Fig. 5.8: URG-04LX acceptance per angle, NCSLab");
            r.notes = {
                "The thesis shows this only as a plot (Fig. 5.8, \"the acceptance is about "
                "50 %\"); its summary is Table 5.2."};
            return r;
          }};
}

}  // namespace omnilrf::experiments::tables
