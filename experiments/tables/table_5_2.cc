// Table 5.2 (thesis §5.2.1): acceptance rate of the URG-04LX in the NCSLab.
#include "experiments/tables/acceptance_common.h"
#include "experiments/tables/registry_entries.h"

namespace omnilrf::experiments::tables {

Experiment Table52() {
  return {"table-5.2", "Acceptance rate of the URG-04LX in the NCSLab",
          [](const RunContext& context) {
            io::ResultTable r = acceptance::AcceptanceResult(acceptance::kLab, context);
            r.thesis =
                acceptance::ThesisAcceptance("angles (of 682)", {253, 55, 374}, {37.1, 8.1, 54.8});
            r.thesis_source = "thesis Table 5.2";
            r.notes = {
                "Simulated: 100 scans of the URG-04LX (682 beams at 360°/1024 ≈ 0.352°, 240°) at "
                "0.60 m in the ncslab scene.",
                "Thesis discrepancy: the header of Table 5.2 says \"361 angle\", but its counts "
                "253 + 55 + 374 = 682 are the URG-04LX's real beam count over 240°, and its shares "
                "are fractions of 682; the thesis' resolution 0.36° is the rounded 0.352°.",
                "Never-returned beams point at walls beyond the URG's 4 m range; intermittent ones "
                "are mixed pixels at corners and edges (the URG's unstable readings, thesis Fig. "
                "5.7 c/d) and surfaces close to the range limit."};
            return r;
          }};
}

}  // namespace omnilrf::experiments::tables
