// Point-to-line ICP scan matcher (Censi 2008, "An ICP variant using a point-to-line metric",
// ICRA; the PLICP of CSM). Each source point, moved by the current pose, is paired with the
// nearest reference point j (kd-tree) and the closer of its scan neighbours j±1, and the error is
// its distance to the line through them. The step minimises Σ w_i (n_iᵀ (R p_i + t − q_i))²
// exactly over (t, cos θ, sin θ) on cos² + sin² = 1: t is eliminated in closed form, leaving a
// quadratic on the unit circle whose Lagrange condition is Censi's quartic; we solve it as the
// equivalent monotone secular equation (bisection), which has the same root.
// Pairs beyond a gate or whose segment spans a depth discontinuity are dropped, then the worst
// are trimmed. Local method; deterministic.
#pragma once

#include <memory>
#include <string>

#include "models/core/option_map.h"
#include "solvers/scan_matcher.h"

namespace omnilrf::solvers {

struct IcpLineOptions {
  int max_iterations = 40;  // PLICP converges quadratically near the solution: 5–15 are typical
  // Gate on the distance to the nearest reference point (see IcpPointOptions).
  double max_correspondence_distance_meters = 1.0;
  // Neighbouring reference points farther apart than this do not form a line (a depth jump).
  double max_segment_length_meters = 0.5;
  double trim_fraction = 0.85;  // fraction of pairs kept, smallest point-to-line error first
  int min_correspondences = 6;
  double translation_tolerance_meters = 1e-4;
  double rotation_tolerance_radians = 1e-4;

  template <typename Visitor>
  void Visit(Visitor& v) {
    v("max_iterations", max_iterations, "iterations", "iteration budget");
    v("max_correspondence_distance", max_correspondence_distance_meters, "m",
      "gate on the nearest reference point");
    v("max_segment_length", max_segment_length_meters, "m",
      "neighbours farther apart do not form a line");
    v("trim_fraction", trim_fraction, "", "fraction of the best pairs kept");
    v("min_correspondences", min_correspondences, "pairs", "fewer pairs end the search");
    v("translation_tolerance", translation_tolerance_meters, "m", "convergence: step below");
    v("rotation_tolerance", rotation_tolerance_radians, "rad", "convergence: step below");
  }
  void Validate() const;
  static IcpLineOptions Default() { return {}; }
};

class IcpLineScanMatcher : public ScanMatcher {
 public:
  explicit IcpLineScanMatcher(const IcpLineOptions& options = IcpLineOptions::Default());
  std::string name() const override { return "icp-line"; }
  SolverBudget budget() const override { return {.max_iterations = options_.max_iterations}; }

 protected:
  SearchOutcome DoMatch(const MatchProblem& problem, const core::Pose2& start) override;

 private:
  IcpLineOptions options_;
};

std::unique_ptr<ScanMatcher> MakeIcpLineMatcher(core::OptionMap* options,
                                                const std::string& prefix);

// The exact minimiser of Σ (a_iᵀ x − b_i)² over x = (tx, ty, c, s) with c² + s² = 1, given
// M = Σ a aᵀ and g = Σ b a; t is regularised towards `t_prior` with weight `t_regulariser`
// (keeps a corridor's free direction where it was). Returns false if the system is singular.
bool SolvePointToLineStep(const Eigen::Matrix4d& m, const Eigen::Vector4d& g,
                          const Eigen::Vector2d& t_prior, double t_regulariser, core::Pose2* pose);

}  // namespace omnilrf::solvers
