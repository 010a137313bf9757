// The double sphere model (Usenko, Demmel & Cremers 2018, "The Double Sphere Camera Model", 3DV,
// Eq. 40–47): the point projected onto two unit spheres ξ apart, then a pinhole shifted by
// α / (1 − α). ξ = 0, α = 0.5 is the unified model with ξ = 1 and twice the focal length.
// Kalibr's and basalt's "ds".
#include <cmath>

#include "calibration/central_model_autodiff.h"

namespace omnilrf::calibration::internal {
namespace {

constexpr std::string_view kDoubleSphereNames[6] = {"fx_px", "fy_px", "cx_px",
                                                    "cy_px", "xi",    "alpha"};

class DoubleSphereModel : public AutodiffCentralModel<DoubleSphereModel, 6> {
 public:
  DoubleSphereModel() : AutodiffCentralModel("double-sphere", kDoubleSphereNames) {}

  template <typename T>
  static bool ProjectT(const T* p, const T* point, T* pixel) {
    using std::sqrt;
    const T& xi = p[4];
    const T& alpha = p[5];
    const T xy2 = point[0] * point[0] + point[1] * point[1];
    const T d1 = sqrt(xy2 + point[2] * point[2]);
    const T shifted = xi * d1 + point[2];
    const T d2 = sqrt(xy2 + shifted * shifted);
    const T denominator = alpha * d2 + (T(1.0) - alpha) * shifted;
    // The field of view (Eq. 43): z > −w2 · d1.
    const double a = Value(alpha), x = Value(xi);
    const double w1 = a <= 0.5 ? a / (1.0 - a) : (1.0 - a) / a;
    const double w2 = (w1 + x) / std::sqrt(2.0 * w1 * x + x * x + 1.0);
    if (!(Value(point[2]) > -w2 * Value(d1)) || !(Value(denominator) > 1e-9 * Value(d1))) {
      return false;
    }
    pixel[0] = p[0] * point[0] / denominator + p[2];
    pixel[1] = p[1] * point[1] / denominator + p[3];
    return true;
  }

  bool Unproject(std::span<const double> p, const Eigen::Vector2d& pixel,
                 Eigen::Vector3d* ray) const override {
    if (p.size() != 6 || p[0] == 0.0 || p[1] == 0.0) return false;
    const double xi = p[4], alpha = p[5];
    const double mx = (pixel.x() - p[2]) / p[0], my = (pixel.y() - p[3]) / p[1];
    const double r2 = mx * mx + my * my;
    double mz = 0.0;
    if (!ExtendedUnifiedLift(mx, my, alpha, 1.0, &mz)) return false;
    const double discriminant = mz * mz + (1.0 - xi * xi) * r2;
    if (!(discriminant >= 0.0)) return false;
    const double k = (mz * xi + std::sqrt(discriminant)) / (mz * mz + r2);
    *ray = Eigen::Vector3d(k * mx, k * my, k * mz - xi).normalized();
    return std::isfinite(ray->x());
  }

  // ξ = 0 puts the two spheres in one: the unified model without distortion (ξ_unified = α /
  // (1 − α)), exact for a hyperbolic mirror; ξ then trades with α and the focal lengths along a
  // valley such corners hardly constrain, so it is held at 0 unless they need it.
  std::vector<TermGroup> OptionalTerms() const override { return {{"second sphere", {"xi"}}}; }

  std::vector<double> ParabolicParameters(const Eigen::Vector2d& centre_px,
                                          double horizon_radius_px) const override {
    return {horizon_radius_px / 2, horizon_radius_px / 2, centre_px.x(), centre_px.y(), 0.0, 0.5};
  }
};

}  // namespace

std::unique_ptr<CentralModel> MakeDoubleSphereModel() {
  return std::make_unique<DoubleSphereModel>();
}

}  // namespace omnilrf::calibration::internal
