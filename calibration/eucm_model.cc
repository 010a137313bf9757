// The extended unified camera model (Khomutenko, Garcia & Martinet 2016, "An Enhanced Unified
// Camera Model", IEEE RA-L, Eq. 6–9 for the projection and 16–18 for its inverse):
// u = fx · x / (α d + (1 − α) z) + cx with d = √(β (x² + y²) + z²). α = 0.5, β = 1 is the unified
// model with ξ = 1 and twice the focal length. Kalibr's and basalt's "eucm".
#include <cmath>

#include "calibration/central_model_autodiff.h"

namespace omnilrf::calibration::internal {
namespace {

constexpr std::string_view kEucmNames[6] = {"fx_px", "fy_px", "cx_px", "cy_px", "alpha", "beta"};

class EucmModel : public AutodiffCentralModel<EucmModel, 6> {
 public:
  EucmModel() : AutodiffCentralModel("eucm", kEucmNames) {}

  template <typename T>
  static bool ProjectT(const T* p, const T* point, T* pixel) {
    using std::sqrt;
    const T& alpha = p[4];
    const T& beta = p[5];
    const T d = sqrt(beta * (point[0] * point[0] + point[1] * point[1]) + point[2] * point[2]);
    const T denominator = alpha * d + (T(1.0) - alpha) * point[2];
    if (!(Value(denominator) > 1e-9 * Value(d))) return false;
    pixel[0] = p[0] * point[0] / denominator + p[2];
    pixel[1] = p[1] * point[1] / denominator + p[3];
    return true;
  }

  bool Unproject(std::span<const double> p, const Eigen::Vector2d& pixel,
                 Eigen::Vector3d* ray) const override {
    if (p.size() != 6 || p[0] == 0.0 || p[1] == 0.0) return false;
    const double alpha = p[4], beta = p[5];
    const double mx = (pixel.x() - p[2]) / p[0], my = (pixel.y() - p[3]) / p[1];
    double mz = 0.0;
    if (!ExtendedUnifiedLift(mx, my, alpha, beta, &mz)) return false;
    *ray = Eigen::Vector3d(mx, my, mz).normalized();
    return std::isfinite(ray->x());
  }

  std::vector<double> ParabolicParameters(const Eigen::Vector2d& centre_px,
                                          double horizon_radius_px) const override {
    return {horizon_radius_px / 2, horizon_radius_px / 2, centre_px.x(), centre_px.y(), 0.5, 1.0};
  }
};

}  // namespace

std::unique_ptr<CentralModel> MakeEucmModel() { return std::make_unique<EucmModel>(); }

}  // namespace omnilrf::calibration::internal
