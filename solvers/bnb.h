// Branch-and-bound correlative scan matcher: the lattice of `correlative` (Olson 2009,
// "Real-time correlative scan matching", ICRA) searched by branch and bound over a stack of
// min-filtered grids — Olson's multi-resolution search (§IV) and the precomputation grids of
// Cartographer's FastCorrelativeScanMatcher2D (Hess et al. 2016, "Real-time loop closure in 2D
// LIDAR SLAM", §V, Algorithm 3) — then the refinement on the fine field (FieldLm).
//
// Per heading, the translations are split into blocks of 2^d × 2^d cells. A block's bound is the
// lattice cost with each point's squared field value replaced by its minimum over the block's
// translations, one lookup per point into level d of a pyramid: level d at node (a, b) holds the
// minimum of F² over [a, a + 2^d) × [b, b + 2^d) (Cartographer's sliding-window precomputation
// grids). Deviations from Hess et al.: the shared cost (mean of squared truncated distances) is
// minimised instead of a probability maximised; the levels, level 0 (F² itself) included, are
// built from the field's tiles only over the region the lattice's blocks read (the rotated
// source's bounding box plus the window), where Cartographer's cost a whole map per level, so
// preparing them follows the source, not the reference's extent; and the search is best-first
// (smallest bound first) rather than depth-first.
//
// Exact: bounds are summed in the same order and precision as the lattice costs
// (Objective::EvaluateLattice) and float addition is monotone, so no bound exceeds a cost it
// bounds; the search returns the lattice's best pose, ties to the lowest lattice index, as an
// exhaustive scan would (tests/solvers/solvers_real_data_test.cc checks it on the intel pairs).
// Deterministic. One instance is not thread-safe.
#pragma once

#include <cstdint>
#include <string>

#include "models/core/option_map.h"
#include "solvers/field_lm.h"
#include "solvers/lattice.h"
#include "solvers/scan_matcher.h"

namespace omnilrf::solvers {

struct BnbOptions {
  // `correlative`'s lattice by default, so that both search the same poses.
  LatticeOptions lattice;
  // Pyramid levels: the coarsest blocks are 2^depth cells wide, so the default window's 25 cells
  // (1.2 m at 0.1 m each side) start as 2 × 2 blocks of 16. Measured on the intel pairs: depth 5
  // bounds fewer blocks but preparing its level costs more than that saves; 3 bounds twice as many.
  int depth = 4;
  // Refinement on the fine field after the lattice (off when a later stage refines, as in
  // bnb+field-lm).
  bool refine_on_field = true;
  FieldLmOptions refine = FieldLmOptions::FineOnly();

  template <typename Visitor>
  void Visit(Visitor& v) {
    lattice.Visit(v);
    v("depth", depth, "levels", "pyramid levels (coarsest block: 2^depth cells)",
      core::InRange(1, 16));
    v("refine", refine_on_field, "", "refine the lattice pose on the fine field");
    v("refine.max_iterations_per_stage", refine.max_iterations_per_stage, "iterations",
      "refinement iterations", core::AtLeast(1));
  }
  void Validate() const;
  static BnbOptions Default() { return {}; }
  // As a hybrid's first stage: the lattice alone, the later stage refines.
  static BnbOptions Global() { return {.refine_on_field = false}; }
};

// The best pose of `lattice` scored on `objective` (Objective::EvaluateLattice's costs), found by
// branch and bound on a pyramid of `depth` levels; counts its bounds and poses in `objective`.
struct LatticeSearch {
  size_t index = 0;  // Lattice::Index of the best pose
  double cost = 0.0;
  std::int64_t bounds = 0;  // blocks bounded
  std::int64_t poses = 0;   // lattice poses scored exactly
};
LatticeSearch BranchAndBoundLattice(const Objective& objective, const Lattice& lattice, int depth);

class BnbScanMatcher : public ScanMatcher {
 public:
  explicit BnbScanMatcher(const BnbOptions& options = BnbOptions::Default());
  std::string name() const override { return "bnb"; }
  SolverBudget budget() const override;
  std::optional<SearchWindow> default_window() const override { return options_.lattice.window; }

 protected:
  SearchOutcome DoMatch(const MatchProblem& problem, const core::Pose2& start) override;

 private:
  BnbOptions options_;
};

}  // namespace omnilrf::solvers
