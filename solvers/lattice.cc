#include "solvers/lattice.h"

#include <cmath>

#include "models/core/angles.h"
#include "models/core/error.h"

namespace omnilrf::solvers {

void LatticeOptions::Validate(const std::string& solver) const {
  if (!(field.resolution_meters > 0.0)) {
    throw core::InvalidOptions(solver + ": field_resolution_m = " +
                               core::internal::FormatOptionValue(field.resolution_meters) +
                               " m; must be > 0 (the lattice step)");
  }
  if (field.truncation_meters < field.resolution_meters) {
    throw core::InvalidOptions(solver + ": field_truncation_m = " +
                               core::internal::FormatOptionValue(field.truncation_meters) +
                               " m; must be >= field_resolution_m");
  }
  if (window.xy_meters / field.resolution_meters > 200.0) {
    throw core::InvalidOptions(
        solver + ": window_xy_m = " + core::internal::FormatOptionValue(window.xy_meters) +
        " m; must be <= 200 * field_resolution_m");
  }
}

core::Pose2 Lattice::HeadingCentre(int k) const {
  return core::Pose2(start.x(), start.y(),
                     start.theta() + (k - half_headings) * step_theta_radians);
}

core::Pose2 Lattice::PoseAt(size_t index) const {
  const int k = static_cast<int>(index / per_heading());
  const int rest = static_cast<int>(index % per_heading());
  const int j = rest / side(), i = rest % side();
  return core::Pose2(start.x() + (i - half_cells) * step_xy_meters,
                     start.y() + (j - half_cells) * step_xy_meters,
                     start.theta() + (k - half_headings) * step_theta_radians);
}

Objective MakeLatticeObjective(const MatchProblem& problem, const SearchField& field) {
  ObjectiveOptions coarse = problem.objective().options();
  coarse.resolution_meters = field.resolution_meters;
  coarse.truncation_meters = field.truncation_meters;
  coarse.interpolation = Interpolation::kNearest;
  return problem.MakeObjective(coarse, Subsample(problem.source(), field.max_points));
}

Lattice MakeLattice(const Objective& objective, const SearchWindow& window,
                    double angular_step_degrees, const core::Pose2& start) {
  Lattice lattice;
  lattice.start = start;
  lattice.step_xy_meters = objective.field().resolution_meters();
  lattice.half_cells = static_cast<int>(std::ceil(window.xy_meters / lattice.step_xy_meters));
  lattice.step_theta_radians = core::DegreesToRadians(angular_step_degrees);
  lattice.half_headings = static_cast<int>(
      std::ceil(core::DegreesToRadians(window.theta_degrees) / lattice.step_theta_radians));
  return lattice;
}

void EvaluateWholeLattice(const Objective& objective, const Lattice& lattice,
                          std::span<double> costs) {
  if (costs.size() != lattice.size()) {
    throw core::InvalidInput("EvaluateWholeLattice: costs must hold Lattice::size() values");
  }
  for (int k = 0; k < lattice.headings(); ++k) {
    objective.EvaluateLattice(lattice.HeadingCentre(k), lattice.half_cells,
                              costs.subspan(lattice.Index(k, 0, 0), lattice.per_heading()));
  }
}

}  // namespace omnilrf::solvers
