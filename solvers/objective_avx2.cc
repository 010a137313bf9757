// Objective's double-precision passes four points at a time with AVX2: the refinements' residuals
// (Objective::Residuals on a bilinear field: DistanceField::BilinearWithGradient's operations) and
// the lattices' nearest nodes (Objective::LatticeNodes), the scalar operations in the same order,
// without FMA (the functions' target names none, so the compiler cannot fuse a product into a
// sum), so the same bits as the scalar passes (tests/solvers/objective_test.cc). Run only where
// CpuHas(kAvx2).
#include "solvers/batch_kernels.h"

#ifdef OMNILRF_X86_KERNELS
#include <immintrin.h>
#endif

namespace omnilrf::solvers::internal {

#ifdef OMNILRF_X86_KERNELS
// DistanceField::CellNodes as one vector: inside a tile two 8-byte loads (a cell's two node pairs
// are adjacent in the tile's rows), so no store has to be forwarded to a vector load.
__attribute__((target("avx2"), always_inline)) inline __m128 CellNodes(const DistanceField& field,
                                                                       int i, int j) {
  constexpr int kShift = DistanceField::kTileShift, kMask = DistanceField::kTileMask;
  if ((i & kMask) != kMask && (j & kMask) != kMask) {
    const std::int32_t tile =
        field.directory()[static_cast<size_t>(j >> kShift) * static_cast<size_t>(field.tiles_x()) +
                          static_cast<size_t>(i >> kShift)];
    const float* n = field.tiles().data() + static_cast<size_t>(tile) * DistanceField::kTileNodes +
                     static_cast<size_t>(((j & kMask) << kShift) | (i & kMask));
    // __m64 may alias the floats.
    const __m128 low = _mm_loadl_pi(_mm_setzero_ps(), reinterpret_cast<const __m64*>(n));
    return _mm_loadh_pi(low, reinterpret_cast<const __m64*>(n + kMask + 1));
  }
  float nodes[4];
  field.CellNodes(i, j, nodes);
  return _mm_loadu_ps(nodes);
}

__attribute__((target("avx2"))) size_t BilinearResidualsAvx2(const DistanceField& field,
                                                             const Eigen::Vector2d* points,
                                                             size_t n, const double pose[4],
                                                             double* r, double* gx, double* gy) {
  const __m256d c = _mm256_set1_pd(pose[0]), s = _mm256_set1_pd(pose[1]);
  const __m256d tx = _mm256_set1_pd(pose[2]), ty = _mm256_set1_pd(pose[3]);
  const __m256d ox = _mm256_set1_pd(field.origin().x()), oy = _mm256_set1_pd(field.origin().y());
  const __m256d res = _mm256_set1_pd(field.resolution_meters());
  const __m256d u_end = _mm256_set1_pd(field.width() - 1),
                v_end = _mm256_set1_pd(field.height() - 1);
  const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
  const __m256d tau = _mm256_set1_pd(field.truncation_meters());
  const double* xy = points->data();
  size_t k = 0;
  for (; k + 4 <= n; k += 4) {
    // [x0 y0 x1 y1], [x2 y2 x3 y3] → x and y in point order.
    const __m256d a = _mm256_loadu_pd(xy + 2 * k), b = _mm256_loadu_pd(xy + 2 * k + 4);
    const __m256d px = _mm256_permute4x64_pd(_mm256_unpacklo_pd(a, b), 0xD8);
    const __m256d py = _mm256_permute4x64_pd(_mm256_unpackhi_pd(a, b), 0xD8);
    const __m256d x = _mm256_add_pd(_mm256_sub_pd(_mm256_mul_pd(c, px), _mm256_mul_pd(s, py)), tx);
    const __m256d y = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(s, px), _mm256_mul_pd(c, py)), ty);
    const __m256d u = _mm256_div_pd(_mm256_sub_pd(x, ox), res);
    const __m256d v = _mm256_div_pd(_mm256_sub_pd(y, oy), res);
    const __m256d inside = _mm256_and_pd(
        _mm256_and_pd(_mm256_cmp_pd(u, zero, _CMP_GE_OQ), _mm256_cmp_pd(v, zero, _CMP_GE_OQ)),
        _mm256_and_pd(_mm256_cmp_pd(u, u_end, _CMP_LT_OQ), _mm256_cmp_pd(v, v_end, _CMP_LT_OQ)));
    // Points off the grid read cell (0, 0) and are replaced below.
    const __m256d uc = _mm256_and_pd(u, inside), vc = _mm256_and_pd(v, inside);
    const __m128i iu = _mm256_cvttpd_epi32(uc), iv = _mm256_cvttpd_epi32(vc);
    alignas(16) std::int32_t is[4], js[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(is), iu);
    _mm_store_si128(reinterpret_cast<__m128i*>(js), iv);
    // Lane l's four nodes (corner order (i, j), (i+1, j), (i, j+1), (i+1, j+1)), then transposed:
    // n_q holds corner q of the four lanes.
    __m128 n0 = CellNodes(field, is[0], js[0]), n1 = CellNodes(field, is[1], js[1]),
           n2 = CellNodes(field, is[2], js[2]), n3 = CellNodes(field, is[3], js[3]);
    _MM_TRANSPOSE4_PS(n0, n1, n2, n3);
    const __m256d d00 = _mm256_cvtps_pd(n0), d10 = _mm256_cvtps_pd(n1), d01 = _mm256_cvtps_pd(n2),
                  d11 = _mm256_cvtps_pd(n3);
    const __m256d fu = _mm256_sub_pd(uc, _mm256_cvtepi32_pd(iu));
    const __m256d fv = _mm256_sub_pd(vc, _mm256_cvtepi32_pd(iv));
    const __m256d gu = _mm256_sub_pd(one, fu), gv = _mm256_sub_pd(one, fv);
    const __m256d value = _mm256_add_pd(
        _mm256_mul_pd(gv, _mm256_add_pd(_mm256_mul_pd(gu, d00), _mm256_mul_pd(fu, d10))),
        _mm256_mul_pd(fv, _mm256_add_pd(_mm256_mul_pd(gu, d01), _mm256_mul_pd(fu, d11))));
    const __m256d du = _mm256_add_pd(_mm256_mul_pd(gv, _mm256_sub_pd(d10, d00)),
                                     _mm256_mul_pd(fv, _mm256_sub_pd(d11, d01)));
    const __m256d dv = _mm256_add_pd(_mm256_mul_pd(gu, _mm256_sub_pd(d01, d00)),
                                     _mm256_mul_pd(fu, _mm256_sub_pd(d11, d10)));
    _mm256_storeu_pd(r + k, _mm256_blendv_pd(tau, value, inside));
    _mm256_storeu_pd(gx + k, _mm256_and_pd(_mm256_div_pd(du, res), inside));
    _mm256_storeu_pd(gy + k, _mm256_and_pd(_mm256_div_pd(dv, res), inside));
  }
  return k;
}

#define OMNILRF_AVX2 __attribute__((target("avx2"), always_inline)) inline
// 1 in the 32-bit lanes whose 64-bit lane of `mask` is set, 0 elsewhere.
OMNILRF_AVX2 __m128i Ones(__m256d mask) {
  return _mm256_cvtpd_epi32(_mm256_and_pd(mask, _mm256_set1_pd(1.0)));
}
// truncated + (fraction >= 0.5) − (fraction <= −0.5): halves away from zero.
OMNILRF_AVX2 __m128i Rounded(__m128i truncated, __m256d fraction) {
  const __m128i up = Ones(_mm256_cmp_pd(fraction, _mm256_set1_pd(0.5), _CMP_GE_OQ));
  const __m128i down = Ones(_mm256_cmp_pd(fraction, _mm256_set1_pd(-0.5), _CMP_LE_OQ));
  return _mm_sub_epi32(_mm_add_epi32(truncated, up), down);
}
#undef OMNILRF_AVX2

__attribute__((target("avx2"))) size_t LatticeNodesAvx2(const Eigen::Vector2d* points, size_t n,
                                                        const LatticeTerms& t, std::int32_t* u,
                                                        std::int32_t* v, size_t* stored,
                                                        size_t* outside) {
  const __m256d c = _mm256_set1_pd(t.c), s = _mm256_set1_pd(t.s);
  const __m256d cx = _mm256_set1_pd(t.center_x), cy = _mm256_set1_pd(t.center_y);
  const __m256d ox = _mm256_set1_pd(t.origin_x), oy = _mm256_set1_pd(t.origin_y);
  const __m256d inv_res = _mm256_set1_pd(t.inv_res), far = _mm256_set1_pd(1e9);
  const __m256d magnitude = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7FFFFFFFFFFFFFFF));
  const __m128i one = _mm_set1_epi32(1), width = _mm_set1_epi32(t.width),
                height = _mm_set1_epi32(t.height);
  const double* xy = points->data();
  size_t k = 0, kept = *stored;
  for (; k + 4 <= n; k += 4) {
    const __m256d a = _mm256_loadu_pd(xy + 2 * k), b = _mm256_loadu_pd(xy + 2 * k + 4);
    const __m256d px = _mm256_permute4x64_pd(_mm256_unpacklo_pd(a, b), 0xD8);
    const __m256d py = _mm256_permute4x64_pd(_mm256_unpackhi_pd(a, b), 0xD8);
    const __m256d pu = _mm256_mul_pd(
        _mm256_sub_pd(_mm256_add_pd(_mm256_sub_pd(_mm256_mul_pd(c, px), _mm256_mul_pd(s, py)), cx),
                      ox),
        inv_res);
    const __m256d pv = _mm256_mul_pd(
        _mm256_sub_pd(_mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(s, px), _mm256_mul_pd(c, py)), cy),
                      oy),
        inv_res);
    // Near: |pu|, |pv| < 1e9 (NaN is not); far points are off the field.
    const __m256d near =
        _mm256_and_pd(_mm256_cmp_pd(_mm256_and_pd(pu, magnitude), far, _CMP_LT_OQ),
                      _mm256_cmp_pd(_mm256_and_pd(pv, magnitude), far, _CMP_LT_OQ));
    const __m256d nu = _mm256_and_pd(pu, near), nv = _mm256_and_pd(pv, near);
    // Halves away from zero, as Objective::LatticeNodes rounds.
    const __m128i tu = _mm256_cvttpd_epi32(nu), tv = _mm256_cvttpd_epi32(nv);
    const __m256d fu = _mm256_sub_pd(nu, _mm256_cvtepi32_pd(tu));
    const __m256d fv = _mm256_sub_pd(nv, _mm256_cvtepi32_pd(tv));
    const __m128i iu = Rounded(tu, fu), iv = Rounded(tv, fv);
    const __m128i on_field = _mm_and_si128(
        Ones(near),
        _mm_and_si128(_mm_and_si128(_mm_cmpgt_epi32(iu, _mm_sub_epi32(_mm_setzero_si128(), one)),
                                    _mm_cmpgt_epi32(iv, _mm_sub_epi32(_mm_setzero_si128(), one))),
                      _mm_and_si128(_mm_cmplt_epi32(iu, width), _mm_cmplt_epi32(iv, height))));
    alignas(16) std::int32_t us[4], vs[4], in[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(us), iu);
    _mm_store_si128(reinterpret_cast<__m128i*>(vs), iv);
    _mm_store_si128(reinterpret_cast<__m128i*>(in), on_field);
    for (int lane = 0; lane < 4; ++lane) {  // branch-free: every lane is written, kept or not
      u[kept] = us[lane];
      v[kept] = vs[lane];
      kept += in[lane] != 0;
    }
  }
  *outside += k - (kept - *stored);
  *stored = kept;
  return k;
}
#else
size_t LatticeNodesAvx2(const Eigen::Vector2d*, size_t, const LatticeTerms&, std::int32_t*,
                        std::int32_t*, size_t*, size_t*) {
  return 0;
}
size_t BilinearResidualsAvx2(const DistanceField&, const Eigen::Vector2d*, size_t, const double*,
                             double*, double*, double*) {
  return 0;
}
#endif

}  // namespace omnilrf::solvers::internal
