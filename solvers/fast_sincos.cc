#include "solvers/fast_sincos.h"

#include <cmath>

namespace omnilrf::solvers::internal {

void SinCos(const double* theta, size_t n, double* sin_out, double* cos_out) {
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kPiOver2Hi = 1.57079632673412561417e+00;  // first 33 bits of π/2
  constexpr double kPiOver2Lo = 6.07710050650619224932e-11;  // π/2 − kPiOver2Hi
  constexpr double kShifter = 0x1.8p52;                      // rounds to an integer
  for (size_t k = 0; k < n; ++k) {
    const double t = theta[k];
    const double q = (t * kTwoOverPi + kShifter) - kShifter;
    const double r = (t - q * kPiOver2Hi) - q * kPiOver2Lo;
    const double z = r * r;
    const double sin_r =
        r +
        r * z *
            (-1.66666666666666324348e-01 +
             z * (8.33333333332248946124e-03 +
                  z * (-1.98412698298579493134e-04 +
                       z * (2.75573137070700676789e-06 +
                            z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10)))));
    const double cos_r =
        1.0 - 0.5 * z +
        z * z *
            (4.16666666666666019037e-02 +
             z * (-1.38888888888741095749e-03 +
                  z * (2.48015872894767294178e-05 +
                       z * (-2.75573143513906633035e-07 +
                            z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11)))));
    const int quadrant = static_cast<int>(std::abs(t) <= 1e5 ? q : 0.0) & 3;
    const double s = (quadrant & 1) ? cos_r : sin_r;
    const double c = (quadrant & 1) ? sin_r : cos_r;
    sin_out[k] = (quadrant & 2) ? -s : s;
    cos_out[k] = ((quadrant + 1) & 2) ? -c : c;
  }
  for (size_t k = 0; k < n; ++k) {
    if (!(std::abs(theta[k]) <= 1e5)) {
      sin_out[k] = std::sin(theta[k]);
      cos_out[k] = std::cos(theta[k]);
    }
  }
}

}  // namespace omnilrf::solvers::internal
