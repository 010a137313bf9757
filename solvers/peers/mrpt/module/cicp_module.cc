// The only code linked against MRPT (see ../cicp.h): CICP on the scans as CSimplePointsMap.
#include <mrpt/maps/CSimplePointsMap.h>
#include <mrpt/poses/CPose2D.h>
#include <mrpt/poses/CPosePDF.h>
#include <mrpt/slam/CICP.h>

#include <exception>

#include "solvers/peers/mrpt/cicp.h"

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
}  // namespace omnilrf::solvers::peers

extern "C" void omnilrf_peers_mrpt_run_cicp(std::span<const Eigen::Vector2d> reference_points,
                                            std::span<const Eigen::Vector2d> source_points,
                                            const omnilrf::core::Pose2& start,
                                            const omnilrf::solvers::peers::CicpOptions& options,
                                            omnilrf::solvers::peers::CicpAlgorithm algorithm,
                                            omnilrf::solvers::peers::CicpRun* run) {
  using omnilrf::solvers::peers::CicpAlgorithm;
  mrpt::maps::CSimplePointsMap reference, source;
  omnilrf::solvers::peers::FillMap(reference_points, &reference);
  omnilrf::solvers::peers::FillMap(source_points, &source);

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

  run->pose = start;
  mrpt::slam::CICP::TReturnInfo info;
  try {
    const mrpt::poses::CPosePDF::Ptr pdf = icp.Align(
        &reference, &source, mrpt::poses::CPose2D(start.x(), start.y(), start.theta()), info);
    const mrpt::poses::CPose2D pose = pdf->getMeanVal();
    run->pose = omnilrf::core::Pose2(pose.x(), pose.y(), pose.phi());
  } catch (const std::exception& e) {
    // The first line only (MRPT's messages carry a call stack).
    const std::string what = e.what();
    run->failed = true;
    run->error = what.substr(0, what.find('\n'));
  }
  run->iterations = static_cast<int>(info.nIterations);
  run->goodness = info.goodness;
}
