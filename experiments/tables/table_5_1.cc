// Table 5.1 (thesis §5.2.1): acceptance rate of the LMS-100 in the Ming-Da 2F glass hall.
#include "experiments/tables/acceptance_common.h"
#include "experiments/tables/registry_entries.h"

namespace omnilrf::experiments::tables {

Experiment Table51() {
  return {
      "table-5.1", "Acceptance rate of the LMS-100 in the Ming-Da 2F glass hall",
      [](const RunContext& context) {
        io::ResultTable r = acceptance::AcceptanceResult(acceptance::kGlassHall, context);
        r.thesis = acceptance::ThesisAcceptance("angles (of 361)", {12, 4, 345}, {3.3, 1.1, 95.6});
        r.thesis_source = "thesis Table 5.1";
        r.notes = {
            "Simulated: 100 scans of the LMS-100 (361 beams, 180° at 0.5°) at 0.60 m in the "
            "ming-da-2f scene; a beam counts as returned when its range is finite and within "
            "[range_min, range_max].",
            "Lost beams come from the physics of the model, not from a target: glass returns "
            "only near normal incidence or at short range (low diffuse reflectance, a narrow "
            "specular lobe), otherwise the beam passes to whatever lies behind, which is often "
            "beyond the 20 m range; beams near the detection threshold return intermittently "
            "through per-shot signal fluctuation."};
        return r;
      }};
}

}  // namespace omnilrf::experiments::tables
