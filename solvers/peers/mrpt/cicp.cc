#include "solvers/peers/mrpt/cicp.h"

#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPosePDF.h>
#include <mrpt/slam/CICP.h>
#include <mrpt/version.h>

#include <algorithm>
#include <exception>

#include "solvers/peers/peer_common.h"

namespace omnilrf::solvers::peers {
namespace {

// The scan as MRPT's 2D point map, in the map's own float storage.
void FillMap(std::span<const Eigen::Vector2d> points, mrpt::maps::CSimplePointsMap* map) {
  map->reserve(points.size());
  for (const Eigen::Vector2d& p : points) {
    map->insertPoint(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0f);
  }
}

}  // namespace

std::string MrptVersion() {
  return "MRPT " + std::to_string((MRPT_VERSION >> 8) & 0xF) + "." +
         std::to_string((MRPT_VERSION >> 4) & 0xF) + "." + std::to_string(MRPT_VERSION & 0xF);
}

SearchOutcome AlignWithCicp(const MatchProblem& problem, const core::Pose2& start,
                            const CicpOptions& options, CicpAlgorithm algorithm) {
  mrpt::maps::CSimplePointsMap reference, source;
  FillMap(problem.reference(), &reference);
  FillMap(problem.source(), &source);

  mrpt::slam::CICP icp;
  icp.setMinLoggingLevel(mrpt::system::LVL_ERROR);
  mrpt::slam::CICP::TConfigParams& o = icp.options;
  o.ICP_algorithm = algorithm == CicpAlgorithm::kClassic ? mrpt::slam::icpClassic
                                                         : mrpt::slam::icpLevenbergMarquardt;
  o.maxIterations = static_cast<unsigned int>(options.max_iterations);
  o.minAbsStep_trans = options.min_abs_step_trans_meters;
  o.minAbsStep_rot = options.min_abs_step_rot_radians;
  o.thresholdDist = options.threshold_dist_meters;
  o.thresholdAng = options.threshold_ang_radians;
  o.ALFA = options.alfa;
  o.smallestThresholdDist = options.smallest_threshold_dist_meters;
  o.onlyUniqueRobust = options.only_unique_robust;
  o.corresponding_points_decimation =
      static_cast<std::uint32_t>(options.corresponding_points_decimation);
  o.skip_cov_calculation = options.skip_cov_calculation;
  o.use_kernel = options.use_kernel;
  o.kernel_rho = options.kernel_rho_meters;
  o.Axy_aprox_derivatives = options.axy_aprox_derivatives_meters;
  o.LM_initial_lambda = options.lm_initial_lambda;

  SearchOutcome outcome;
  outcome.pose = start;
  mrpt::slam::CICP::TReturnInfo info;
  try {
    const mrpt::poses::CPosePDF::Ptr pdf = icp.Align(
        &reference, &source, mrpt::poses::CPose2D(start.x(), start.y(), start.theta()), info);
    const mrpt::poses::CPose2D pose = pdf->getMeanVal();
    outcome.pose = core::Pose2(pose.x(), pose.y(), pose.phi());
  } catch (const std::exception& e) {
    // The first line only (MRPT's messages carry a call stack).
    const std::string what = e.what();
    outcome.termination = TerminationReason::kSolverFailure;
    outcome.message = "MRPT CICP: " + what.substr(0, what.find('\n'));
    CountPasses(problem, 1);
    return outcome;
  }
  // MRPT stops early when its gate has shrunk below smallestThresholdDist or the step is below
  // minAbsStep (converged), else at maxIterations; goodness 0 means no pair was found. A run that
  // ends in its first pass reports 0 iterations, so at least one pass is counted.
  outcome.iterations = static_cast<int>(info.nIterations);
  CountPasses(problem, std::max(1, outcome.iterations));
  if (info.goodness <= 0.0) {
    outcome.termination = TerminationReason::kNoCorrespondences;
  } else if (outcome.iterations < options.max_iterations) {
    outcome.converged = true;
    outcome.termination = TerminationReason::kConverged;
  } else {
    outcome.termination = TerminationReason::kMaxIterations;
  }
  outcome.message = "MRPT CICP: " + std::to_string(info.nIterations) + " iterations, goodness " +
                    std::to_string(info.goodness);
  return outcome;
}

}  // namespace omnilrf::solvers::peers
