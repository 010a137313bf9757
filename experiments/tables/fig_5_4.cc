// Fig. 5.4 (thesis §5.2.1): acceptance per beam angle of the LMS-100 in the glass hall.
#include "experiments/tables/acceptance_common.h"
#include "experiments/tables/registry_entries.h"

namespace omnilrf::experiments::tables {

Experiment Fig54() {
  return {
      "fig-5.4", "Acceptance per beam angle, LMS-100 in the glass hall (Table 5.1)",
      [](const RunContext& context) {
        io::ResultTable r =
            acceptance::AcceptancePerAngle("fig-5.4", acceptance::kGlassHall, context,
                                           "Fig. 5.4: LMS-100 acceptance per angle, glass hall");
        r.notes = {"The thesis shows this only as a plot (Fig. 5.4); its summary is Table 5.1."};
        return r;
      }};
}

}  // namespace omnilrf::experiments::tables
