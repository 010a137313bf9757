// The unified model with distortion (Mei & Rives 2007, "Single View Point Omnidirectional Camera
// Calibration from Planar Grids", ICRA): the point on the unit sphere, seen from ξ above its
// centre (Eq. 2–3), then radial-tangential distortion and the generalised camera matrix with its
// skew s (Eq. 4–5: u = fx · x + s · y + cx, s in pixels as cv::omnidir's K(0, 1)). The order of
// cv::omnidir's parameters (fx, fy, cx, cy, ξ, k1, k2, p1, p2) and then s; Kalibr's omni-radtan
// is this model with s = 0. Measured on VMR: s is 4σ from zero and takes the RMS from 0.336 px to
// 0.333 px, the figure of the data README (cv::omnidir with its skew free).
#include <Eigen/LU>
#include <cmath>

#include "calibration/central_model_autodiff.h"

namespace omnilrf::calibration::internal {
namespace {

constexpr std::string_view kMeiNames[10] = {"fx_px", "fy_px", "cx_px", "cy_px", "xi",
                                            "k1",    "k2",    "p1",    "p2",    "skew"};

// (mx, my) → the distorted (dx, dy) of the radial-tangential model.
template <typename T>
void MeiDistort(const T* p, const T& mx, const T& my, T* dx, T* dy) {
  const T r2 = mx * mx + my * my;
  const T radial = T(1.0) + p[5] * r2 + p[6] * r2 * r2;
  *dx = mx * radial + T(2.0) * p[7] * mx * my + p[8] * (r2 + T(2.0) * mx * mx);
  *dy = my * radial + p[7] * (r2 + T(2.0) * my * my) + T(2.0) * p[8] * mx * my;
}

class MeiModel : public AutodiffCentralModel<MeiModel, 10> {
 public:
  MeiModel() : AutodiffCentralModel("unified", kMeiNames) {}

  template <typename T>
  static bool ProjectT(const T* p, const T* point, T* pixel) {
    using std::sqrt;
    const T norm = sqrt(point[0] * point[0] + point[1] * point[1] + point[2] * point[2]);
    if (!(Value(norm) > 0.0)) return false;
    const T denominator = point[2] / norm + p[4];
    if (!(Value(denominator) > 1e-9)) return false;
    T dx, dy;
    MeiDistort(p, point[0] / norm / denominator, point[1] / norm / denominator, &dx, &dy);
    pixel[0] = p[0] * dx + p[9] * dy + p[2];
    pixel[1] = p[1] * dy + p[3];
    return true;
  }

  bool Unproject(std::span<const double> p, const Eigen::Vector2d& pixel,
                 Eigen::Vector3d* ray) const override {
    if (p.size() != 10 || p[0] == 0.0 || p[1] == 0.0) return false;
    const double dy0 = (pixel.y() - p[3]) / p[1];
    const Eigen::Vector2d distorted((pixel.x() - p[2] - p[9] * dy0) / p[0], dy0);
    // Undistort by Newton's method on Distort (numerical 2 × 2 Jacobian); starts at no distortion.
    Eigen::Vector2d m = distorted;
    for (int iteration = 0; iteration < 20; ++iteration) {
      Eigen::Vector2d d;
      MeiDistort(p.data(), m.x(), m.y(), &d.x(), &d.y());
      const Eigen::Vector2d error = d - distorted;
      if (error.norm() < 1e-14) break;
      Eigen::Matrix2d jacobian;
      constexpr double kStep = 1e-7;
      for (int k = 0; k < 2; ++k) {
        Eigen::Vector2d m_step = m, d_step;
        m_step[k] += kStep;
        MeiDistort(p.data(), m_step.x(), m_step.y(), &d_step.x(), &d_step.y());
        jacobian.col(k) = (d_step - d) / kStep;
      }
      m -= jacobian.inverse() * error;
    }
    // Lift to the sphere (Mei & Rives Eq. 6).
    const double xi = p[4], r2 = m.squaredNorm();
    const double discriminant = 1.0 + (1.0 - xi * xi) * r2;
    if (!(discriminant >= 0.0) || !std::isfinite(r2)) return false;
    const double factor = (xi + std::sqrt(discriminant)) / (r2 + 1.0);
    *ray = Eigen::Vector3d(factor * m.x(), factor * m.y(), factor - xi).normalized();
    return true;
  }

  // Radial distortion trades with ξ and the focal lengths along a valley the corners of a
  // central mirror hardly constrain (a hyperbolic mirror is this model exactly with k1 = k2 = 0,
  // and with k1 ≈ 0.017 nearly as well): held at 0 unless the corners need it.
  std::vector<TermGroup> OptionalTerms() const override {
    return {{"radial distortion", {"k1", "k2"}},
            {"tangential distortion", {"p1", "p2"}},
            {"skew", {"skew"}}};
  }

  std::vector<double> ParabolicParameters(const Eigen::Vector2d& centre_px,
                                          double horizon_radius_px) const override {
    // ξ = 1: a ray at 90° to the axis lands at fx · 1 / (0 + 1) from the centre.
    return {horizon_radius_px, horizon_radius_px, centre_px.x(), centre_px.y(), 1.0, 0, 0, 0, 0, 0};
  }
};

}  // namespace

std::unique_ptr<CentralModel> MakeMeiModel() { return std::make_unique<MeiModel>(); }

}  // namespace omnilrf::calibration::internal
