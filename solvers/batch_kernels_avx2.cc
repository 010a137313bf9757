// The AVX2 + FMA batch kernel: PortableKernel 8 points per step; a bilinear lookup is one 64-bit
// gather element and the 16-bit nodes are de-interleaved by shuffles. Compiled for AVX2 + FMA by
// function attributes whatever -march says; run only where CpuHas(kAvx2).
#include "solvers/batch_kernels.h"

#ifdef OMNILRF_X86_KERNELS
#include <immintrin.h>
#endif

namespace omnilrf::solvers::internal {

#ifdef OMNILRF_X86_KERNELS
namespace {

#define OMNILRF_AVX2 __attribute__((target("avx2,fma"), always_inline)) inline
struct Avx2Pose {
  __m256 a, b, tu, tv;
};
// CellAt for 8 points without a packed field: the same words, in gather order.
OMNILRF_AVX2 void Avx2NodeWords(__m256i c, __m256i r, const KernelInput& in, __m256i* g0,
                                __m256i* g1) {
  alignas(32) std::int32_t cs[8], rs[8];
  alignas(32) std::uint64_t words[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(cs), c);
  _mm256_store_si256(reinterpret_cast<__m256i*>(rs), r);
  CellsAt(in, cs, rs, 8, words);
  const auto word = [&](int k) { return static_cast<long long>(words[k]); };
  *g0 = _mm256_setr_epi64x(word(0), word(1), word(4), word(5));  // points 0 1 4 5
  *g1 = _mm256_setr_epi64x(word(2), word(3), word(6), word(7));  // points 2 3 6 7
}

// KernelInput's loop invariants as vectors, read once per tile rather than once per step.
struct Avx2Grid {
  __m256 u_max, v_max, stride;
};
OMNILRF_AVX2 Avx2Grid Avx2GridOf(const KernelInput& in) {
  return {_mm256_set1_ps(in.u_max), _mm256_set1_ps(in.v_max),
          _mm256_set1_ps(static_cast<float>(in.stride))};
}

// Distance in quanta of the points (x, y) at one pose.
template <bool kNearest>
OMNILRF_AVX2 __m256 Avx2Distance(__m256 x, __m256 y, const Avx2Pose& p, const Avx2Grid& grid,
                                 const KernelInput& in) {
  const __m256 zero = _mm256_setzero_ps();
  const __m256 u = _mm256_fmadd_ps(p.a, x, _mm256_fnmadd_ps(p.b, y, p.tu));
  const __m256 v = _mm256_fmadd_ps(p.b, x, _mm256_fmadd_ps(p.a, y, p.tv));
  // max(u, 0) returns 0 for NaN, as the portable comparison does.
  const __m256 uc = _mm256_min_ps(_mm256_max_ps(u, zero), grid.u_max);
  const __m256 vc = _mm256_min_ps(_mm256_max_ps(v, zero), grid.v_max);
  const __m256i iu = _mm256_cvttps_epi32(uc);
  const __m256i iv = _mm256_cvttps_epi32(vc);
  const __m256 fiu = _mm256_cvtepi32_ps(iu), fiv = _mm256_cvtepi32_ps(iv);
  // Points (0 1 4 5) in g0 and (2 3 6 7) in g1 make the shuffles return the points in order.
  __m256i g0, g1;
  if (in.cells) {
    // Eight scalar loads: on AMD Zen 2 they beat two vpgatherdq (measured, bench_solvers).
    // Unsigned, so an index needs no sign extension before it addresses (the cells are >= 0).
    alignas(32) std::uint32_t index[8];
    // Row × stride + column in single precision: exact, as the packed grid has < 2^24 words.
    _mm256_store_si256(reinterpret_cast<__m256i*>(index),
                       _mm256_cvttps_epi32(_mm256_fmadd_ps(fiv, grid.stride, fiu)));
    const auto* cells = reinterpret_cast<const long long*>(in.cells);
    g0 = _mm256_setr_epi64x(cells[index[0]], cells[index[1]], cells[index[4]], cells[index[5]]);
    g1 = _mm256_setr_epi64x(cells[index[2]], cells[index[3]], cells[index[6]], cells[index[7]]);
  } else {
    Avx2NodeWords(iu, iv, in, &g0, &g1);
  }
  // 32-bit halves: low = (i, j) | (i+1, j) << 16, high = (i, j+1) | (i+1, j+1) << 16, the
  // points in order after one shuffle each.
  const __m256i low = _mm256_castps_si256(
      _mm256_shuffle_ps(_mm256_castsi256_ps(g0), _mm256_castsi256_ps(g1), _MM_SHUFFLE(2, 0, 2, 0)));
  // Each 16-bit node as the float 2^23 + q, exactly: its word under the exponent word 0x4B00
  // (a blend or an or, no conversion); differences of two such values are exact.
  const __m256i bias = _mm256_set1_epi32(0x4B000000);
  const __m256 b00 = _mm256_castsi256_ps(_mm256_blend_epi16(low, bias, 0xAA));
  const __m256 bias_f = _mm256_castsi256_ps(bias);
  const __m256 q00 = _mm256_sub_ps(b00, bias_f);
  if constexpr (kNearest) return q00;
  const __m256i high = _mm256_castps_si256(
      _mm256_shuffle_ps(_mm256_castsi256_ps(g0), _mm256_castsi256_ps(g1), _MM_SHUFFLE(3, 1, 3, 1)));
  const __m256 b10 = _mm256_castsi256_ps(_mm256_or_si256(_mm256_srli_epi32(low, 16), bias));
  const __m256 b01 = _mm256_castsi256_ps(_mm256_blend_epi16(high, bias, 0xAA));
  const __m256 b11 = _mm256_castsi256_ps(_mm256_or_si256(_mm256_srli_epi32(high, 16), bias));
  const __m256 q01 = _mm256_sub_ps(b01, bias_f);
  const __m256 fu = _mm256_sub_ps(uc, fiu);
  const __m256 fv = _mm256_sub_ps(vc, fiv);
  // b10 − b00 = q10 − q00 and b11 − b01 = q11 − q01, exactly.
  const __m256 d0 = _mm256_fmadd_ps(fu, _mm256_sub_ps(b10, b00), q00);
  const __m256 d1 = _mm256_fmadd_ps(fu, _mm256_sub_ps(b11, b01), q01);
  return _mm256_fmadd_ps(fv, _mm256_sub_ps(d1, d0), d0);
}

OMNILRF_AVX2 float Avx2Sum(__m256 lanes) {
  const __m128 half = _mm_add_ps(_mm256_castps256_ps128(lanes), _mm256_extractf128_ps(lanes, 1));
  const __m128 pair = _mm_add_ps(half, _mm_movehl_ps(half, half));
  return _mm_cvtss_f32(_mm_add_ss(pair, _mm_shuffle_ps(pair, pair, 1)));
}

// Points [i, end) of a tile of poses added to their sums.
template <bool kNearest, int kPoses>
OMNILRF_AVX2 void Avx2Steps(const KernelInput& in, const Avx2Grid& grid, const Avx2Pose* p,
                            size_t i, size_t end, __m256* sum) {
  for (; i < end; i += 8) {
    const __m256 x = _mm256_loadu_ps(in.px + i);
    const __m256 y = _mm256_loadu_ps(in.py + i);
    const __m256 w = _mm256_loadu_ps(in.pw + i);
    for (int t = 0; t < kPoses; ++t) {
      const __m256 d = Avx2Distance<kNearest>(x, y, p[t], grid, in);
      sum[t] = _mm256_fmadd_ps(_mm256_mul_ps(w, d), d, sum[t]);
    }
  }
}

// A tile of poses over all points. With kBounded (one pose) it stops once the pose's partial sum
// reaches `bound`, checked after every kBoundCheckPoints points while points remain: every term
// is >= 0 and rounding is monotone, so the full sum would reach it too.
template <bool kNearest, int kPoses, bool kBounded = false>
OMNILRF_AVX2 void Avx2Tile(const KernelInput& in, const PoseTerms* poses, float* sums,
                           float bound = 0.0f) {
  static_assert(!kBounded || kPoses == 1);
  Avx2Pose p[kPoses];
  __m256 sum[kPoses];
  for (int t = 0; t < kPoses; ++t) {
    p[t] = {_mm256_set1_ps(poses[t].a), _mm256_set1_ps(poses[t].b), _mm256_set1_ps(poses[t].tu),
            _mm256_set1_ps(poses[t].tv)};
    sum[t] = _mm256_setzero_ps();
  }
  const Avx2Grid grid = Avx2GridOf(in);
  size_t i = 0;
  if constexpr (kBounded) {
    for (; i + kBoundCheckPoints < in.n; i += kBoundCheckPoints) {
      Avx2Steps<kNearest, 1>(in, grid, p, i, i + kBoundCheckPoints, sum);
      const float partial = Avx2Sum(sum[0]);
      if (partial >= bound) {
        sums[0] = partial;
        return;
      }
    }
  }
  Avx2Steps<kNearest, kPoses>(in, grid, p, i, in.n, sum);
  for (int t = 0; t < kPoses; ++t) sums[t] = Avx2Sum(sum[t]);
}

template <bool kNearest>
__attribute__((target("avx2,fma"))) void Avx2Kernel(const KernelInput& in, const PoseTerms* poses,
                                                    size_t count, float* sums,
                                                    const float* bounds) {
  if (bounds) {
    for (size_t k = 0; k < count; ++k) {
      Avx2Tile<kNearest, 1, true>(in, poses + k, sums + k, bounds[k]);
    }
    return;
  }
  size_t k = 0;
  for (; k + kTile <= count; k += kTile) Avx2Tile<kNearest, kTile>(in, poses + k, sums + k);
  for (; k < count; ++k) Avx2Tile<kNearest, 1>(in, poses + k, sums + k);
}

#undef OMNILRF_AVX2

}  // namespace

void Avx2Sums(bool nearest, const KernelInput& in, const PoseTerms* poses, size_t count,
              float* sums, const float* bounds) {
  nearest ? Avx2Kernel<true>(in, poses, count, sums, bounds)
          : Avx2Kernel<false>(in, poses, count, sums, bounds);
}
#else
void Avx2Sums(bool nearest, const KernelInput& in, const PoseTerms* poses, size_t count,
              float* sums, const float* bounds) {
  PortableSums(nearest, in, poses, count, sums, bounds);
}
#endif

}  // namespace omnilrf::solvers::internal
