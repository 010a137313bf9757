// Shared fixture of Tables 5.1/5.2 and Figs. 5.4/5.8 (thesis §5.2.1): how many of 100 scans
// returned each beam of a stationary LRF — the LMS-100 in the Ming-Da 2F hall with two glass
// windows, the URG-04LX in the glass-free NCSLab. A table and its figure measure the very same
// 100 scans (RunStationary seeds by setup).
#pragma once

#include <array>
#include <string>

#include "experiments/io/result_table.h"
#include "experiments/tables/experiment.h"

namespace omnilrf::experiments::tables::acceptance {

constexpr int kScans = 100;  // the thesis' "100 pieces of data"

struct AcceptanceSetup {
  std::string scene;
  std::string sensor;
};

inline const AcceptanceSetup kGlassHall{"ming-da-2f", "lms100"};
inline const AcceptanceSetup kLab{"ncslab", "urg04lx"};

// The thesis' table: rows "0", "1-99", "100" with beam counts and shares.
io::Table ThesisAcceptance(const std::string& beams_label, std::array<int, 3> counts,
                           std::array<double, 3> shares);

// Tables 5.1/5.2: the beam counts per returns class of the setup's 100 scans.
io::ResultTable AcceptanceResult(const AcceptanceSetup& setup, const RunContext& context);

// Figs. 5.4/5.8: returns per beam angle, as a table and the figure `<id>-acceptance.png`.
io::ResultTable AcceptancePerAngle(const std::string& id, const AcceptanceSetup& setup,
                                   const RunContext& context, const std::string& title);

}  // namespace omnilrf::experiments::tables::acceptance
