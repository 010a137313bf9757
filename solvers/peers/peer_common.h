// What every peer adapter (solvers/peers: PCL, MRPT, Open3D behind ScanMatcher) shares, with no
// library type in sight, so that nothing outside a peer's own .cc files includes the library:
// the 2D pose as the 4×4 homogeneous matrix the 3D libraries take (scan points at z = 0), the
// normal of a scan neighbourhood in the scan plane, and the evaluation count.
//
// Why normals in the scan plane: the libraries estimate a normal (or a plane-regularised
// covariance) as the eigenvector of the smallest eigenvalue of the neighbours' 3×3 covariance.
// A 2D scan lies in z = 0, so that eigenvalue is exactly 0 along z and every normal would be
// (0, 0, 1), leaving point-to-plane and GICP nothing to align in the plane. The adapters that need
// normals find the neighbours with the library's own search and take the smallest eigenvector of
// their 2×2 covariance instead: the normal of the vertical wall the scan cuts.
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>

#include "models/core/pose2.h"
#include "solvers/scan_matcher.h"

namespace omnilrf::solvers::peers {

// T such that (x, y, 0) ↦ the pose applied to (x, y), z unchanged.
template <typename Scalar>
Eigen::Matrix<Scalar, 4, 4> PoseToMatrix(const core::Pose2& pose) {
  Eigen::Matrix<Scalar, 4, 4> t = Eigen::Matrix<Scalar, 4, 4>::Identity();
  const double c = std::cos(pose.theta()), s = std::sin(pose.theta());
  t(0, 0) = static_cast<Scalar>(c);
  t(0, 1) = static_cast<Scalar>(-s);
  t(1, 0) = static_cast<Scalar>(s);
  t(1, 1) = static_cast<Scalar>(c);
  t(0, 3) = static_cast<Scalar>(pose.x());
  t(1, 3) = static_cast<Scalar>(pose.y());
  return t;
}

// The planar part of a 3D rigid transform: translation (x, y) and the heading of the rotated x
// axis (z, roll and pitch, which a 3D library may move a little on planar data, are dropped).
template <typename Derived>
core::Pose2 PoseFromMatrix(const Eigen::MatrixBase<Derived>& t) {
  return core::Pose2(static_cast<double>(t(0, 3)), static_cast<double>(t(1, 3)),
                     std::atan2(static_cast<double>(t(1, 0)), static_cast<double>(t(0, 0))));
}

// The unit normal, in the scan plane, of the points `neighbours(k)` for k < count (the smallest
// eigenvector of their 2×2 covariance); (0, 0) when fewer than two points or all coincide.
template <typename Neighbour>
Eigen::Vector2d ScanPlaneNormal(int count, const Neighbour& neighbours) {
  if (count < 2) return Eigen::Vector2d::Zero();
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (int k = 0; k < count; ++k) mean += neighbours(k);
  mean /= static_cast<double>(count);
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  for (int k = 0; k < count; ++k) {
    const Eigen::Vector2d d = neighbours(k) - mean;
    covariance += d * d.transpose();
  }
  if (covariance.trace() <= 0.0) return Eigen::Vector2d::Zero();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(covariance);
  return eigen.eigenvectors().col(0);  // eigenvalues ascending
}

// Counts `passes` correspondence passes (the library's iterations) into the problem's total, so
// that `evaluations` means for a peer what it means for omnilrf's ICP (one per pairing pass).
inline void CountPasses(const MatchProblem& problem, std::int64_t passes) {
  for (std::int64_t k = 0; k < passes; ++k) problem.CountCorrespondencePass();
}

// The ScanMatcher of one peer adapter. `Options` declares the library's options (Visit, with the
// library's names and defaults), `static constexpr const char* kName`, Budget() and Validate();
// the adapter's .cc defines `SearchOutcome Align(const MatchProblem&, const core::Pose2& start,
// const Options&)`, found by argument-dependent lookup, which converts the scans, runs the library
// and reads back its pose, iterations and convergence status.
template <typename Options>
class PeerScanMatcher : public ScanMatcher {
 public:
  explicit PeerScanMatcher(const Options& options) : options_(options) { options_.Validate(); }
  std::string name() const override { return Options::kName; }
  SolverBudget budget() const override { return options_.Budget(); }

 protected:
  SearchOutcome DoMatch(const MatchProblem& problem, const core::Pose2& start) override {
    return Align(problem, start, options_);
  }

 private:
  Options options_;
};

}  // namespace omnilrf::solvers::peers
