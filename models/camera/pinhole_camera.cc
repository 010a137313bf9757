#include "models/camera/pinhole_camera.h"

#include <cmath>
#include <string>

#include "models/core/error.h"

namespace omnilrf::camera {
namespace {

Eigen::Vector2d Distort(const std::array<double, 5>& k, const Eigen::Vector2d& p) {
  const double x = p.x(), y = p.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + k[0] * r2 + k[1] * r2 * r2 + k[4] * r2 * r2 * r2;
  return {x * radial + 2.0 * k[2] * x * y + k[3] * (r2 + 2.0 * x * x),
          y * radial + k[2] * (r2 + 2.0 * y * y) + 2.0 * k[3] * x * y};
}

}  // namespace

void PinholeCamera::Validate() const {
  auto fail = [](const std::string& field, double value) {
    throw core::InvalidOptions("PinholeCamera::" + field + " = " + std::to_string(value) +
                               "; must be > 0");
  };
  if (!(fx_px > 0.0)) fail("fx_px", fx_px);
  if (!(fy_px > 0.0)) fail("fy_px", fy_px);
  if (width_px <= 0) fail("width_px", width_px);
  if (height_px <= 0) fail("height_px", height_px);
}

std::optional<Eigen::Vector2d> PinholeCamera::Project(const Eigen::Vector3d& point_camera) const {
  if (!(point_camera.z() > 0.0)) return std::nullopt;
  const Eigen::Vector2d d = Distort(distortion, point_camera.head<2>() / point_camera.z());
  return Eigen::Vector2d(fx_px * d.x() + cx_px, fy_px * d.y() + cy_px);
}

Eigen::Vector2d PinholeCamera::Unproject(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d distorted((pixel.x() - cx_px) / fx_px, (pixel.y() - cy_px) / fy_px);
  Eigen::Vector2d p = distorted;
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector2d next = p + (distorted - Distort(distortion, p));
    if ((next - p).norm() < 1e-14) return next;
    p = next;
  }
  return p;
}

cv::Mat RenderCheckerboard(const PinholeCamera& camera, const CheckerboardSpec& board,
                           const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation,
                           int supersample) {
  camera.Validate();
  if (supersample < 1) throw core::InvalidInput("RenderCheckerboard: supersample must be >= 1");
  // Board plane in the camera frame: X = R [u v 0]ᵀ + t; a ray d meets it where nᵀ(s d − t) = 0.
  const Eigen::Vector3d normal = rotation.col(2);
  cv::Mat image(camera.height_px, camera.width_px, CV_8U);
  const double n = supersample;
  for (int v = 0; v < camera.height_px; ++v) {
    auto* row = image.ptr<std::uint8_t>(v);
    for (int u = 0; u < camera.width_px; ++u) {
      double sum = 0.0;
      for (int a = 0; a < supersample; ++a) {
        for (int b = 0; b < supersample; ++b) {
          const Eigen::Vector2d pixel(u + (b + 0.5) / n - 0.5, v + (a + 0.5) / n - 0.5);
          const Eigen::Vector2d xy = camera.Unproject(pixel);
          const Eigen::Vector3d ray(xy.x(), xy.y(), 1.0);
          const double denom = normal.dot(ray);
          double value = 128.0;  // background
          if (std::abs(denom) > 1e-12) {
            const double s = normal.dot(translation) / denom;
            if (s > 0.0) {
              const Eigen::Vector3d local = rotation.transpose() * (s * ray - translation);
              // Squares: the inner corners are at integer multiples of the square size; the
              // board has one extra square on each side.
              const double bu = local.x() / board.square_size, bv = local.y() / board.square_size;
              if (bu >= -1.0 && bv >= -1.0 && bu <= board.inner_columns && bv <= board.inner_rows) {
                const long parity =
                    static_cast<long>(std::floor(bu)) + static_cast<long>(std::floor(bv));
                value = (parity % 2 == 0) ? 20.0 : 235.0;
              } else if (bu >= -1.6 && bv >= -1.6 && bu <= board.inner_columns + 0.6 &&
                         bv <= board.inner_rows + 0.6) {
                value = 235.0;  // white margin around the squares
              }
            }
          }
          sum += value;
        }
      }
      row[u] = static_cast<std::uint8_t>(std::lround(sum / (n * n)));
    }
  }
  return image;
}

}  // namespace omnilrf::camera
