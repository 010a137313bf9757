// Point-to-point ICP scan matcher (Besl & McKay 1992, "A method for registration of 3-D shapes";
// closed-form 2D step of Arun, Huang & Blostein 1987), with trimming (Chetverikov et al. 2002,
// "The trimmed iterative closest point algorithm"): each iteration pairs every transformed source
// point with its nearest reference point (kd-tree, KdTree2) within a gate, keeps the
// `trim_fraction` closest pairs and solves the rigid motion in closed form.
// Local method: it converges to the nearest minimum of the point-pair cost, which differs from
// the shared Objective (the returned cost is still the shared one). Deterministic.
#pragma once

#include <memory>
#include <string>

#include "models/core/option_map.h"
#include "solvers/scan_matcher.h"

namespace omnilrf::solvers {

struct IcpPointOptions {
  int max_iterations = 50;  // iterations; ICP from 0.3 m / 10° needs 10–30
  // Pairs farther apart than this are not correspondences: wide enough for the 0.3–0.5 m
  // initial errors a local method can hope to fix, narrow enough to reject most wrong pairs.
  double max_correspondence_distance_meters = 1.0;
  // Fraction of the pairs kept (closest first); 0.9 drops unmatched structure and dynamic
  // objects without starving the fit (Chetverikov's trimmed ICP).
  double trim_fraction = 0.9;
  int min_correspondences = 6;  // below this the fit is not trusted
  // Stop when one iteration moves less than both tolerances.
  double translation_tolerance_meters = 1e-4;
  double rotation_tolerance_radians = 1e-4;

  template <typename Visitor>
  void Visit(Visitor& v) {
    v("max_iterations", max_iterations, "iterations", "iteration budget");
    v("max_correspondence_distance", max_correspondence_distance_meters, "m",
      "gate on point pairs");
    v("trim_fraction", trim_fraction, "", "fraction of the closest pairs kept");
    v("min_correspondences", min_correspondences, "pairs", "fewer pairs end the search");
    v("translation_tolerance", translation_tolerance_meters, "m", "convergence: step below");
    v("rotation_tolerance", rotation_tolerance_radians, "rad", "convergence: step below");
  }
  void Validate() const;
  static IcpPointOptions Default() { return {}; }
};

class IcpPointScanMatcher : public ScanMatcher {
 public:
  explicit IcpPointScanMatcher(const IcpPointOptions& options = IcpPointOptions::Default());
  std::string name() const override { return "icp-point"; }
  SolverBudget budget() const override { return {.max_iterations = options_.max_iterations}; }

 protected:
  SearchOutcome DoMatch(const MatchProblem& problem, const core::Pose2& start) override;

 private:
  IcpPointOptions options_;
};

std::unique_ptr<ScanMatcher> MakeIcpPointMatcher(core::OptionMap* options,
                                                 const std::string& prefix);

}  // namespace omnilrf::solvers
