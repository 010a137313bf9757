// sin and cos of many angles at once, for the batch objective's pose terms (internal to
// solvers/).
#pragma once

#include <cstddef>

namespace omnilrf::solvers::internal {

// sin and cos of n angles at once: Cody–Waite reduction by π/2 and the polynomials of fdlibm's
// __kernel_sin / __kernel_cos, branch-free so that the loop vectorises (the libm calls were a
// tenth of a 180-point evaluation). Within 1e-15 of std::sin / std::cos for |θ| ≤ 1e5 — the
// pose terms are single precision — and those are used beyond, and for NaN.
void SinCos(const double* theta, size_t n, double* sin_out, double* cos_out);

}  // namespace omnilrf::solvers::internal
