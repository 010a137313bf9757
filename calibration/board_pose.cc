#include "calibration/board_pose.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>

#include "models/core/dense.h"

namespace omnilrf::calibration {

std::optional<BoardPose> BoardPoseFromRays(std::span<const Eigen::Vector3d> rays,
                                           std::span<const Eigen::Vector2d> board_points) {
  const size_t n = rays.size();
  if (n < 4 || board_points.size() != n) return std::nullopt;
  // Normalise the board points: centroid at 0, mean distance √2.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& b : board_points) mean += b / static_cast<double>(n);
  double spread = 0.0;
  for (const Eigen::Vector2d& b : board_points)
    spread += (b - mean).norm() / static_cast<double>(n);
  if (!(spread > 0.0)) return std::nullopt;
  const double scale = std::sqrt(2.0) / spread;
  Eigen::Matrix3d normalise;
  normalise << scale, 0, -scale * mean.x(), 0, scale, -scale * mean.y(), 0, 0, 1;
  // Three rows per point of r × (H p) = 0 in the nine entries of H (row-major).
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(3 * static_cast<Eigen::Index>(n), 9);
  for (size_t i = 0; i < n; ++i) {
    const double norm = rays[i].norm();
    if (!(norm > 0.0)) return std::nullopt;
    const Eigen::Vector3d r = rays[i] / norm;
    const Eigen::Vector3d p = normalise * board_points[i].homogeneous();
    const auto row = static_cast<Eigen::Index>(3 * i);
    // (r × Hp)_0 = r1 (Hp)_2 − r2 (Hp)_1, and cyclically.
    a.block<1, 3>(row + 0, 6) = r[1] * p.transpose();
    a.block<1, 3>(row + 0, 3) = -r[2] * p.transpose();
    a.block<1, 3>(row + 1, 0) = r[2] * p.transpose();
    a.block<1, 3>(row + 1, 6) = -r[0] * p.transpose();
    a.block<1, 3>(row + 2, 3) = r[0] * p.transpose();
    a.block<1, 3>(row + 2, 0) = -r[1] * p.transpose();
  }
  const Eigen::VectorXd h = core::SingularValueDecomposition(a, /*full=*/true).v.col(8);
  Eigen::Matrix3d homography;
  homography << h[0], h[1], h[2], h[3], h[4], h[5], h[6], h[7], h[8];
  homography = homography * normalise;  // back to the board's own units
  const double lambda = 2.0 / (homography.col(0).norm() + homography.col(1).norm());
  if (!std::isfinite(lambda)) return std::nullopt;
  homography *= lambda;
  // The sign that puts the board in front of its rays.
  double facing = 0.0;
  for (size_t i = 0; i < n; ++i) facing += rays[i].dot(homography * board_points[i].homogeneous());
  if (facing < 0.0) homography = -homography;
  Eigen::Matrix3d r;
  r.col(0) = homography.col(0);
  r.col(1) = homography.col(1);
  r.col(2) = r.col(0).cross(r.col(1));
  const core::Svd orthonormal = core::SingularValueDecomposition(r, /*full=*/true, /*with_u=*/true);
  BoardPose pose;
  pose.rotation = orthonormal.u * orthonormal.v.transpose();
  if (pose.rotation.determinant() < 0.0) return std::nullopt;
  pose.translation = homography.col(2);
  if (!pose.translation.allFinite() || !pose.rotation.allFinite()) return std::nullopt;
  return pose;
}

}  // namespace omnilrf::calibration
