// Fig. 5.6 (thesis §5.2.1): the LMS-100's Eq. 5.2 error against distance for 100…650 samples.
#include "experiments/tables/lrf_error_figure.h"
#include "experiments/tables/registry_entries.h"

namespace omnilrf::experiments::tables {

Experiment Fig56() {
  return {"fig-5.6", "LMS-100: Eq. 5.2 error against distance for 100…650 samples",
          [](const RunContext& context) {
            io::ResultTable r = lrf_error::ErrorAgainstDistance(
                {"fig-5.6", "lms100", lrf_error::Range(0.5, 5.0, 0.5),
                 "Fig. 5.6: LMS-100 error against distance"},
                context);
            r.notes.push_back(
                "Thesis (Fig. 5.6, text): the maximum error is about 2 % near 4.5 m and the error "
                "does not obviously change between 100 and 650 samples; Table 5.3 gives a mean "
                "error of 0.81 % and a maximum of 2.33 %. The thesis publishes no table for this "
                "figure, so no thesis column is shown.");
            return r;
          }};
}

}  // namespace omnilrf::experiments::tables
