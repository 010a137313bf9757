// The AVX-512F + BW batch kernel: PortableKernel 16 points per step; a bilinear lookup is one
// 64-bit gather element and each 16-bit node is unpacked by one word permute. Compiled for
// AVX-512 by function attributes whatever -march says; run only where CpuHas(kAvx512).
#include "solvers/batch_kernels.h"

#ifdef OMNILRF_X86_KERNELS
#include <immintrin.h>
#endif

namespace omnilrf::solvers::internal {

#ifdef OMNILRF_X86_KERNELS
namespace {

// GCC 12's AVX-512 headers start some intrinsics from a deliberately undefined vector.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#define OMNILRF_AVX512 __attribute__((target("avx512f,avx512bw,avx2,fma"), always_inline)) inline
struct Avx512Pose {
  __m512 a, b, tu, tv;
};
// The cells of 16 points at one pose, and where in them the points fall.
struct Avx512Lookup {
  __m512 uc, vc;  // packed-grid coordinates, clamped
  __m512 fu, fv;  // their floors (the cell) and …
  __m512i index;  // … that cell's word per point, in point order
};
// KernelInput's loop invariants as vectors, read once per tile rather than once per step.
struct Avx512Grid {
  __m512 u_max, v_max, stride;
};
OMNILRF_AVX512 Avx512Grid Avx512GridOf(const KernelInput& in) {
  return {_mm512_set1_ps(in.u_max), _mm512_set1_ps(in.v_max),
          _mm512_set1_ps(static_cast<float>(in.stride))};
}
OMNILRF_AVX512 Avx512Lookup Avx512Locate(__m512 x, __m512 y, const Avx512Pose& p,
                                         const Avx512Grid& grid) {
  const __m512 zero = _mm512_setzero_ps();
  const __m512 u = _mm512_fmadd_ps(p.a, x, _mm512_fnmadd_ps(p.b, y, p.tu));
  const __m512 v = _mm512_fmadd_ps(p.b, x, _mm512_fmadd_ps(p.a, y, p.tv));
  Avx512Lookup l;
  l.uc = _mm512_min_ps(_mm512_max_ps(u, zero), grid.u_max);
  l.vc = _mm512_min_ps(_mm512_max_ps(v, zero), grid.v_max);
  constexpr int kFloor = _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC;
  l.fu = _mm512_roundscale_ps(l.uc, kFloor);
  l.fv = _mm512_roundscale_ps(l.vc, kFloor);
  // Row × stride + column in single precision: exact, as the packed grid has < 2^24 words.
  l.index = _mm512_cvttps_epi32(_mm512_fmadd_ps(l.fv, grid.stride, l.fu));
  return l;
}

// The 16 points' cell words, in point order: points 0–7 in g0, 8–15 in g1, each 64-bit word the
// nodes (i, j), (i+1, j), (i, j+1), (i+1, j+1) as 16-bit quanta, lowest first (CellAt).
struct Avx512Cells {
  __m512i g0, g1;
};

// CellAt for 16 points without a packed field.
OMNILRF_AVX512 Avx512Cells Avx512NodeCells(const Avx512Lookup& l, const KernelInput& in) {
  alignas(64) std::int32_t cs[16], rs[16];
  alignas(64) std::uint64_t words[16];
  _mm512_store_si512(cs, _mm512_cvttps_epi32(l.fu));
  _mm512_store_si512(rs, _mm512_cvttps_epi32(l.fv));
  CellsAt(in, cs, rs, 16, words);
  return {_mm512_load_si512(words), _mm512_load_si512(words + 8)};
}

// Node `node` (0–3) of the 16 points' words as floats 2^23 + q, exactly: one word permute puts
// each 16-bit q under the exponent word 0x4B00, which it takes (unselected) from the index
// vector, so no mask, shift or conversion is needed. Differences of two such values are exact.
OMNILRF_AVX512 __m512 Avx512Biased(const Avx512Cells& c, int node) {
  // Dword k: word 4k + node of g0:g1 (point k's word) below 0x4B00.
  const __m512i index = _mm512_add_epi32(
      _mm512_setr_epi32(0x4B000000, 0x4B000004, 0x4B000008, 0x4B00000C, 0x4B000010, 0x4B000014,
                        0x4B000018, 0x4B00001C, 0x4B000020, 0x4B000024, 0x4B000028, 0x4B00002C,
                        0x4B000030, 0x4B000034, 0x4B000038, 0x4B00003C),
      _mm512_set1_epi32(node));
  return _mm512_castsi512_ps(_mm512_mask2_permutex2var_epi16(c.g0, index, 0x55555555u, c.g1));
}

// Distance in quanta of the 16 points from their cells' words.
template <bool kNearest>
OMNILRF_AVX512 __m512 Avx512Interpolate(const Avx512Lookup& l, const Avx512Cells& c) {
  const __m512 bias = _mm512_set1_ps(0x1.0p23f);
  const __m512 b00 = Avx512Biased(c, 0);
  const __m512 q00 = _mm512_sub_ps(b00, bias);
  if constexpr (kNearest) return q00;
  const __m512 b10 = Avx512Biased(c, 1), b01 = Avx512Biased(c, 2), b11 = Avx512Biased(c, 3);
  const __m512 q01 = _mm512_sub_ps(b01, bias);
  const __m512 fu = _mm512_sub_ps(l.uc, l.fu);
  const __m512 fv = _mm512_sub_ps(l.vc, l.fv);
  // b10 − b00 = q10 − q00 and b11 − b01 = q11 − q01, exactly.
  const __m512 d0 = _mm512_fmadd_ps(fu, _mm512_sub_ps(b10, b00), q00);
  const __m512 d1 = _mm512_fmadd_ps(fu, _mm512_sub_ps(b11, b01), q01);
  return _mm512_fmadd_ps(fv, _mm512_sub_ps(d1, d0), d0);
}

// One step of 16 points for a tile of poses: adds each pose's terms to its sum. Poses of a
// converging swarm put most points in the same cells, so a pose gathers only the cells that
// differ from the previous pose's (the result is the same as gathering all of them). kPacked:
// the cells come from the packed field, otherwise they are built from the nodes. kWeighted: the
// last step, the only one that holds padding (weight 0); the others skip the weights (a weight
// of 1 changes no bit).
template <bool kNearest, int kPoses, bool kPacked, bool kWeighted>
OMNILRF_AVX512 void Avx512Step(const KernelInput& in, const Avx512Grid& grid, const Avx512Pose* p,
                               size_t i, __m512* sum) {
  const auto* cells = reinterpret_cast<const long long*>(in.cells);
  const __m512 x = _mm512_loadu_ps(in.px + i);
  const __m512 y = _mm512_loadu_ps(in.py + i);
  __m512i g0 = _mm512_setzero_si512(), g1 = _mm512_setzero_si512();
  __m512i previous = _mm512_set1_epi32(-1);  // no cell
  for (int t = 0; t < kPoses; ++t) {
    const Avx512Lookup l = Avx512Locate(x, y, p[t], grid);
    if constexpr (!kPacked) {
      const Avx512Cells built = Avx512NodeCells(l, in);
      g0 = built.g0;
      g1 = built.g1;
    } else if constexpr (kPoses == 1) {
      g0 = _mm512_i32gather_epi64(_mm512_castsi512_si256(l.index), cells, 8);
      g1 = _mm512_i32gather_epi64(_mm512_extracti64x4_epi64(l.index, 1), cells, 8);
    } else {
      const __mmask16 differs = _mm512_cmpneq_epi32_mask(l.index, previous);
      previous = l.index;
      if (differs != 0 && _mm_popcnt_u32(differs) <= kFewLanes) {
        // A few cells changed: load them one by one, cheaper than a gather.
        alignas(64) std::int32_t index[16];
        _mm512_store_si512(index, l.index);
        for (unsigned m = differs; m != 0; m &= m - 1) {
          const int lane = __builtin_ctz(m);
          const __m512i cell = _mm512_set1_epi64(cells[index[lane]]);
          if (lane < 8) {
            g0 = _mm512_mask_mov_epi64(g0, static_cast<__mmask8>(1u << lane), cell);
          } else {
            g1 = _mm512_mask_mov_epi64(g1, static_cast<__mmask8>(1u << (lane - 8)), cell);
          }
        }
      } else if (differs != 0) {
        g0 = _mm512_mask_i32gather_epi64(g0, static_cast<__mmask8>(differs),
                                         _mm512_castsi512_si256(l.index), cells, 8);
        g1 = _mm512_mask_i32gather_epi64(g1, static_cast<__mmask8>(differs >> 8),
                                         _mm512_extracti64x4_epi64(l.index, 1), cells, 8);
      }
    }
    const __m512 d = Avx512Interpolate<kNearest>(l, {g0, g1});
    if constexpr (kWeighted) {
      sum[t] = _mm512_fmadd_ps(_mm512_mul_ps(_mm512_loadu_ps(in.pw + i), d), d, sum[t]);
    } else {
      sum[t] = _mm512_fmadd_ps(d, d, sum[t]);
    }
  }
}

// A tile of poses over all points. With kBounded (one pose) it stops once the pose's partial sum
// reaches `bound`, checked after every kBoundCheckPoints points while points remain: every term
// is >= 0 and rounding is monotone, so the full sum would reach it too.
template <bool kNearest, int kPoses, bool kPacked, bool kBounded = false>
OMNILRF_AVX512 void Avx512Tile(const KernelInput& in, const PoseTerms* poses, float* sums,
                               float bound = 0.0f) {
  static_assert(!kBounded || kPoses == 1);
  Avx512Pose p[kPoses];
  __m512 sum[kPoses];
  for (int t = 0; t < kPoses; ++t) {
    p[t] = {_mm512_set1_ps(poses[t].a), _mm512_set1_ps(poses[t].b), _mm512_set1_ps(poses[t].tu),
            _mm512_set1_ps(poses[t].tv)};
    sum[t] = _mm512_setzero_ps();
  }
  const Avx512Grid grid = Avx512GridOf(in);
  const size_t last = in.n - 16;  // n is a positive multiple of 16
  size_t i = 0;
  if constexpr (kBounded) {
    while (i + kBoundCheckPoints <= last) {
      for (const size_t end = i + kBoundCheckPoints; i < end; i += 16) {
        Avx512Step<kNearest, 1, kPacked, false>(in, grid, p, i, sum);
      }
      const float partial = _mm512_reduce_add_ps(sum[0]);
      if (partial >= bound) {
        sums[0] = partial;
        return;
      }
    }
  }
  for (; i < last; i += 16) Avx512Step<kNearest, kPoses, kPacked, false>(in, grid, p, i, sum);
  Avx512Step<kNearest, kPoses, kPacked, true>(in, grid, p, last, sum);
  for (int t = 0; t < kPoses; ++t) sums[t] = _mm512_reduce_add_ps(sum[t]);
}

template <bool kNearest, bool kPacked>
OMNILRF_AVX512 void Avx512Tiles(const KernelInput& in, const PoseTerms* poses, size_t count,
                                float* sums, const float* bounds) {
  if (in.n == 0) {  // not reached (an Objective has a source point); the tiles assume n >= 16
    std::fill_n(sums, count, 0.0f);
    return;
  }
  if (bounds) {
    for (size_t k = 0; k < count; ++k) {
      Avx512Tile<kNearest, 1, kPacked, true>(in, poses + k, sums + k, bounds[k]);
    }
    return;
  }
  size_t k = 0;
  for (; k + kTile <= count; k += kTile) {
    Avx512Tile<kNearest, kTile, kPacked>(in, poses + k, sums + k);
  }
  for (; k < count; ++k) Avx512Tile<kNearest, 1, kPacked>(in, poses + k, sums + k);
}

template <bool kNearest>
__attribute__((target("avx512f,avx512bw,avx2,fma"))) void Avx512Kernel(const KernelInput& in,
                                                                       const PoseTerms* poses,
                                                                       size_t count, float* sums,
                                                                       const float* bounds) {
  in.cells ? Avx512Tiles<kNearest, true>(in, poses, count, sums, bounds)
           : Avx512Tiles<kNearest, false>(in, poses, count, sums, bounds);
}

#pragma GCC diagnostic pop
#undef OMNILRF_AVX512

}  // namespace

void Avx512Sums(bool nearest, const KernelInput& in, const PoseTerms* poses, size_t count,
                float* sums, const float* bounds) {
  nearest ? Avx512Kernel<true>(in, poses, count, sums, bounds)
          : Avx512Kernel<false>(in, poses, count, sums, bounds);
}
#else
void Avx512Sums(bool nearest, const KernelInput& in, const PoseTerms* poses, size_t count,
                float* sums, const float* bounds) {
  PortableSums(nearest, in, poses, count, sums, bounds);
}
#endif

}  // namespace omnilrf::solvers::internal
