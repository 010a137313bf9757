#include "solvers/peers/open3d/open3d_registration.h"

#include <omp.h>
#include <open3d/Open3DConfig.h>
#include <open3d/geometry/KDTreeFlann.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/pipelines/registration/GeneralizedICP.h>
#include <open3d/pipelines/registration/Registration.h>
#include <open3d/pipelines/registration/TransformationEstimation.h>
#include <open3d/utility/Logging.h>

#include <exception>
#include <memory>

#include "solvers/peers/peer_common.h"

namespace omnilrf::solvers::peers {
namespace {

namespace registration = open3d::pipelines::registration;

open3d::geometry::PointCloud CloudOf(std::span<const Eigen::Vector2d> points) {
  open3d::geometry::PointCloud cloud;
  cloud.points_.reserve(points.size());
  for (const Eigen::Vector2d& p : points) cloud.points_.emplace_back(p.x(), p.y(), 0.0);
  return cloud;
}

// Scan-plane normals of the `knn` nearest neighbours (Open3D's KDTreeFlann), as Open3D normals.
void SetScanPlaneNormals(int knn, open3d::geometry::PointCloud* cloud) {
  const open3d::geometry::KDTreeFlann tree(*cloud);
  std::vector<int> indices;
  std::vector<double> squared_distances;
  cloud->normals_.resize(cloud->points_.size());
  for (size_t i = 0; i < cloud->points_.size(); ++i) {
    const int found = tree.SearchKNN(cloud->points_[i], knn, indices, squared_distances);
    const Eigen::Vector2d n = ScanPlaneNormal(found, [&](int k) -> Eigen::Vector2d {
      return cloud->points_[static_cast<size_t>(indices[static_cast<size_t>(k)])].head<2>();
    });
    cloud->normals_[i] = Eigen::Vector3d(n.x(), n.y(), 0.0);
  }
}

// An estimation that counts its ComputeTransformation calls: Open3D calls it once per iteration
// and reports no iteration count itself.
template <typename Estimation>
class CountedEstimation : public Estimation {
 public:
  using Estimation::Estimation;
  Eigen::Matrix4d ComputeTransformation(
      const open3d::geometry::PointCloud& source, const open3d::geometry::PointCloud& target,
      const registration::CorrespondenceSet& correspondences) const override {
    ++calls_;
    return Estimation::ComputeTransformation(source, target, correspondences);
  }
  int calls() const { return calls_; }

 private:
  mutable int calls_ = 0;
};

// Runs Open3D on one thread; restores the caller's OpenMP thread count.
class OneThread {
 public:
  OneThread() : threads_(omp_get_max_threads()) { omp_set_num_threads(1); }
  ~OneThread() { omp_set_num_threads(threads_); }
  OneThread(const OneThread&) = delete;
  OneThread& operator=(const OneThread&) = delete;

 private:
  int threads_;
};

}  // namespace

std::string Open3dVersion() { return std::string("Open3D ") + OPEN3D_VERSION; }

SearchOutcome AlignWithOpen3d(const MatchProblem& problem, const core::Pose2& start,
                              const Open3dIcpOptions& options, Open3dMethod method) {
  open3d::utility::SetVerbosityLevel(open3d::utility::VerbosityLevel::Error);
  const OneThread one_thread;
  open3d::geometry::PointCloud source = CloudOf(problem.source());
  open3d::geometry::PointCloud reference = CloudOf(problem.reference());
  const registration::ICPConvergenceCriteria criteria(
      options.relative_fitness, options.relative_rmse_meters, options.max_iteration);
  const Eigen::Matrix4d init = PoseToMatrix<double>(start);
  SearchOutcome outcome;
  outcome.pose = start;
  int iterations = 0;
  try {
    registration::RegistrationResult result;
    if (method == Open3dMethod::kPointToPoint) {
      const CountedEstimation<registration::TransformationEstimationPointToPoint> estimation(
          options.with_scaling);
      result = registration::RegistrationICP(source, reference,
                                             options.max_correspondence_distance_meters, init,
                                             estimation, criteria);
      iterations = estimation.calls();
    } else if (method == Open3dMethod::kPointToPlane) {
      SetScanPlaneNormals(options.normal_knn, &reference);
      const CountedEstimation<registration::TransformationEstimationPointToPlane> estimation;
      result = registration::RegistrationICP(source, reference,
                                             options.max_correspondence_distance_meters, init,
                                             estimation, criteria);
      iterations = estimation.calls();
    } else {
      SetScanPlaneNormals(options.normal_knn, &source);
      SetScanPlaneNormals(options.normal_knn, &reference);
      const CountedEstimation<registration::TransformationEstimationForGeneralizedICP> estimation(
          options.epsilon);
      result = registration::RegistrationGeneralizedICP(source, reference,
                                                        options.max_correspondence_distance_meters,
                                                        init, estimation, criteria);
      iterations = estimation.calls();
    }
    outcome.pose = PoseFromMatrix(result.transformation_);
    outcome.iterations = iterations;
    CountPasses(problem, iterations + 1);
    if (result.correspondence_set_.empty()) {
      outcome.termination = TerminationReason::kNoCorrespondences;
    } else if (iterations < options.max_iteration) {
      outcome.converged = true;
      outcome.termination = TerminationReason::kConverged;
    } else {
      outcome.termination = TerminationReason::kMaxIterations;
    }
    outcome.message = "Open3D: " + std::to_string(iterations) + " iterations, fitness " +
                      std::to_string(result.fitness_) + ", inlier RMSE " +
                      std::to_string(result.inlier_rmse_) + " m";
  } catch (const std::exception& e) {
    outcome.iterations = iterations;
    CountPasses(problem, iterations + 1);
    outcome.termination = TerminationReason::kSolverFailure;
    outcome.message = std::string("Open3D: ") + e.what();
  }
  return outcome;
}

}  // namespace omnilrf::solvers::peers
