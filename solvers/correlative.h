// Correlative (exhaustive lattice) scan matcher with distance-field refinement: the global
// search of Olson 2009 ("Real-time correlative scan matching", ICRA) and of Cartographer's
// real-time correlative matcher (Hess et al. 2016, §V-A), followed by the local refinement of
// Cartographer's Ceres stage (here FieldLm).
//
// Stage 1: on a coarse field (cell = translation step), every heading of the window at
// `angular_step_degrees` and every translation of the window at one cell are scored with
// nearest-node lookups through Objective::EvaluateLattice (sliding sums over field rows), on at
// most `max_points` evenly strided source points. Stage 2: the `candidates` best lattice poses
// (non-maximum suppressed, so they are distinct basins) are refined with FieldLm; the refined
// pose with the lowest shared objective wins.
// Deterministic. Exhaustive, so it cannot miss a basin wider than the lattice step inside the
// window — the property the local methods lack beyond ~0.5 m / 20°.
#pragma once

#include <memory>
#include <string>

#include "models/core/option_map.h"
#include "solvers/field_lm.h"
#include "solvers/lattice.h"
#include "solvers/scan_matcher.h"

namespace omnilrf::solvers {

struct CorrelativeOptions {
  LatticeOptions lattice;
  int candidates = 4;  // lattice poses refined in stage 2
  // Refinement on the fine field only: the lattice pose is already within a cell.
  FieldLmOptions refine = FieldLmOptions::FineOnly();

  template <typename Visitor>
  void Visit(Visitor& v) {
    lattice.Visit(v);
    v("candidates", candidates, "poses", "lattice poses refined", core::AtLeast(1));
    v({"refine.middle_truncation_m", "refine.middle_truncation"}, refine.middle_truncation_meters,
      "m", "refinement middle stage truncation (0: skip)", core::AtLeast(0.0));
    v("refine.max_iterations_per_stage", refine.max_iterations_per_stage, "iterations",
      "refinement iterations per stage", core::AtLeast(1));
  }
  void Validate() const;
  static CorrelativeOptions Default() { return {}; }
};

class CorrelativeScanMatcher : public ScanMatcher {
 public:
  explicit CorrelativeScanMatcher(
      const CorrelativeOptions& options = CorrelativeOptions::Default());
  std::string name() const override { return "correlative"; }
  SolverBudget budget() const override { return {}; }
  std::optional<SearchWindow> default_window() const override { return options_.lattice.window; }

 protected:
  SearchOutcome DoMatch(const MatchProblem& problem, const core::Pose2& start) override;

 private:
  CorrelativeOptions options_;
};

}  // namespace omnilrf::solvers
