// Scaramuzza's polynomial model (Scaramuzza, Martinelli & Siegwart 2006, "A Flexible Technique for
// Accurate Omnidirectional Camera Calibration and Structure from Motion", ICVS, Eq. 1–4; the model
// of the OCamCalib toolbox): a pixel at (row, column) = A · (x″, y″) + (cy, cx) with
// A = [c d; e 1] sees the ray (x″, y″, f(ρ)), ρ = |(x″, y″)|, f(ρ) = a0 + a2 ρ² + a3 ρ³ + a4 ρ⁴
// (a1 = 0, the toolbox's default of four coefficients), with e = 0: A = [c d; e 1] times a rotation
// about the axis, rescaled, images the same rays (the rotation goes into the board poses), so the
// toolbox's three affine parameters hold one gauge freedom (measured: a singular covariance); any
// A is s · [c' d'; 0 1] · R (RQ), so e = 0 fixes it and loses nothing (camera_formats.h converts).
//
// The coefficients and the affine map are OCamCalib's own (calib_results.txt holds them as they
// are: its x is the row and its z is −ours, a rotation of our frame, so a0 < 0). Projecting a
// point solves f(ρ) − t ρ = 0 (t = the ray's z over its distance from the axis) for its smallest
// positive root: a scan for the first sign change, bisection, and one Newton step in the scalar
// type, whose derivative is the implicit one. OCamCalib instead fits an inverse polynomial for
// speed (camera_formats.h writes it).
#include <cmath>

#include "calibration/central_model_autodiff.h"

namespace omnilrf::calibration::internal {
namespace {

constexpr std::string_view kScaramuzzaNames[8] = {"cx_px", "cy_px",     "c",          "d",
                                                  "a0_px", "a2_per_px", "a3_per_px2", "a4_per_px3"};

// f(ρ) − t ρ and its derivative in ρ.
template <typename T>
T ScaramuzzaResidual(const T* p, const T& t, const T& rho) {
  const T rho2 = rho * rho;
  return p[4] + p[5] * rho2 + p[6] * rho2 * rho + p[7] * rho2 * rho2 - t * rho;
}
double ScaramuzzaSlope(const double* p, double t, double rho) {
  return 2.0 * p[5] * rho + 3.0 * p[6] * rho * rho + 4.0 * p[7] * rho * rho * rho - t;
}

// The smallest positive root of f(ρ) − t ρ within 8 |a0| (the image lies within ~2.5 |a0| for
// any mirror the model fits), or a negative value when there is none.
double SmallestRoot(const double* p, double t) {
  const double rho_max = 8.0 * std::abs(p[4]);
  constexpr int kSteps = 256;
  double lo = 0.0, g_lo = ScaramuzzaResidual(p, t, 0.0);
  for (int k = 1; k <= kSteps; ++k) {
    const double hi = rho_max * k / kSteps, g_hi = ScaramuzzaResidual(p, t, hi);
    if ((g_lo < 0.0) != (g_hi < 0.0)) {
      double a = lo, b = hi;
      for (int i = 0; i < 60; ++i) {
        const double m = 0.5 * (a + b);
        if ((ScaramuzzaResidual(p, t, m) < 0.0) == (g_lo < 0.0)) {
          a = m;
        } else {
          b = m;
        }
      }
      return 0.5 * (a + b);
    }
    lo = hi;
    g_lo = g_hi;
  }
  return -1.0;
}

class ScaramuzzaModel : public AutodiffCentralModel<ScaramuzzaModel, 8> {
 public:
  ScaramuzzaModel() : AutodiffCentralModel("scaramuzza", kScaramuzzaNames, {0, 1}) {}

  template <typename T>
  static bool ProjectT(const T* p, const T* point, T* pixel) {
    using std::sqrt;
    // OCamCalib's frame: x along the rows (our y), y along the columns (our x), z = −ours.
    const T& xo = point[1];
    const T& yo = point[0];
    const T zo = -point[2];
    const T r = sqrt(xo * xo + yo * yo);
    T row, column;
    if (!(Value(r) > 1e-12 * std::abs(Value(zo)))) {
      if (!(Value(zo) * Value(p[4]) > 0.0)) return false;  // the axis, on the imaged side
      row = T(0.0);
      column = T(0.0);
    } else {
      const T t = zo / r;
      double values[8];
      for (int i = 0; i < 8; ++i) values[i] = Value(p[i]);
      const double rho0 = SmallestRoot(values, Value(t));
      if (!(rho0 >= 0.0)) return false;
      const double slope = ScaramuzzaSlope(values, Value(t), rho0);
      if (slope == 0.0) return false;
      const T rho = T(rho0) - ScaramuzzaResidual(p, t, T(rho0)) / slope;
      row = rho * xo / r;
      column = rho * yo / r;
    }
    pixel[1] = p[2] * row + p[3] * column + p[1];
    pixel[0] = column + p[0];
    return true;
  }

  bool Unproject(std::span<const double> p, const Eigen::Vector2d& pixel,
                 Eigen::Vector3d* ray) const override {
    if (p.size() != 8 || p[2] == 0.0) return false;
    const double column = pixel.x() - p[0];
    const double row = (pixel.y() - p[1] - p[3] * column) / p[2];
    const double rho = std::hypot(row, column);
    const double rho2 = rho * rho;
    const double f = p[4] + p[5] * rho2 + p[6] * rho2 * rho + p[7] * rho2 * rho2;
    *ray = Eigen::Vector3d(column, row, -f).normalized();
    return std::isfinite(ray->x());
  }

  std::vector<double> ParabolicParameters(const Eigen::Vector2d& centre_px,
                                          double horizon_radius_px) const override {
    // The parabola: our z = γ/2 − ρ²/(2γ), zero (the horizon) at ρ = γ.
    return {centre_px.x(),
            centre_px.y(),
            1.0,
            0.0,
            -horizon_radius_px / 2,
            1.0 / (2.0 * horizon_radius_px),
            0.0,
            0.0};
  }
};

}  // namespace

std::unique_ptr<CentralModel> MakeScaramuzzaModel() { return std::make_unique<ScaramuzzaModel>(); }

}  // namespace omnilrf::calibration::internal
