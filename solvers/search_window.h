// What a global search explores and scores on, declared once for every solver that has one
// (pagmo2's problem::get_bounds(): the problem owns its bounds). A MatchProblem holds the window
// (ScanMatcher::set_search_window lets a caller such as a localiser size it per match; otherwise
// the solver's own option); PSO, NLopt and the correlative lattice read it from there. The search
// field says on which distance field and how many source points the search is scored.
#pragma once

#include <array>

#include "models/core/option_schema.h"
#include "models/core/pose2.h"
#include "solvers/objective.h"

namespace omnilrf::solvers {

struct SearchWindow {
  // Half-widths around the initial guess: 1.2 m and 50° cover the basin protocol's 1.0 m and 45°
  // cells with a margin.
  double xy_meters = 1.2;
  double theta_degrees = 50.0;

  template <typename Visitor>
  void Visit(Visitor& v) {
    v({"window_xy_m", "window_xy"}, xy_meters, "m", "half-width of the x/y search window",
      core::AtLeast(0.0));
    v({"window_theta_deg", "window_theta"}, theta_degrees, "deg",
      "half-width of the heading search window", core::InRange(0.0, 180.0));
  }
  bool operator==(const SearchWindow&) const = default;

  // The box [lower, upper] in (x m, y m, θ rad) around `centre`.
  std::array<double, 3> Lower(const core::Pose2& centre) const;
  std::array<double, 3> Upper(const core::Pose2& centre) const;
};

struct SearchField {
  // The search's own field: 0 uses the shared objective's value; typically coarse and wide
  // (ObjectiveOptions::Coarse()) so a global search sees a basin from far away.
  double resolution_meters = 0.0;
  double truncation_meters = 0.0;
  // Score on at most this many source points (evenly strided; 0 = all).
  int max_points = 0;

  template <typename Visitor>
  void Visit(Visitor& v) {
    v({"field_resolution_m", "field_resolution"}, resolution_meters, "m",
      "search field cell size (0: the shared field's)", core::AtLeast(0.0));
    v({"field_truncation_m", "field_truncation"}, truncation_meters, "m",
      "search field truncation (0: the shared field's)", core::AtLeast(0.0));
    v("max_points", max_points, "points", "source points the search scores (0: all)",
      core::AtLeast(0));
  }

  // The field options of the search over the shared ones (truncation at least one cell).
  ObjectiveOptions FieldOptions(const ObjectiveOptions& shared) const;
};

}  // namespace omnilrf::solvers
