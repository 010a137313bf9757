// MRPT's CICP (mrpt::slam::CICP, MRPT 2.5) behind ScanMatcher: the options of
// CICP::TConfigParams that matter for 2D matching, under MRPT's own names (snake case, unit
// suffixed) with MRPT's defaults, shared by mrpt:icp-classic (icpClassic: Martinez et al. 2006,
// "Mobile robot motion estimation by 2D scan matching with genetic and iterative closest point
// algorithms", J. Field Robotics 23(1)) and mrpt:icp-lm (icpLevenbergMarquardt). No MRPT type
// here: MRPT is included by module/cicp_module.cc only, built as a module that AlignWithCicp
// loads on first use — libmrpt-slam pulls in MRPT's vision and OpenCV's video stack, whose
// loading and static initialisers cost a quarter of a CPU second in every process that links them
// (every test, every `omnilrf` run), not only in those that match with MRPT.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <numbers>
#include <span>
#include <string>

#include "models/core/option_schema.h"
#include "solvers/scan_matcher.h"

namespace omnilrf::solvers::peers {

struct CicpOptions {
  // Termination (TConfigParams::maxIterations, minAbsStep_trans, minAbsStep_rot).
  int max_iterations = 40;
  double min_abs_step_trans_meters = 1e-6;
  double min_abs_step_rot_radians = 1e-6;
  // Correspondence gates: a pair is kept within thresholdDist + thresholdAng · range; both shrink
  // by ALFA each time the iteration settles, until thresholdDist < smallestThresholdDist.
  double threshold_dist_meters = 0.75;
  double threshold_ang_radians = 0.15 * std::numbers::pi / 180.0;
  double alfa = 0.5;
  double smallest_threshold_dist_meters = 0.1;
  bool only_unique_robust = false;
  // Pair only every k-th source point (MRPT's speed-up; 1 = every point).
  int corresponding_points_decimation = 5;
  // The covariance MRPT computes after converging (part of its default cost per match).
  bool skip_cov_calculation = false;
  bool use_kernel = true;
  double kernel_rho_meters = 0.07;
  // icpLevenbergMarquardt only.
  double axy_aprox_derivatives_meters = 0.05;
  double lm_initial_lambda = 1e-4;

  template <typename Visitor>
  void VisitCommon(Visitor& v) {
    v("max_iterations", max_iterations, "iterations", "MRPT maxIterations", core::AtLeast(1));
    v("min_abs_step_trans_m", min_abs_step_trans_meters, "m",
      "MRPT minAbsStep_trans: stop when the step is below (and the rotation's)",
      core::AtLeast(0.0));
    v("min_abs_step_rot_rad", min_abs_step_rot_radians, "rad", "MRPT minAbsStep_rot",
      core::AtLeast(0.0));
    v("threshold_dist_m", threshold_dist_meters, "m",
      "MRPT thresholdDist: initial correspondence gate", core::GreaterThan(0.0));
    v("threshold_ang_rad", threshold_ang_radians, "rad",
      "MRPT thresholdAng: gate growth per metre of range", core::AtLeast(0.0));
    v("alfa", alfa, "", "MRPT ALFA: gate scale once the iteration settles",
      core::InOpenRange(0.0, 1.0));
    v("smallest_threshold_dist_m", smallest_threshold_dist_meters, "m",
      "MRPT smallestThresholdDist: stop once the gate is below", core::GreaterThan(0.0));
    v("only_unique_robust", only_unique_robust, "",
      "MRPT onlyUniqueRobust: keep only the closest pair per reference point");
    v("corresponding_points_decimation", corresponding_points_decimation, "points",
      "MRPT corresponding_points_decimation: pair every k-th source point", core::AtLeast(1));
    v("skip_cov_calculation", skip_cov_calculation, "",
      "MRPT skip_cov_calculation: skip the covariance after converging");
    v("use_kernel", use_kernel, "", "MRPT use_kernel: Cauchy kernel on pair distances");
    v("kernel_rho_m", kernel_rho_meters, "m", "MRPT kernel_rho", core::GreaterThan(0.0));
  }
  template <typename Visitor>
  void VisitLevenbergMarquardt(Visitor& v) {
    v("axy_aprox_derivatives_m", axy_aprox_derivatives_meters, "m",
      "MRPT Axy_aprox_derivatives: step of the numerical Jacobian", core::GreaterThan(0.0));
    v("lm_initial_lambda", lm_initial_lambda, "", "MRPT LM_initial_lambda", core::GreaterThan(0.0));
  }
  // One pairing pass per iteration.
  SolverBudget Budget() const {
    return {.max_iterations = max_iterations, .max_evaluations = max_iterations};
  }
};

enum class CicpAlgorithm { kClassic, kLevenbergMarquardt };

// What the module computes (module/cicp_module.cc): CICP's pose, iteration count and goodness, or
// the error MRPT threw.
struct CicpRun {
  core::Pose2 pose;
  int iterations = 0;
  double goodness = 0.0;
  bool failed = false;
  std::string error;
};
// The module's entry point, looked up by this C name.
using CicpRunFunction = void (*)(std::span<const Eigen::Vector2d> reference,
                                 std::span<const Eigen::Vector2d> source, const core::Pose2& start,
                                 const CicpOptions& options, CicpAlgorithm algorithm, CicpRun* run);
inline constexpr const char* kCicpRunSymbol = "omnilrf_peers_mrpt_run_cicp";

// Runs CICP::Align(reference map, source map, start) with the scans as CSimplePointsMap (z = 0)
// and reads back the pose, MRPT's iteration count and its goodness.
SearchOutcome AlignWithCicp(const MatchProblem& problem, const core::Pose2& start,
                            const CicpOptions& options, CicpAlgorithm algorithm);

// "MRPT 2.5.8" (the version found at configure time).
std::string MrptVersion();

}  // namespace omnilrf::solvers::peers
