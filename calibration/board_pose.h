// The pose of a planar board from the rays of its corners, for any central camera: the rays r_i
// of a central camera are parallel to H · (X_i, Y_i, 1) with H = [r1 r2 t] (the board's first two
// rotation columns and its origin, up to scale), so H follows from r_i × H (X_i, Y_i, 1) = 0 by a
// normalised direct linear transform (Hartley & Zisserman 2004, Alg. 4.2, with unit rays in place
// of image points) and R, t from its columns (Zhang 2000, §3.1, the rotation made orthonormal by
// SVD). The sign is the one that puts the board in front of the rays. The linear start of
// CalibrateCentralModel (central_calibration.h), before the bundle adjustment.
//
// Thread-safe (pure function).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <span>

namespace omnilrf::calibration {

struct BoardPose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // board → camera
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();   // board origin in the camera frame
};

// `rays` (any length) of the board points (x, y) on the plane z = 0, same order; nullopt for
// fewer than 4 points or a degenerate configuration (collinear points, zero rays).
std::optional<BoardPose> BoardPoseFromRays(std::span<const Eigen::Vector3d> rays,
                                           std::span<const Eigen::Vector2d> board_points);

}  // namespace omnilrf::calibration
