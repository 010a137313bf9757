// Least squares on the distance field with Ceres Solver (Agarwal, Mierle et al., Ceres 2.1),
// the refinement stage of Cartographer's 2D matcher (Hess et al. 2016, §IV) without its
// translation/rotation priors: one residual block per source point, r_i = d(T p_i) (the
// objective's interpolation, bilinear by default), a robust loss on each — the residuals and their
// analytic Jacobian computed for all points at once per evaluation point (Objective::Residuals),
// Levenberg–Marquardt with a dense QR solver. An optional coarse stage on a wider field comes first
// (see FieldLm). Ceres types stay in the .cc. Local, deterministic.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "models/core/option_map.h"
#include "solvers/scan_matcher.h"

namespace omnilrf::solvers {

enum class RobustLoss { kNone, kHuber, kCauchy };
const char* ToString(RobustLoss loss);
bool FromString(std::string_view text, RobustLoss* loss);
std::string KnownValues(RobustLoss);

struct CeresOptions {
  int max_iterations = 25;  // per stage; LM needs 5–15 from within a basin
  RobustLoss loss = RobustLoss::kHuber;
  // Huber/Cauchy scale: residuals above ~10 cm are treated as outliers-in-the-making.
  double loss_scale_meters = 0.1;
  // Ceres' function_tolerance (relative cost change) — stops when improvements are noise.
  double function_tolerance = 1e-8;
  double parameter_tolerance = 1e-8;
  // Coarse first stage: truncation (0: none) and cell of its field (see FieldLmOptions).
  double coarse_truncation_meters = 1.0;
  double coarse_resolution_meters = 0.1;

  template <typename Visitor>
  void Visit(Visitor& v) {
    v("max_iterations", max_iterations, "iterations", "Ceres iterations per stage",
      core::AtLeast(1));
    v("loss", loss, "", "none | huber | cauchy");
    v({"loss_scale_m", "loss_scale"}, loss_scale_meters, "m", "robust loss scale",
      core::GreaterThan(0.0));
    v("function_tolerance", function_tolerance, "", "relative cost change to stop",
      core::AtLeast(0.0));
    v("parameter_tolerance", parameter_tolerance, "", "relative step to stop", core::AtLeast(0.0));
    v({"coarse_truncation_m", "coarse_truncation"}, coarse_truncation_meters, "m",
      "coarse stage truncation (0: none)", core::AtLeast(0.0));
    v({"coarse_resolution_m", "coarse_resolution"}, coarse_resolution_meters, "m",
      "coarse stage cell size", core::GreaterThan(0.0));
  }
  void Validate() const;
  static CeresOptions Default() { return {}; }
  // As the refinement after a global stage: the fine field only.
  static CeresOptions Refinement() { return {.coarse_truncation_meters = 0.0}; }
};

class CeresScanMatcher : public ScanMatcher {
 public:
  explicit CeresScanMatcher(const CeresOptions& options = CeresOptions::Default());
  std::string name() const override { return "ceres"; }
  SolverBudget budget() const override {
    return {.max_iterations = 2 * (options_.max_iterations + 1)};
  }

 protected:
  SearchOutcome DoMatch(const MatchProblem& problem, const core::Pose2& start) override;

 private:
  CeresOptions options_;
};

}  // namespace omnilrf::solvers
