// Levenberg–Marquardt on the distance field, coarse to fine: the local refinement of
// Cartographer's Ceres scan matcher (Hess et al. 2016, §IV: residuals are interpolated field
// values at the transformed points), written out for 3 parameters so that it costs microseconds
// rather than a general solver's set-up. Residuals r_i = min(d(T p_i), τ), Huber-weighted
// (Huber 1964) so that a few unmatched points do not pull the pose; the damping follows
// Marquardt 1963 (λ·diag(JᵀWJ)), and a step is kept only if the robust cost decreases.
// Stages run from a wide field (large truncation: a wide basin) to the shared fine field
// (accuracy), the multi-resolution idea of Olson 2009 applied to a local method.
// Local, deterministic. Used alone (`field-lm`) and as the last stage of the global solvers.
#pragma once

#include <memory>
#include <string>

#include "models/core/option_map.h"
#include "solvers/scan_matcher.h"

namespace omnilrf::solvers {

struct FieldLmOptions {
  // Iterations per stage. Near the optimum LM converges in 3–6 steps; 25 allows for the coarse
  // stage walking 0.5 m.
  int max_iterations_per_stage = 25;
  // Coarse stage(s): truncation 0 disables a stage. The coarse field makes the basin as wide as
  // its truncation; its cell must be coarse enough to prepare quickly.
  double coarse_truncation_meters = 1.0;
  double coarse_resolution_meters = 0.1;
  double middle_truncation_meters = 0.5;
  double middle_resolution_meters = 0.05;
  // Huber threshold as a fraction of each stage's truncation.
  double huber_fraction = 0.5;
  double initial_damping = 1e-3;  // Marquardt's λ (relative to diag(JᵀWJ))
  // Stop a stage when a step moves less than both.
  double translation_tolerance_meters = 1e-5;
  double rotation_tolerance_radians = 1e-5;

  template <typename Visitor>
  void Visit(Visitor& v) {
    v("max_iterations_per_stage", max_iterations_per_stage, "iterations", "per field stage",
      core::AtLeast(1));
    v({"coarse_truncation_m", "coarse_truncation"}, coarse_truncation_meters, "m",
      "first stage truncation (0: skip)", core::AtLeast(0.0));
    v({"coarse_resolution_m", "coarse_resolution"}, coarse_resolution_meters, "m",
      "first stage cell size", core::GreaterThan(0.0));
    v({"middle_truncation_m", "middle_truncation"}, middle_truncation_meters, "m",
      "second stage truncation (0: skip)", core::AtLeast(0.0));
    v({"middle_resolution_m", "middle_resolution"}, middle_resolution_meters, "m",
      "second stage cell size", core::GreaterThan(0.0));
    v("huber_fraction", huber_fraction, "", "Huber threshold / stage truncation",
      core::GreaterThan(0.0));
    v("initial_damping", initial_damping, "", "Marquardt lambda at the start",
      core::GreaterThan(0.0));
    v({"translation_tolerance_m", "translation_tolerance"}, translation_tolerance_meters, "m",
      "stage ends: step below", core::AtLeast(0.0));
    v({"rotation_tolerance_rad", "rotation_tolerance"}, rotation_tolerance_radians, "rad",
      "stage ends: step below", core::AtLeast(0.0));
  }
  void Validate() const;
  static FieldLmOptions Default() { return {}; }
  // Only the shared field: a refinement from a pose already within a few centimetres.
  static FieldLmOptions FineOnly() {
    return {.coarse_truncation_meters = 0.0, .middle_truncation_meters = 0.0};
  }
};

// Runs the stages of `options` from `start`; the last stage is always `problem.objective()`.
SearchOutcome RefineOnField(const MatchProblem& problem, const core::Pose2& start,
                            const FieldLmOptions& options, std::span<const Eigen::Vector2d> points);
// One LM stage on `objective`.
SearchOutcome RefineOnObjective(const Objective& objective, const core::Pose2& start,
                                const FieldLmOptions& options);

class FieldLmScanMatcher : public ScanMatcher {
 public:
  explicit FieldLmScanMatcher(const FieldLmOptions& options = FieldLmOptions::Default());
  std::string name() const override { return "field-lm"; }
  SolverBudget budget() const override;

 protected:
  SearchOutcome DoMatch(const MatchProblem& problem, const core::Pose2& start) override;

 private:
  FieldLmOptions options_;
};

}  // namespace omnilrf::solvers
