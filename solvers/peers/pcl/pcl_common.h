// What the PCL adapters (pcl:icp, pcl:icp-nl, pcl:gicp, pcl:ndt2d) share, written against PCL's
// class templates without including PCL (PCL is included by the adapters' .cc files only, which
// the omnilrf_peers_pcl target compiles as one unit). The scans become pcl::PointCloud<PointXYZ>
// at z = 0, the way PCL's 2D users feed a laser scan to its 3D registration.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <type_traits>

#include "models/core/option_schema.h"
#include "solvers/peers/peer_common.h"
#include "solvers/scan_matcher.h"

namespace omnilrf::solvers::peers {

template <typename Cloud>
typename Cloud::Ptr CloudOf(std::span<const Eigen::Vector2d> points) {
  typename Cloud::Ptr cloud(new Cloud);
  cloud->reserve(points.size());
  for (const Eigen::Vector2d& p : points) {
    cloud->push_back(
        typename Cloud::PointType(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.0f));
  }
  return cloud;
}

// A PCL registration whose iteration count can be read (PCL keeps it in nr_iterations_).
template <typename Registration>
class CountedRegistration : public Registration {
 public:
  int iterations() const { return this->nr_iterations_; }
};

// Aligns from `start` and reads back the final transformation, PCL's iterations and its
// converged flag; the caller adds the termination reason from the registration's own status.
template <typename Registration>
SearchOutcome RunRegistration(CountedRegistration<Registration>& registration,
                              const core::Pose2& start) {
  std::remove_cvref_t<decltype(*registration.getInputSource())> aligned;
  registration.align(aligned, PoseToMatrix<float>(start));
  SearchOutcome outcome;
  outcome.pose = PoseFromMatrix(registration.getFinalTransformation());
  outcome.iterations = registration.iterations();
  outcome.converged = registration.hasConverged();
  return outcome;
}

// For the registrations with only PCL's converged flag (GICP, NDT 2D), which PCL sets both when a
// step is below the epsilons and when the iterations run out (a failed neighbour search or
// optimisation, or no score improvement, leaves it false): the termination and the message, and
// one pairing pass counted per iteration.
inline void ReadConvergedFlag(const MatchProblem& problem, int maximum_iterations,
                              const std::string& what, SearchOutcome* outcome) {
  CountPasses(problem, std::max(1, outcome->iterations));
  if (!outcome->converged) {
    outcome->termination = TerminationReason::kSolverFailure;
  } else if (outcome->iterations >= maximum_iterations) {
    outcome->termination = TerminationReason::kMaxIterations;
  } else {
    outcome->termination = TerminationReason::kConverged;
  }
  outcome->message = what + (outcome->converged ? " converged" : " stopped unconverged") +
                     " after " + std::to_string(outcome->iterations) + " iterations";
}

// The options IterativeClosestPoint and IterativeClosestPointNonLinear share: PCL's setter names
// in snake case, PCL's defaults (pcl::Registration and pcl::IterativeClosestPoint constructors).
struct IcpRegistrationOptions {
  int maximum_iterations = 10;
  // PCL's default is no gate at all (sqrt of the largest double).
  double max_correspondence_distance_meters = std::sqrt(std::numeric_limits<double>::max());
  // Converged when the squared translation of an iteration is below (0: never by this test).
  double transformation_epsilon_m2 = 0.0;
  // Converged when the cosine of an iteration's rotation is above (0: 1 - transformation_epsilon).
  double transformation_rotation_epsilon = 0.0;
  // Converged when the relative change of the mean squared error is below (PCL: -DBL_MAX, never).
  double euclidean_fitness_epsilon = -std::numeric_limits<double>::max();
  bool use_reciprocal_correspondences = false;
  int ransac_iterations = 0;  // PCL's RANSAC rejection of pairs, off by default
  double ransac_outlier_rejection_threshold_meters = 0.05;

  template <typename Visitor>
  void Visit(Visitor& v) {
    v("maximum_iterations", maximum_iterations, "iterations", "PCL setMaximumIterations",
      core::AtLeast(1));
    v("max_correspondence_distance_m", max_correspondence_distance_meters, "m",
      "PCL setMaxCorrespondenceDistance (default: no gate)", core::GreaterThan(0.0));
    v("transformation_epsilon_m2", transformation_epsilon_m2, "m^2",
      "PCL setTransformationEpsilon: converged when the squared step is below", core::AtLeast(0.0));
    v("transformation_rotation_epsilon", transformation_rotation_epsilon, "cos",
      "PCL setTransformationRotationEpsilon: converged when cos(step rotation) is above",
      core::InRange(0.0, 1.0));
    v("euclidean_fitness_epsilon", euclidean_fitness_epsilon, "",
      "PCL setEuclideanFitnessEpsilon: converged when the relative MSE change is below");
    v("use_reciprocal_correspondences", use_reciprocal_correspondences, "",
      "PCL setUseReciprocalCorrespondences");
    v("ransac_iterations", ransac_iterations, "iterations",
      "PCL setRANSACIterations (0: no RANSAC pair rejection)", core::AtLeast(0));
    v("ransac_outlier_rejection_threshold_m", ransac_outlier_rejection_threshold_meters, "m",
      "PCL setRANSACOutlierRejectionThreshold", core::GreaterThan(0.0));
  }
  // One pairing pass per iteration.
  SolverBudget Budget() const {
    return {.max_iterations = maximum_iterations, .max_evaluations = maximum_iterations};
  }
};

// Defined in pcl_common.cc (these need PCL):
// "PCL 1.13.0".
std::string PclVersion();
// Silences PCL's console (library code does not print; the outcome carries the status).
void QuietPcl();
// Aligns with IterativeClosestPoint (non_linear = false) or IterativeClosestPointNonLinear and
// reports DefaultConvergenceCriteria's state.
SearchOutcome AlignWithPclIcp(const MatchProblem& problem, const core::Pose2& start,
                              const IcpRegistrationOptions& options, bool non_linear);

// The options of pcl:icp (kNonLinear false) and pcl:icp-nl: the same PCL options, another step.
template <bool kNonLinear>
struct PclIcpFamilyOptions {
  static constexpr const char* kName = kNonLinear ? "pcl:icp-nl" : "pcl:icp";
  IcpRegistrationOptions icp;

  template <typename Visitor>
  void Visit(Visitor& v) {
    icp.Visit(v);
  }
  void Validate() const { core::CheckRules(*this, kName); }
  SolverBudget Budget() const { return icp.Budget(); }
};

template <bool kNonLinear>
SearchOutcome Align(const MatchProblem& problem, const core::Pose2& start,
                    const PclIcpFamilyOptions<kNonLinear>& options) {
  return AlignWithPclIcp(problem, start, options.icp, kNonLinear);
}

}  // namespace omnilrf::solvers::peers
