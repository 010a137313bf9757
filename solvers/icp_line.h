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
#include "solvers/icp_loop.h"
#include "solvers/scan_matcher.h"

namespace omnilrf::solvers {

struct IcpLineOptions {
  // PLICP converges quadratically near the solution: 5–15 iterations are typical; the pairs are
  // ranked by their point-to-line error.
  IcpLoopOptions loop = {.max_iterations = 40, .trim_fraction = 0.85};
  // Neighbouring reference points farther apart than this do not form a line (a depth jump).
  double max_segment_length_meters = 0.5;

  template <typename Visitor>
  void Visit(Visitor& v) {
    loop.Visit(v, 3);
    v({"max_segment_length_m", "max_segment_length"}, max_segment_length_meters, "m",
      "neighbours farther apart do not form a line", core::GreaterThan(0.0));
  }
  void Validate() const;
  static IcpLineOptions Default() { return {}; }
};

class IcpLineScanMatcher : public ScanMatcher {
 public:
  explicit IcpLineScanMatcher(const IcpLineOptions& options = IcpLineOptions::Default());
  std::string name() const override { return "icp-line"; }
  SolverBudget budget() const override { return options_.loop.Budget(); }

 protected:
  SearchOutcome DoMatch(const MatchProblem& problem, const core::Pose2& start) override;

 private:
  IcpLineOptions options_;
};

// The exact minimiser of Σ (a_iᵀ x − b_i)² over x = (tx, ty, c, s) with c² + s² = 1, given
// M = Σ a aᵀ and g = Σ b a; t is regularised towards `t_prior` with weight `t_regulariser`
// (keeps a corridor's free direction where it was). Returns false if the system is singular.
bool SolvePointToLineStep(const Eigen::Matrix4d& m, const Eigen::Vector4d& g,
                          const Eigen::Vector2d& t_prior, double t_regulariser, core::Pose2* pose);

}  // namespace omnilrf::solvers
