#include "solvers/peers/pcl/pcl_common.h"

#include <pcl/console/print.h>
#include <pcl/pcl_config.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/default_convergence_criteria.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/icp_nl.h>

namespace omnilrf::solvers::peers {
namespace {

using PclCloud = pcl::PointCloud<pcl::PointXYZ>;
using Criteria = pcl::registration::DefaultConvergenceCriteria<float>;

// DefaultConvergenceCriteria's state as a termination reason, and its name for the message.
TerminationReason IcpTermination(Criteria::ConvergenceState state, const char** name) {
  switch (state) {
    case Criteria::CONVERGENCE_CRITERIA_ITERATIONS:
      *name = "CONVERGENCE_CRITERIA_ITERATIONS";
      return TerminationReason::kMaxIterations;
    case Criteria::CONVERGENCE_CRITERIA_TRANSFORM:
      *name = "CONVERGENCE_CRITERIA_TRANSFORM";
      return TerminationReason::kConverged;
    case Criteria::CONVERGENCE_CRITERIA_ABS_MSE:
      *name = "CONVERGENCE_CRITERIA_ABS_MSE";
      return TerminationReason::kConverged;
    case Criteria::CONVERGENCE_CRITERIA_REL_MSE:
      *name = "CONVERGENCE_CRITERIA_REL_MSE";
      return TerminationReason::kConverged;
    case Criteria::CONVERGENCE_CRITERIA_NO_CORRESPONDENCES:
      *name = "CONVERGENCE_CRITERIA_NO_CORRESPONDENCES";
      return TerminationReason::kNoCorrespondences;
    case Criteria::CONVERGENCE_CRITERIA_FAILURE_AFTER_MAX_ITERATIONS:
      *name = "CONVERGENCE_CRITERIA_FAILURE_AFTER_MAX_ITERATIONS";
      return TerminationReason::kMaxIterations;
    case Criteria::CONVERGENCE_CRITERIA_NOT_CONVERGED:
      break;
  }
  *name = "CONVERGENCE_CRITERIA_NOT_CONVERGED";
  return TerminationReason::kSolverFailure;
}

template <typename Registration>
SearchOutcome RunIcp(const MatchProblem& problem, const core::Pose2& start,
                     const IcpRegistrationOptions& options) {
  QuietPcl();
  CountedRegistration<Registration> icp;
  icp.setInputSource(CloudOf<PclCloud>(problem.source()));
  icp.setInputTarget(CloudOf<PclCloud>(problem.reference()));
  icp.setMaximumIterations(options.maximum_iterations);
  icp.setMaxCorrespondenceDistance(options.max_correspondence_distance_meters);
  icp.setTransformationEpsilon(options.transformation_epsilon_m2);
  icp.setTransformationRotationEpsilon(options.transformation_rotation_epsilon);
  icp.setEuclideanFitnessEpsilon(options.euclidean_fitness_epsilon);
  icp.setUseReciprocalCorrespondences(options.use_reciprocal_correspondences);
  icp.setRANSACIterations(options.ransac_iterations);
  icp.setRANSACOutlierRejectionThreshold(options.ransac_outlier_rejection_threshold_meters);
  SearchOutcome outcome = RunRegistration(icp, start);
  const char* state = "";
  outcome.termination = IcpTermination(icp.getConvergeCriteria()->getConvergenceState(), &state);
  // The pass that found too few pairs ends the loop before PCL counts it as an iteration.
  CountPasses(problem, outcome.iterations +
                           (outcome.termination == TerminationReason::kNoCorrespondences ? 1 : 0));
  outcome.message = std::string("PCL ") + state + (outcome.converged ? ", converged" : "") +
                    " after " + std::to_string(outcome.iterations) + " iterations";
  return outcome;
}

}  // namespace

std::string PclVersion() { return std::string("PCL ") + PCL_VERSION_PRETTY; }

void QuietPcl() { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); }

SearchOutcome AlignWithPclIcp(const MatchProblem& problem, const core::Pose2& start,
                              const IcpRegistrationOptions& options, bool non_linear) {
  return non_linear ? RunIcp<pcl::IterativeClosestPointNonLinear<pcl::PointXYZ, pcl::PointXYZ>>(
                          problem, start, options)
                    : RunIcp<pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ>>(
                          problem, start, options);
}

}  // namespace omnilrf::solvers::peers
