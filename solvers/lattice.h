// The pose lattice of the exhaustive correlative search (Olson 2009, "Real-time correlative scan
// matching", ICRA, §III): headings every `angular_step` and translations every field cell in the
// window around a start pose, scored with nearest-node lookups on a coarse field
// (Objective::EvaluateLattice). Declared once so that `correlative` (every pose) and `bnb`
// (branch and bound, the same poses) search exactly the same lattice.
#pragma once

#include <cstddef>
#include <span>

#include <string>

#include "models/core/option_schema.h"
#include "models/core/pose2.h"
#include "solvers/objective.h"
#include "solvers/scan_matcher.h"
#include "solvers/search_window.h"

namespace omnilrf::solvers {

// What a lattice search is configured by (its keys are the same in every solver that has one).
struct LatticeOptions {
  // The lattice's box around the guess (a MatchProblem's own window replaces it).
  SearchWindow window;
  // The coarse field (cell = translation step; 10 cm keeps the true pose within 5 cm of a
  // lattice node; truncation wide enough that a lattice pose 5 cm / 1° off still scores well)
  // and the source points scored on the lattice (evenly strided).
  SearchField field = {.resolution_meters = 0.1, .truncation_meters = 0.5, .max_points = 90};
  // Heading step: at 1.5° a point 4 m away moves 10 cm, one cell.
  double angular_step_degrees = 1.5;

  template <typename Visitor>
  void Visit(Visitor& v) {
    window.Visit(v);
    field.Visit(v);
    v({"angular_step_deg", "angular_step"}, angular_step_degrees, "deg", "lattice heading step",
      core::GreaterThan(0.0));
  }
  // The rules across keys (the lattice needs its own field: the shared one would make the step 0
  // or the lattice huge); throws core::InvalidOptions naming `solver` and the key.
  void Validate(const std::string& solver) const;
};

struct Lattice {
  core::Pose2 start;
  double step_xy_meters = 0.1;    // the lattice field's cell
  int half_cells = 0;             // translations −half … +half cells per axis
  double step_theta_radians = 0;  // heading step
  int half_headings = 0;          // headings −half … +half steps

  int side() const { return 2 * half_cells + 1; }
  int headings() const { return 2 * half_headings + 1; }
  size_t per_heading() const { return static_cast<size_t>(side()) * side(); }
  size_t size() const { return per_heading() * static_cast<size_t>(headings()); }
  // Flat index of heading k, row j, column i (0-based: k ∈ [0, headings), i, j ∈ [0, side)),
  // the order EvaluateLattice writes one heading's costs in.
  size_t Index(int k, int j, int i) const {
    return static_cast<size_t>(k) * per_heading() + static_cast<size_t>(j) * side() +
           static_cast<size_t>(i);
  }
  // The centre pose of heading k (translation offset 0).
  core::Pose2 HeadingCentre(int k) const;
  core::Pose2 PoseAt(size_t index) const;
};

// The lattice's objective: `field`'s coarse field (nearest lookups) on at most
// `field.max_points` evenly strided source points, counted in the problem's total.
Objective MakeLatticeObjective(const MatchProblem& problem, const SearchField& field);
// The lattice of `window` around `start` on `objective`'s field (whose cell, possibly coarsened
// to fit max_cells, is the translation step), every `angular_step_degrees` in heading.
Lattice MakeLattice(const Objective& objective, const SearchWindow& window,
                    double angular_step_degrees, const core::Pose2& start);
// Every lattice pose's cost, in Lattice::Index order (Objective::EvaluateLattice per heading).
void EvaluateWholeLattice(const Objective& objective, const Lattice& lattice,
                          std::span<double> costs);

}  // namespace omnilrf::solvers
