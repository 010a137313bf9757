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
#include "solvers/scan_matcher.h"

namespace omnilrf::solvers {

struct CorrelativeOptions {
  double window_xy_meters = 1.2;       // half-width; covers the 1.0 m basin cells with margin
  double window_theta_degrees = 50.0;  // half-width; covers the 45° cells with margin
  // Translation step = coarse cell. 10 cm keeps the true pose within 5 cm of a lattice node.
  double resolution_meters = 0.1;
  // Coarse-field truncation: wide enough that a lattice pose 5 cm / 1° off still scores well.
  double truncation_meters = 0.5;
  // Heading step: at 1.5° a point 4 m away moves 10 cm, one cell.
  double angular_step_degrees = 1.5;
  int max_points = 90;  // source points scored in stage 1 (evenly strided)
  int candidates = 4;   // lattice poses refined in stage 2
  // Refinement on the fine field only: the lattice pose is already within a cell.
  FieldLmOptions refine = FieldLmOptions::FineOnly();

  template <typename Visitor>
  void Visit(Visitor& v) {
    v("window_xy", window_xy_meters, "m", "half-width of the x/y search window");
    v("window_theta", window_theta_degrees, "deg", "half-width of the heading window");
    v("resolution", resolution_meters, "m", "lattice translation step = coarse cell");
    v("truncation", truncation_meters, "m", "coarse field truncation");
    v("angular_step", angular_step_degrees, "deg", "lattice heading step");
    v("max_points", max_points, "points", "source points scored on the lattice");
    v("candidates", candidates, "poses", "lattice poses refined");
    v("refine.middle_truncation", refine.middle_truncation_meters, "m",
      "refinement middle stage truncation (0: skip)");
    v("refine.max_iterations_per_stage", refine.max_iterations_per_stage, "iterations",
      "refinement iterations per stage");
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

 protected:
  SearchOutcome DoMatch(const MatchProblem& problem, const core::Pose2& start) override;

 private:
  CorrelativeOptions options_;
};

std::unique_ptr<ScanMatcher> MakeCorrelativeMatcher(core::OptionMap* options,
                                                    const std::string& prefix);

}  // namespace omnilrf::solvers
