// Pinhole camera with Brown–Conrady distortion in the Bouguet / OpenCV convention
// (kc = k1, k2, p1, p2, k3; Brown 1966, Bouguet's toolbox, OpenCV calib3d), and a renderer of
// checkerboard views for it — the synthetic counterpart of the thesis' Table 5.9 calibration
// (§5.5.1, 20 checkerboard views through the Bouguet toolbox).
// Camera frame: x right, y down, z forward (metres or any consistent length unit).
// Value type; const methods are thread-safe.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <opencv2/core.hpp>
#include <optional>

namespace omnilrf::camera {

struct PinholeCamera {
  double fx_px = 689.0;
  double fy_px = 689.0;
  double cx_px = 319.5;
  double cy_px = 239.5;
  std::array<double, 5> distortion{};  // k1, k2, p1, p2, k3
  int width_px = 640;
  int height_px = 480;

  // Throws core::InvalidOptions for non-positive focal lengths or image size.
  void Validate() const;
  // Pixel of a point in the camera frame; nullopt behind the camera (z <= 0).
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& point_camera) const;
  // Normalised, undistorted image coordinates (x/z, y/z) of a pixel (fixed-point inversion of
  // the distortion, exact to ~1e-10 for |distortion| of real lenses).
  Eigen::Vector2d Unproject(const Eigen::Vector2d& pixel) const;
};

struct CheckerboardSpec {
  int inner_columns = 9;  // inner corners along the board's x axis
  int inner_rows = 6;
  double square_size = 0.03;  // same unit as the pose translation
};

// Renders a view of a checkerboard lying in its own z = 0 plane, corner (0, 0) at the first inner
// corner, posed by `rotation`, `translation` (board → camera), on a mid-gray background,
// supersampled `supersample`² times per pixel. 8-bit gray.
cv::Mat RenderCheckerboard(const PinholeCamera& camera, const CheckerboardSpec& board,
                           const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation,
                           int supersample = 3);

}  // namespace omnilrf::camera
