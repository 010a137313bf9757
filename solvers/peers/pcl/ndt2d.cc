// pcl:ndt2d — PCL's pcl::NormalDistributionsTransform2D (Biber & Straßer 2003, "The normal
// distributions transform: a new approach to laser scan matching", IROS), PCL's defaults: a
// 20 m × 20 m grid of 1 m cells centred on the reference sensor, Newton steps of full length,
// 10 iterations.
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/ndt_2d.h>

#include "solvers/peers/pcl/pcl_common.h"
#include "solvers/registry.h"

namespace omnilrf::solvers {
namespace peers {

struct PclNdt2dOptions {
  static constexpr const char* kName = "pcl:ndt2d";
  int maximum_iterations = 10;
  double transformation_epsilon_m2 = 0.0;
  double transformation_rotation_epsilon = 0.0;
  double grid_centre_x_meters = 0.0;
  double grid_centre_y_meters = 0.0;
  double grid_step_x_meters = 1.0;
  double grid_step_y_meters = 1.0;
  double grid_extent_x_meters = 20.0;
  double grid_extent_y_meters = 20.0;
  double optimization_step_size = 1.0;

  template <typename Visitor>
  void Visit(Visitor& v) {
    v("maximum_iterations", maximum_iterations, "iterations", "PCL setMaximumIterations",
      core::AtLeast(1));
    v("transformation_epsilon_m2", transformation_epsilon_m2, "m^2",
      "PCL setTransformationEpsilon: converged when the squared step is below (0: off)",
      core::AtLeast(0.0));
    v("transformation_rotation_epsilon", transformation_rotation_epsilon, "cos",
      "PCL setTransformationRotationEpsilon: converged when cos(step rotation) is above (0: off)",
      core::InRange(0.0, 1.0));
    v("grid_centre_x_m", grid_centre_x_meters, "m", "PCL setGridCentre x (reference frame)");
    v("grid_centre_y_m", grid_centre_y_meters, "m", "PCL setGridCentre y");
    v("grid_step_x_m", grid_step_x_meters, "m", "PCL setGridStep x: cell size",
      core::GreaterThan(0.0));
    v("grid_step_y_m", grid_step_y_meters, "m", "PCL setGridStep y", core::GreaterThan(0.0));
    v("grid_extent_x_m", grid_extent_x_meters, "m", "PCL setGridExtent x: grid size",
      core::GreaterThan(0.0));
    v("grid_extent_y_m", grid_extent_y_meters, "m", "PCL setGridExtent y", core::GreaterThan(0.0));
    v("optimization_step_size", optimization_step_size, "",
      "PCL setOptimizationStepSize: Newton step scale for x, y and theta (1: plain Newton)",
      core::InHalfOpenRange(0.0, 1.0));
  }
  void Validate() const { core::CheckRules(*this, kName); }
  // One pass of the source over the grid per iteration.
  SolverBudget Budget() const {
    return {.max_iterations = maximum_iterations, .max_evaluations = maximum_iterations};
  }
};

SearchOutcome Align(const MatchProblem& problem, const core::Pose2& start,
                    const PclNdt2dOptions& options) {
  using Cloud = pcl::PointCloud<pcl::PointXYZ>;
  QuietPcl();
  CountedRegistration<pcl::NormalDistributionsTransform2D<pcl::PointXYZ, pcl::PointXYZ>> ndt;
  ndt.setInputSource(CloudOf<Cloud>(problem.source()));
  ndt.setInputTarget(CloudOf<Cloud>(problem.reference()));
  ndt.setMaximumIterations(options.maximum_iterations);
  ndt.setTransformationEpsilon(options.transformation_epsilon_m2);
  ndt.setTransformationRotationEpsilon(options.transformation_rotation_epsilon);
  ndt.setGridCentre(Eigen::Vector2f(static_cast<float>(options.grid_centre_x_meters),
                                    static_cast<float>(options.grid_centre_y_meters)));
  ndt.setGridStep(Eigen::Vector2f(static_cast<float>(options.grid_step_x_meters),
                                  static_cast<float>(options.grid_step_y_meters)));
  ndt.setGridExtent(Eigen::Vector2f(static_cast<float>(options.grid_extent_x_meters),
                                    static_cast<float>(options.grid_extent_y_meters)));
  ndt.setOptimizationStepSize(options.optimization_step_size);
  SearchOutcome outcome = RunRegistration(ndt, start);
  ReadConvergedFlag(problem, options.maximum_iterations, "PCL NDT 2D", &outcome);
  return outcome;
}

}  // namespace peers

SolverEntry PclNdt2dSolver() {
  SolverEntry entry =
      SolverEntryFor<peers::PeerScanMatcher<peers::PclNdt2dOptions>, peers::PclNdt2dOptions>(
          peers::PclNdt2dOptions::kName,
          "[" + peers::PclVersion() + "] pcl::NormalDistributionsTransform2D on a grid (local)");
  const char* why =
      "PCL's NDT 2D with its defaults (1 m cells, full Newton steps, 10 iterations) does not "
      "recover small offsets on these scenes: its Newton steps leave the basin (issue 17: at best "
      "0.07 grid average on intel over nine settings)";
  entry.not_applicable = {{"RecoversAKnownOffsetInARoom", why},
                          {"RecoversAnOffsetFromANoisyScan", why}};
  return entry;
}

}  // namespace omnilrf::solvers
