// Fig. 5.9 (thesis §5.2.1): the URG-04LX's Eq. 5.2 error against distance for 100…650 samples.
#include "experiments/tables/lrf_error_figure.h"
#include "experiments/tables/registry_entries.h"

namespace omnilrf::experiments::tables {

Experiment Fig59() {
  return {"fig-5.9", "URG-04LX: Eq. 5.2 error against distance for 100…650 samples",
          [](const RunContext& context) {
            io::ResultTable r = lrf_error::ErrorAgainstDistance(
                {"fig-5.9", "urg04lx", lrf_error::Range(0.25, 3.75, 0.25),
                 "Fig. 5.9: URG-04LX error against distance"},
                context);
            r.notes.push_back(
                "Thesis (Fig. 5.9, text): \"the regular is not found\", with two peaks close to "
                "0.5 m and 2 m; Table 5.3 gives a mean error of 0.56 % and a maximum of 40.02 %, "
                "the maximum coming from unstable readings at corners (Fig. 5.7 c/d), which a "
                "flat wall does not have — see table-5.3 for the per-beam errors in the NCSLab.");
            return r;
          }};
}

}  // namespace omnilrf::experiments::tables
