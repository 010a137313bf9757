#include "solvers/objective.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "models/core/error.h"
#include "solvers/option_schema.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define OMNILRF_X86_KERNELS 1
#endif

namespace omnilrf::solvers {
namespace {

constexpr size_t kLanes = 16;  // the widest kernel's step
// Packed node values are 16-bit fractions of τ: 0 … kQuantum ↔ 0 … τ (τ / 65535 ≈ 2.3 µm at the
// default 0.15 m, far below the field's own accuracy).
constexpr float kQuantum = 65535.0f;

// Catmull–Rom weights for fractional offset t in [0, 1) and their derivatives.
void CubicWeights(double t, double w[4], double dw[4]) {
  const double t2 = t * t, t3 = t2 * t;
  w[0] = 0.5 * (-t3 + 2.0 * t2 - t);
  w[1] = 0.5 * (3.0 * t3 - 5.0 * t2 + 2.0);
  w[2] = 0.5 * (-3.0 * t3 + 4.0 * t2 + t);
  w[3] = 0.5 * (t3 - t2);
  dw[0] = 0.5 * (-3.0 * t2 + 4.0 * t - 1.0);
  dw[1] = 0.5 * (9.0 * t2 - 10.0 * t);
  dw[2] = 0.5 * (-9.0 * t2 + 8.0 * t + 1.0);
  dw[3] = 0.5 * (3.0 * t2 - 2.0 * t);
}

// What the batch kernels read: the source as padded structure of arrays and the packed field
// (DistanceField::PackedCells), in packed-grid coordinates: u = 1 + (x − origin.x) / resolution.
struct KernelInput {
  const float* px;
  const float* py;
  const float* pw;  // 1 for a point, 0 for padding
  size_t n;         // a multiple of kLanes
  // The packed field (DistanceField::PackedCells), or null: then the kernels build the same
  // words on the fly from the node values (bit for bit the same costs, slower per pose, but no
  // packing, which costs as much as a few hundred poses on a large field).
  const std::uint64_t* cells;
  const float* values;  // the field's nodes, row-major, width × height
  int width;
  int height;
  float to_quanta;  // DistanceField::ToQuanta()
  int stride;       // packed cells per row (width + 1)
  float u_max;      // coordinates are clamped to [0, u_max] × [0, v_max], the τ border included
  float v_max;
};

// See Objective::EvaluateBatch.
constexpr std::int64_t kPackAfterPoses = 24;
// EvaluateBatchBelow compares a pose's partial sum with its bound every this many points.
constexpr size_t kBoundCheckPoints = 64;

constexpr std::uint64_t kFarCell = 0xFFFFFFFFFFFFFFFFull;  // four nodes at τ

// A node value in quanta, truncated: one product, so no compiler can fuse it differently in
// PackedCells and in the kernels' on-the-fly path, which agree bit for bit. `to_quanta` is
// (kQuantum + 0.5) / τ, so τ itself is kQuantum and every node is within one quantum.
inline std::uint32_t Quantise(float value, float to_quanta) {
  return static_cast<std::uint32_t>(std::min(value * to_quanta, kQuantum));
}

// Packed cell (c, r), from the packed field or built from the nodes.
inline std::uint64_t CellAt(const KernelInput& in, int c, int r) {
  if (in.cells) return in.cells[r * in.stride + c];
  if (c < 1 || r < 1 || c + 1 > in.width || r + 1 > in.height) return kFarCell;
  const float* node = in.values + (r - 1) * in.width + (c - 1);
  return static_cast<std::uint64_t>(Quantise(node[0], in.to_quanta)) |
         static_cast<std::uint64_t>(Quantise(node[1], in.to_quanta)) << 16 |
         static_cast<std::uint64_t>(Quantise(node[in.width], in.to_quanta)) << 32 |
         static_cast<std::uint64_t>(Quantise(node[in.width + 1], in.to_quanta)) << 48;
}
// One pose in packed-grid units: (u, v) = (a x − b y + tu, b x + a y + tv).
struct PoseTerms {
  float a, b, tu, tv;
};

// The reference kernel: Σ w_i q_i² with q the bilinear (or nearest) packed value, in quanta².
// Clamping instead of an inside test: every coordinate off the field lands in the all-τ border
// (NaN too: the comparisons below map it to 0). The vector kernels compute the same expression
// and agree with this one up to float rounding (tests/solvers/objective_test.cc).
template <bool kNearest>
void PortableKernel(const KernelInput& in, const PoseTerms* poses, size_t count, float* sums,
                    const float* bounds) {
  for (size_t k = 0; k < count; ++k) {
    const PoseTerms p = poses[k];
    float sum = 0.0f;
    for (size_t i = 0; i < in.n; ++i) {
      if (bounds && i % kBoundCheckPoints == 0 && sum >= bounds[k]) break;
      const float u = p.a * in.px[i] - p.b * in.py[i] + p.tu;
      const float v = p.b * in.px[i] + p.a * in.py[i] + p.tv;
      const float uc = std::min(u > 0.0f ? u : 0.0f, in.u_max);
      const float vc = std::min(v > 0.0f ? v : 0.0f, in.v_max);
      const int iu = static_cast<int>(uc);
      const int iv = static_cast<int>(vc);
      const std::uint64_t cell = CellAt(in, iu, iv);
      const float q00 = static_cast<float>(cell & 0xFFFF);
      float d = q00;
      if constexpr (!kNearest) {
        const float q10 = static_cast<float>((cell >> 16) & 0xFFFF);
        const float q01 = static_cast<float>((cell >> 32) & 0xFFFF);
        const float q11 = static_cast<float>(cell >> 48);
        const float fu = uc - static_cast<float>(iu);
        const float fv = vc - static_cast<float>(iv);
        const float d0 = q00 + fu * (q10 - q00);
        const float d1 = q01 + fu * (q11 - q01);
        d = d0 + fv * (d1 - d0);
      }
      sum += in.pw[i] * d * d;
    }
    sums[k] = sum;
  }
}

#ifdef OMNILRF_X86_KERNELS
// PortableKernel with AVX2 + FMA (8 points per step) and AVX-512F + BW (16 points per step). A
// bilinear lookup is one 64-bit gather element; the 16-bit nodes are de-interleaved by shuffles
// (AVX2) or word permutes (AVX-512).
// Gathers are the bound, so poses are evaluated in tiles of kTile that share the point loads
// (each pose still sums its points in the same order as alone, so a pose's cost does not depend
// on its batch). Compiled for these targets whatever -march says, and run only on CPUs that
// have them (ActiveBatchKernel).
constexpr int kTile = 4;  // 4 poses' terms and sums fit the 16 ymm registers of AVX2
// At most this many changed cells are loaded one by one instead of gathered.
constexpr int kFewLanes = 3;

#define OMNILRF_AVX2 __attribute__((target("avx2,fma"), always_inline)) inline
struct Avx2Pose {
  __m256 a, b, tu, tv;
};
// Distance in quanta of the points (x, y) at one pose.
// Quantise(node value at node + offset) for the valid lanes, kQuantum for the others.
OMNILRF_AVX2 __m256i Avx2Quanta(__m256i node, int offset, __m256i valid, const KernelInput& in) {
  const __m256 value = _mm256_mask_i32gather_ps(_mm256_setzero_ps(), in.values,
                                                _mm256_add_epi32(node, _mm256_set1_epi32(offset)),
                                                _mm256_castsi256_ps(valid), 4);
  const __m256i q = _mm256_cvttps_epi32(
      _mm256_min_ps(_mm256_mul_ps(value, _mm256_set1_ps(in.to_quanta)), _mm256_set1_ps(kQuantum)));
  return _mm256_blendv_epi8(_mm256_set1_epi32(0xFFFF), q, valid);
}

// CellAt for 8 points without a packed field: the same words, in gather order.
OMNILRF_AVX2 void Avx2NodeWords(__m256i c, __m256i r, const KernelInput& in, __m256i* g0,
                                __m256i* g1) {
  const __m256i none = _mm256_set1_epi32(-1);
  const __m256i i = _mm256_add_epi32(c, none), j = _mm256_add_epi32(r, none);  // field cell
  const __m256i valid =
      _mm256_and_si256(_mm256_and_si256(_mm256_cmpgt_epi32(i, none),
                                        _mm256_cmpgt_epi32(_mm256_set1_epi32(in.width - 1), i)),
                       _mm256_and_si256(_mm256_cmpgt_epi32(j, none),
                                        _mm256_cmpgt_epi32(_mm256_set1_epi32(in.height - 1), j)));
  const __m256i node = _mm256_add_epi32(_mm256_mullo_epi32(j, _mm256_set1_epi32(in.width)), i);
  const __m256i lo = _mm256_or_si256(Avx2Quanta(node, 0, valid, in),
                                     _mm256_slli_epi32(Avx2Quanta(node, 1, valid, in), 16));
  const __m256i hi =
      _mm256_or_si256(Avx2Quanta(node, in.width, valid, in),
                      _mm256_slli_epi32(Avx2Quanta(node, in.width + 1, valid, in), 16));
  *g0 = _mm256_unpacklo_epi32(lo, hi);  // points 0 1 4 5
  *g1 = _mm256_unpackhi_epi32(lo, hi);  // points 2 3 6 7
}

template <bool kNearest>
OMNILRF_AVX2 __m256 Avx2Distance(__m256 x, __m256 y, const Avx2Pose& p, const KernelInput& in) {
  const __m256 zero = _mm256_setzero_ps();
  const __m256 u = _mm256_fmadd_ps(p.a, x, _mm256_fnmadd_ps(p.b, y, p.tu));
  const __m256 v = _mm256_fmadd_ps(p.b, x, _mm256_fmadd_ps(p.a, y, p.tv));
  // max(u, 0) returns 0 for NaN, as the portable comparison does.
  const __m256 uc = _mm256_min_ps(_mm256_max_ps(u, zero), _mm256_set1_ps(in.u_max));
  const __m256 vc = _mm256_min_ps(_mm256_max_ps(v, zero), _mm256_set1_ps(in.v_max));
  const __m256i iu = _mm256_cvttps_epi32(uc);
  const __m256i iv = _mm256_cvttps_epi32(vc);
  // Gathering points (0 1 4 5) and (2 3 6 7) makes the shuffles return the points in order.
  const __m256i index = _mm256_permutevar8x32_epi32(
      _mm256_add_epi32(_mm256_mullo_epi32(iv, _mm256_set1_epi32(in.stride)), iu),
      _mm256_setr_epi32(0, 1, 4, 5, 2, 3, 6, 7));
  __m256i g0, g1;
  if (in.cells) {
    const auto* cells = reinterpret_cast<const long long*>(in.cells);
    g0 = _mm256_i32gather_epi64(cells, _mm256_castsi256_si128(index), 8);
    g1 = _mm256_i32gather_epi64(cells, _mm256_extracti128_si256(index, 1), 8);
  } else {
    Avx2NodeWords(iu, iv, in, &g0, &g1);
  }
  // 32-bit halves: low = (i, j) | (i+1, j) << 16, high = (i, j+1) | (i+1, j+1) << 16.
  const __m256i low16 = _mm256_set1_epi32(0xFFFF);
  const __m256 lo0 = _mm256_cvtepi32_ps(_mm256_and_si256(g0, low16));
  const __m256 lo1 = _mm256_cvtepi32_ps(_mm256_and_si256(g1, low16));
  const __m256 q00 = _mm256_shuffle_ps(lo0, lo1, _MM_SHUFFLE(2, 0, 2, 0));
  if constexpr (kNearest) return q00;
  const __m256 hi0 = _mm256_cvtepi32_ps(_mm256_srli_epi32(g0, 16));
  const __m256 hi1 = _mm256_cvtepi32_ps(_mm256_srli_epi32(g1, 16));
  const __m256 q01 = _mm256_shuffle_ps(lo0, lo1, _MM_SHUFFLE(3, 1, 3, 1));
  const __m256 q10 = _mm256_shuffle_ps(hi0, hi1, _MM_SHUFFLE(2, 0, 2, 0));
  const __m256 q11 = _mm256_shuffle_ps(hi0, hi1, _MM_SHUFFLE(3, 1, 3, 1));
  const __m256 fu = _mm256_sub_ps(uc, _mm256_cvtepi32_ps(iu));
  const __m256 fv = _mm256_sub_ps(vc, _mm256_cvtepi32_ps(iv));
  const __m256 d0 = _mm256_fmadd_ps(fu, _mm256_sub_ps(q10, q00), q00);
  const __m256 d1 = _mm256_fmadd_ps(fu, _mm256_sub_ps(q11, q01), q01);
  return _mm256_fmadd_ps(fv, _mm256_sub_ps(d1, d0), d0);
}

OMNILRF_AVX2 float Avx2Sum(__m256 lanes) {
  const __m128 half = _mm_add_ps(_mm256_castps256_ps128(lanes), _mm256_extractf128_ps(lanes, 1));
  const __m128 pair = _mm_add_ps(half, _mm_movehl_ps(half, half));
  return _mm_cvtss_f32(_mm_add_ss(pair, _mm_shuffle_ps(pair, pair, 1)));
}

// A tile of poses over all points; with kBounded (one pose) it stops once the pose's partial sum
// reaches `bound`: every term is >= 0 and rounding is monotone, so the full sum would too.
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
  for (size_t i = 0; i < in.n; i += 8) {
    if constexpr (kBounded) {
      if (i % kBoundCheckPoints == 0 && i > 0 && Avx2Sum(sum[0]) >= bound) break;
    }
    const __m256 x = _mm256_loadu_ps(in.px + i);
    const __m256 y = _mm256_loadu_ps(in.py + i);
    const __m256 w = _mm256_loadu_ps(in.pw + i);
    for (int t = 0; t < kPoses; ++t) {
      const __m256 d = Avx2Distance<kNearest>(x, y, p[t], in);
      sum[t] = _mm256_fmadd_ps(_mm256_mul_ps(w, d), d, sum[t]);
    }
  }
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

// Quantise(node value at node + offset) for the valid lanes, kQuantum for the others.
OMNILRF_AVX512 __m512i Avx512Quanta(__m512i node, int offset, __mmask16 valid,
                                    const KernelInput& in) {
  const __m512 value = _mm512_mask_i32gather_ps(
      _mm512_setzero_ps(), valid, _mm512_add_epi32(node, _mm512_set1_epi32(offset)), in.values, 4);
  const __m512i q = _mm512_cvttps_epi32(
      _mm512_min_ps(_mm512_mul_ps(value, _mm512_set1_ps(in.to_quanta)), _mm512_set1_ps(kQuantum)));
  return _mm512_mask_mov_epi32(_mm512_set1_epi32(0xFFFF), valid, q);
}

// The 16 points' cell words, in point order: points 0–7 in g0, 8–15 in g1, each 64-bit word the
// nodes (i, j), (i+1, j), (i, j+1), (i+1, j+1) as 16-bit quanta, lowest first (CellAt).
struct Avx512Cells {
  __m512i g0, g1;
};

// CellAt for 16 points without a packed field.
OMNILRF_AVX512 Avx512Cells Avx512NodeCells(const Avx512Lookup& l, const KernelInput& in) {
  const __m512i one = _mm512_set1_epi32(1);
  const __m512i i = _mm512_sub_epi32(_mm512_cvttps_epi32(l.fu), one);  // field cell
  const __m512i j = _mm512_sub_epi32(_mm512_cvttps_epi32(l.fv), one);
  const __mmask16 valid = _mm512_cmpge_epi32_mask(i, _mm512_setzero_si512()) &
                          _mm512_cmplt_epi32_mask(i, _mm512_set1_epi32(in.width - 1)) &
                          _mm512_cmpge_epi32_mask(j, _mm512_setzero_si512()) &
                          _mm512_cmplt_epi32_mask(j, _mm512_set1_epi32(in.height - 1));
  const __m512i node = _mm512_add_epi32(_mm512_mullo_epi32(j, _mm512_set1_epi32(in.width)), i);
  // Per point: low = (i, j) | (i+1, j) << 16, high = (i, j+1) | (i+1, j+1) << 16; interleaved
  // into 64-bit words low | high << 32.
  const __m512i low = _mm512_or_si512(Avx512Quanta(node, 0, valid, in),
                                      _mm512_slli_epi32(Avx512Quanta(node, 1, valid, in), 16));
  const __m512i high =
      _mm512_or_si512(Avx512Quanta(node, in.width, valid, in),
                      _mm512_slli_epi32(Avx512Quanta(node, in.width + 1, valid, in), 16));
  const __m512i first = _mm512_setr_epi32(0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23);
  const __m512i second = _mm512_add_epi32(first, _mm512_set1_epi32(8));
  return {_mm512_permutex2var_epi32(low, first, high),
          _mm512_permutex2var_epi32(low, second, high)};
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
#undef OMNILRF_AVX2
#undef OMNILRF_AVX512
#endif  // OMNILRF_X86_KERNELS

// sin and cos of n angles at once: Cody–Waite reduction by π/2 and the polynomials of fdlibm's
// __kernel_sin / __kernel_cos, branch-free so that the loop vectorises (the libm calls were a
// tenth of a 180-point evaluation). Within 1e-15 of std::sin / std::cos for |θ| ≤ 1e5 — the
// pose terms are single precision — and those are used beyond, and for NaN.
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

bool DetectKernel(BatchKernel kernel) {
  switch (kernel) {
    case BatchKernel::kPortable:
      return true;
#ifdef OMNILRF_X86_KERNELS
    case BatchKernel::kAvx2:
      __builtin_cpu_init();
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case BatchKernel::kAvx512:
      __builtin_cpu_init();
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
             __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#endif
    default:
      return false;
  }
}

// Whether this CPU runs `kernel`, detected once.
bool CpuHas(BatchKernel kernel) {
  static const bool has[3] = {DetectKernel(BatchKernel::kPortable),
                              DetectKernel(BatchKernel::kAvx2), DetectKernel(BatchKernel::kAvx512)};
  const auto k = static_cast<size_t>(kernel);
  return k < 3 && has[k];
}

// Sums of the `count` poses into `sums`; with `bounds`, a pose whose partial sum reaches its
// bound stops there (see Objective::EvaluateBatchBelow).
void RunKernel(BatchKernel kernel, bool nearest, const KernelInput& in, const PoseTerms* poses,
               size_t count, float* sums, const float* bounds = nullptr) {
#ifdef OMNILRF_X86_KERNELS
  if (kernel == BatchKernel::kAvx512) {
    nearest ? Avx512Kernel<true>(in, poses, count, sums, bounds)
            : Avx512Kernel<false>(in, poses, count, sums, bounds);
    return;
  }
  if (kernel == BatchKernel::kAvx2) {
    nearest ? Avx2Kernel<true>(in, poses, count, sums, bounds)
            : Avx2Kernel<false>(in, poses, count, sums, bounds);
    return;
  }
#endif
  nearest ? PortableKernel<true>(in, poses, count, sums, bounds)
          : PortableKernel<false>(in, poses, count, sums, bounds);
}

}  // namespace

BatchKernel ActiveBatchKernel() {
  static const BatchKernel kernel = CpuHas(BatchKernel::kAvx512) ? BatchKernel::kAvx512
                                    : CpuHas(BatchKernel::kAvx2) ? BatchKernel::kAvx2
                                                                 : BatchKernel::kPortable;
  return kernel;
}

bool BatchKernelAvailable(BatchKernel kernel) { return CpuHas(kernel); }

const char* ToString(BatchKernel kernel) {
  switch (kernel) {
    case BatchKernel::kPortable:
      return "portable";
    case BatchKernel::kAvx2:
      return "avx2";
    case BatchKernel::kAvx512:
      return "avx512";
  }
  return "?";
}

const char* ToString(Interpolation interpolation) {
  switch (interpolation) {
    case Interpolation::kNearest:
      return "nearest";
    case Interpolation::kBilinear:
      return "bilinear";
    case Interpolation::kBicubic:
      return "bicubic";
  }
  return "?";
}

bool FromString(std::string_view text, Interpolation* interpolation) {
  for (Interpolation candidate :
       {Interpolation::kNearest, Interpolation::kBilinear, Interpolation::kBicubic}) {
    if (text == ToString(candidate)) {
      *interpolation = candidate;
      return true;
    }
  }
  return false;
}

std::string KnownValues(Interpolation) { return "nearest, bilinear, bicubic"; }

void ObjectiveOptions::Validate() const {
  using internal::Require;
  constexpr std::string_view kOwner = "ObjectiveOptions";
  Require(std::isfinite(resolution_meters) && resolution_meters > 0.0, kOwner, "resolution_meters",
          resolution_meters, "> 0");
  Require(std::isfinite(truncation_meters) && truncation_meters >= resolution_meters, kOwner,
          "truncation_meters", truncation_meters, ">= resolution_meters");
  Require(std::isfinite(max_segment_gap_meters) && max_segment_gap_meters >= 0.0, kOwner,
          "max_segment_gap_meters", max_segment_gap_meters, ">= 0");
  Require(std::isfinite(simplify_tolerance_meters) && simplify_tolerance_meters >= 0.0, kOwner,
          "simplify_tolerance_meters", simplify_tolerance_meters, ">= 0");
  Require(max_range_meters > 0.0, kOwner, "max_range_meters", max_range_meters, "> 0");
  Require(max_cells >= 64, kOwner, "max_cells", max_cells, ">= 64");
}

DistanceField::DistanceField(std::span<const Eigen::Vector2d> reference,
                             const ObjectiveOptions& options)
    : truncation_(options.truncation_meters) {
  options.Validate();
  std::vector<Eigen::Vector2d> points;
  points.reserve(reference.size());
  const double max_range2 = options.max_range_meters * options.max_range_meters;
  for (const Eigen::Vector2d& p : reference) {
    if (std::isfinite(p.x()) && std::isfinite(p.y()) && p.squaredNorm() <= max_range2) {
      points.push_back(p);
    }
  }
  if (points.empty()) {
    throw core::InvalidInput("DistanceField: no finite reference point within max_range");
  }
  Eigen::Vector2d low = points.front(), high = points.front();
  for (const Eigen::Vector2d& p : points) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  resolution_ = options.resolution_meters;
  auto size_for = [&](double resolution, int* w, int* h) {
    const double margin = truncation_ + 2.0 * resolution;
    *w = static_cast<int>(std::ceil((high.x() - low.x() + 2.0 * margin) / resolution)) + 1;
    *h = static_cast<int>(std::ceil((high.y() - low.y() + 2.0 * margin) / resolution)) + 1;
  };
  size_for(resolution_, &width_, &height_);
  while (static_cast<double>(width_) * height_ > options.max_cells) {
    resolution_ *= std::sqrt(static_cast<double>(width_) * height_ / options.max_cells) * 1.01;
    size_for(resolution_, &width_, &height_);
  }
  const double margin = truncation_ + 2.0 * resolution_;
  origin_x_ = low.x() - margin;
  origin_y_ = low.y() - margin;

  const float tau2 = static_cast<float>(truncation_ * truncation_);
  values_.assign(static_cast<size_t>(width_) * height_, tau2);
  const double inv_res = 1.0 / resolution_;
  const double gap2 = options.max_segment_gap_meters * options.max_segment_gap_meters;

  // Squared distance to segment a–b (a point when a == b) for the nodes within τ of it: per row,
  // only the x-interval the capsule can reach (a long diagonal wall would otherwise sweep its
  // whole bounding box).
  auto rasterise = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const double tau = truncation_;
    const int j0 = std::max(
        0, static_cast<int>(std::floor((std::min(a.y(), b.y()) - tau - origin_y_) * inv_res)));
    const int j1 =
        std::min(height_ - 1,
                 static_cast<int>(std::ceil((std::max(a.y(), b.y()) + tau - origin_y_) * inv_res)));
    const float ax = static_cast<float>(a.x() - origin_x_),
                ay = static_cast<float>(a.y() - origin_y_);
    const float ex = static_cast<float>(b.x() - a.x()), ey = static_cast<float>(b.y() - a.y());
    const float e2 = ex * ex + ey * ey;
    const float inv_e2 = e2 > 0.0f ? 1.0f / e2 : 0.0f;
    const float res = static_cast<float>(resolution_);
    const double dy_seg = b.y() - a.y();
    for (int j = j0; j <= j1; ++j) {
      const double y = origin_y_ + j * resolution_;
      // Parameter range of the segment within τ of this row, then its x-range ± τ.
      double s0 = 0.0, s1 = 1.0;
      if (std::abs(dy_seg) > 1e-12) {
        s0 = (y - tau - a.y()) / dy_seg;
        s1 = (y + tau - a.y()) / dy_seg;
        if (s0 > s1) std::swap(s0, s1);
        s0 = std::max(s0, 0.0);
        s1 = std::min(s1, 1.0);
        if (s0 > s1) continue;
      }
      const double xa = a.x() + s0 * (b.x() - a.x()), xb = a.x() + s1 * (b.x() - a.x());
      const int i0 =
          std::max(0, static_cast<int>(std::floor((std::min(xa, xb) - tau - origin_x_) * inv_res)));
      const int i1 = std::min(
          width_ - 1, static_cast<int>(std::ceil((std::max(xa, xb) + tau - origin_x_) * inv_res)));
      float* row = values_.data() + static_cast<size_t>(j) * width_;
      const float qy = static_cast<float>(j) * res - ay;
      for (int i = i0; i <= i1; ++i) {
        const float qx = static_cast<float>(i) * res - ax;
        const float t = std::clamp((qx * ex + qy * ey) * inv_e2, 0.0f, 1.0f);
        const float dx = qx - t * ex, dy = qy - t * ey;
        row[i] = std::min(row[i], dx * dx + dy * dy);
      }
    }
  };
  // Runs of consecutive points closer than the gap, simplified greedily into segments that stay
  // within `simplify_tolerance_meters` of every point they replace: indoor walls become a few long
  // segments, and each node is computed a few times instead of once per beam.
  const size_t n = points.size();
  const double tolerance2 = options.simplify_tolerance_meters * options.simplify_tolerance_meters;
  auto within = [&](size_t first, size_t last) {
    const Eigen::Vector2d e = points[last] - points[first];
    const double e2 = e.squaredNorm();
    for (size_t k = first + 1; k < last; ++k) {
      const Eigen::Vector2d q = points[k] - points[first];
      const double t = e2 > 0.0 ? std::clamp(q.dot(e) / e2, 0.0, 1.0) : 0.0;
      if ((q - t * e).squaredNorm() > tolerance2) return false;
    }
    return true;
  };
  size_t k = 0;
  while (k < n) {
    if (k + 1 >= n || (points[k + 1] - points[k]).squaredNorm() > gap2) {
      rasterise(points[k], points[k]);  // an isolated point
      ++k;
      continue;
    }
    size_t end = k + 1;
    while (end + 1 < n && (points[end + 1] - points[end]).squaredNorm() <= gap2 &&
           within(k, end + 1)) {
      ++end;
    }
    rasterise(points[k], points[end]);
    k = end;  // the next run starts at this run's end point
    if (k + 1 >= n || (points[k + 1] - points[k]).squaredNorm() > gap2) ++k;
  }
  for (float& value : values_) value = std::sqrt(value);
}

DistanceField DistanceField::FromValues(int width, int height, double resolution_meters,
                                        const Eigen::Vector2d& origin, double truncation_meters,
                                        std::vector<float> values) {
  if (width < 2 || height < 2 || values.size() != static_cast<size_t>(width) * height ||
      !(resolution_meters > 0.0) || !(truncation_meters > 0.0)) {
    throw core::InvalidInput(
        "DistanceField::FromValues: need width, height >= 2, width*height "
        "values, positive resolution and truncation");
  }
  DistanceField field;
  field.width_ = width;
  field.height_ = height;
  field.resolution_ = resolution_meters;
  field.truncation_ = truncation_meters;
  field.origin_x_ = origin.x();
  field.origin_y_ = origin.y();
  const float tau = static_cast<float>(truncation_meters);
  for (float& value : values) value = std::clamp(value, 0.0f, tau);
  field.values_ = std::move(values);
  return field;
}

const std::vector<float>& DistanceField::PaddedSquaredValues(int pad) const {
  if (pad != padded_pad_) {
    const int pw = width_ + 2 * pad;
    const float tau2 = static_cast<float>(truncation_ * truncation_);
    padded_squared_.assign(static_cast<size_t>(pw) * (height_ + 2 * pad), tau2);
    for (int j = 0; j < height_; ++j) {
      const float* row = values_.data() + static_cast<size_t>(j) * width_;
      float* out = padded_squared_.data() + static_cast<size_t>(j + pad) * pw + pad;
      for (int i = 0; i < width_; ++i) out[i] = row[i] * row[i];
    }
    padded_pad_ = pad;
  }
  return padded_squared_;
}

std::int64_t DistanceField::CountPosesForPacking(size_t poses) const {
  poses_evaluated_ += static_cast<std::int64_t>(poses);
  return poses_evaluated_;
}

float DistanceField::ToQuanta() const {
  return (kQuantum + 0.5f) / static_cast<float>(truncation_);
}

const std::vector<std::uint64_t>& DistanceField::PackedCells() const {
  if (packed_cells_.empty()) {
    const float to_quanta = ToQuanta();
    // Packed cell (c, r) is field cell (c − 1, r − 1); the border (c or r = 0, c = width,
    // r = height) is all τ, and so are the field's last column and row, which have no cell.
    const int stride = width_ + 1;
    packed_cells_.resize(static_cast<size_t>(stride) * (height_ + 1));
    std::fill_n(packed_cells_.begin(), stride, kFarCell);
    std::vector<std::uint64_t> row(static_cast<size_t>(width_)), next(row.size());
    for (int i = 0; i < width_; ++i) next[i] = Quantise(values_[i], to_quanta);
    for (int j = 0; j + 1 < height_; ++j) {
      std::swap(row, next);
      const float* source = values_.data() + static_cast<size_t>(j + 1) * width_;
      for (int i = 0; i < width_; ++i) next[i] = Quantise(source[i], to_quanta);
      std::uint64_t* out = packed_cells_.data() + static_cast<size_t>(j + 1) * stride;
      out[0] = kFarCell;
      for (int i = 0; i + 1 < width_; ++i) {
        out[i + 1] = row[i] | row[i + 1] << 16 | next[i] << 32 | next[i + 1] << 48;
      }
      out[width_] = kFarCell;
    }
    std::fill_n(packed_cells_.end() - stride, stride, kFarCell);
  }
  return packed_cells_;
}

double DistanceField::Interpolate(double x, double y, Interpolation interpolation, double* d_dx,
                                  double* d_dy) const {
  const double u = (x - origin_x_) / resolution_;
  const double v = (y - origin_y_) / resolution_;
  if (d_dx) *d_dx = 0.0;
  if (d_dy) *d_dy = 0.0;
  if (!(u >= 0.0 && v >= 0.0 && u < width_ - 1 && v < height_ - 1)) return truncation_;
  const int i = static_cast<int>(u);
  const int j = static_cast<int>(v);
  const double fu = u - i, fv = v - j;
  if (interpolation == Interpolation::kNearest) {
    return At(fu < 0.5 ? i : i + 1, fv < 0.5 ? j : j + 1);
  }
  if (interpolation == Interpolation::kBicubic && i >= 1 && j >= 1 && i + 2 < width_ &&
      j + 2 < height_) {
    double wu[4], dwu[4], wv[4], dwv[4];
    CubicWeights(fu, wu, dwu);
    CubicWeights(fv, wv, dwv);
    double value = 0.0, du = 0.0, dv = 0.0;
    for (int b = 0; b < 4; ++b) {
      double row = 0.0, drow = 0.0;
      for (int a = 0; a < 4; ++a) {
        const double node = At(i - 1 + a, j - 1 + b);
        row += wu[a] * node;
        drow += dwu[a] * node;
      }
      value += wv[b] * row;
      du += wv[b] * drow;
      dv += dwv[b] * row;
    }
    // Catmull–Rom overshoots near the surface and the truncation; clamped values are flat.
    const bool clamped = value < 0.0 || value > truncation_;
    if (d_dx) *d_dx = clamped ? 0.0 : du / resolution_;
    if (d_dy) *d_dy = clamped ? 0.0 : dv / resolution_;
    return std::clamp(value, 0.0, truncation_);
  }
  const double d00 = At(i, j), d10 = At(i + 1, j), d01 = At(i, j + 1), d11 = At(i + 1, j + 1);
  if (d_dx) *d_dx = ((1.0 - fv) * (d10 - d00) + fv * (d11 - d01)) / resolution_;
  if (d_dy) *d_dy = ((1.0 - fu) * (d01 - d00) + fu * (d11 - d10)) / resolution_;
  return (1.0 - fv) * ((1.0 - fu) * d00 + fu * d10) + fv * ((1.0 - fu) * d01 + fu * d11);
}

Objective::Objective(std::span<const Eigen::Vector2d> reference,
                     std::span<const Eigen::Vector2d> source, const ObjectiveOptions& options,
                     EvaluationCounter* counter)
    : options_(options),
      owned_field_(std::make_unique<DistanceField>(reference, options)),
      field_(owned_field_.get()),
      counter_(counter) {
  options_.truncation_meters = field_->truncation_meters();
  SetSource(source);
}

Objective::Objective(const DistanceField* field, std::span<const Eigen::Vector2d> source,
                     const ObjectiveOptions& options, EvaluationCounter* counter)
    : options_(options), field_(field), counter_(counter) {
  options_.truncation_meters = field_->truncation_meters();
  SetSource(source);
}

void Objective::SetSource(std::span<const Eigen::Vector2d> source) {
  source_.clear();
  for (const Eigen::Vector2d& p : source) {
    if (std::isfinite(p.x()) && std::isfinite(p.y())) source_.push_back(p);
  }
  if (source_.empty()) throw core::InvalidInput("Objective: no finite source point");
  const size_t padded = (source_.size() + kLanes - 1) / kLanes * kLanes;
  source_x_.assign(padded, 0.0f);
  source_y_.assign(padded, 0.0f);
  source_weight_.assign(padded, 0.0f);
  // The kernels' arrays hold the points farthest first: a far point moves most with θ, so its
  // term is on average the largest, and EvaluateBatchBelow's partial sums reach their bound
  // sooner (every sum adds the same terms in this one order, so all evaluation paths agree).
  std::vector<size_t> order(source_.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return source_[a].squaredNorm() > source_[b].squaredNorm();
  });
  for (size_t k = 0; k < order.size(); ++k) {
    source_x_[k] = static_cast<float>(source_[order[k]].x());
    source_y_[k] = static_cast<float>(source_[order[k]].y());
    source_weight_[k] = 1.0f;
  }
}

void Objective::CountEvaluation(std::int64_t poses) const {
  own_evaluations_ += poses;
  if (counter_) {
    counter_->pose_evaluations += poses;
    counter_->point_evaluations += poses * static_cast<std::int64_t>(source_.size());
  }
}

double Objective::Evaluate(const core::Pose2& pose) const {
  if (options_.interpolation != Interpolation::kBicubic) {
    // The batch kernel, so that single and batch evaluations agree exactly.
    const double x = pose.x(), y = pose.y(), theta = pose.theta();
    double cost = 0.0;
    EvaluateBatch({&x, 1}, {&y, 1}, {&theta, 1}, {&cost, 1});
    return cost;
  }
  CountEvaluation();
  const double c = std::cos(pose.theta()), s = std::sin(pose.theta());
  double sum = 0.0;
  for (const Eigen::Vector2d& p : source_) {
    const double d = field_->Interpolate(c * p.x() - s * p.y() + pose.x(),
                                         s * p.x() + c * p.y() + pose.y(), options_.interpolation);
    sum += d * d;
  }
  return sum / static_cast<double>(source_.size());
}

void Objective::EvaluateBatch(std::span<const double> x, std::span<const double> y,
                              std::span<const double> theta, std::span<double> costs) const {
  EvaluateBatch(x, y, theta, costs, ActiveBatchKernel());
}

void Objective::EvaluateBatch(std::span<const double> x, std::span<const double> y,
                              std::span<const double> theta, std::span<double> costs,
                              BatchKernel kernel) const {
  RunBatch(x, y, theta, nullptr, costs, kernel);
}

void Objective::EvaluateBatchBelow(std::span<const double> x, std::span<const double> y,
                                   std::span<const double> theta, std::span<const double> bounds,
                                   std::span<double> costs, BatchKernel kernel) const {
  if (bounds.size() != x.size()) {
    throw core::InvalidInput("Objective::EvaluateBatchBelow: spans of different lengths");
  }
  RunBatch(x, y, theta, bounds.data(), costs, kernel);
}

void Objective::RunBatch(std::span<const double> x, std::span<const double> y,
                         std::span<const double> theta, const double* bounds,
                         std::span<double> costs, BatchKernel kernel) const {
  if (y.size() != x.size() || theta.size() != x.size() || costs.size() != x.size()) {
    throw core::InvalidInput("Objective::EvaluateBatch: spans of different lengths");
  }
  if (!CpuHas(kernel)) {
    throw core::InvalidInput(std::string("Objective::EvaluateBatch: this CPU cannot run the ") +
                             ToString(kernel) + " kernel");
  }
  CountEvaluation(static_cast<std::int64_t>(x.size()));
  const DistanceField& field = *field_;
  // Pack the field once it has served kPackAfterPoses poses: before, the nodes are read
  // directly (the same costs, bit for bit), so a match that only scores a few poses does not
  // pay for packing a large field.
  const bool packed = field.CountPosesForPacking(x.size()) >= kPackAfterPoses;
  const KernelInput in{.px = source_x_.data(),
                       .py = source_y_.data(),
                       .pw = source_weight_.data(),
                       .n = source_x_.size(),
                       .cells = packed ? field.PackedCells().data() : nullptr,
                       .values = field.values().data(),
                       .width = field.width(),
                       .height = field.height(),
                       .to_quanta = field.ToQuanta(),
                       .stride = field.width() + 1,
                       .u_max = static_cast<float>(field.width()),
                       .v_max = static_cast<float>(field.height())};
  const double inv_res = 1.0 / field.resolution_meters();
  const Eigen::Vector2d origin = field.origin();
  const bool nearest = options_.interpolation == Interpolation::kNearest;
  // + 1 for the packed grid's border; nearest rounds to the closest node.
  const double offset = nearest ? 1.5 : 1.0;
  // Quanta² → m², and the mean over the real (unpadded) points.
  const double quantum = field.truncation_meters() / kQuantum;
  const double to_cost = quantum * quantum / static_cast<double>(source_.size());
  constexpr size_t kChunk = 64;
  PoseTerms poses[kChunk];
  float sums[kChunk], sum_bounds[kChunk];
  double sines[kChunk], cosines[kChunk];
  for (size_t first = 0; first < x.size(); first += kChunk) {
    const size_t count = std::min(kChunk, x.size() - first);
    SinCos(theta.data() + first, count, sines, cosines);
    for (size_t k = 0; k < count; ++k) {
      const size_t q = first + k;
      poses[k] = {.a = static_cast<float>(cosines[k] * inv_res),
                  .b = static_cast<float>(sines[k] * inv_res),
                  .tu = static_cast<float>((x[q] - origin.x()) * inv_res + offset),
                  .tv = static_cast<float>((y[q] - origin.y()) * inv_res + offset)};
    }
    if (bounds) {
      // The smallest float sum whose cost reaches the bound: a partial sum there proves it.
      for (size_t k = 0; k < count; ++k) {
        const double bound = bounds[first + k], q = bound / to_cost;
        float b = std::numeric_limits<float>::infinity();  // NaN, +inf, beyond float: no bound
        if (q < 1e38) {
          b = static_cast<float>(std::max(q, 0.0));
          while (static_cast<double>(b) * to_cost < bound) b = std::nextafter(b, 1e38f);
        }
        sum_bounds[k] = b;
      }
    }
    RunKernel(kernel, nearest, in, poses, count, sums, bounds ? sum_bounds : nullptr);
    for (size_t k = 0; k < count; ++k) costs[first + k] = static_cast<double>(sums[k]) * to_cost;
  }
}

void Objective::EvaluateLattice(const core::Pose2& center, int half_cells,
                                std::span<double> costs) const {
  const int h = half_cells;
  const int side = 2 * h + 1;
  if (h < 0 || costs.size() != static_cast<size_t>(side) * side) {
    throw core::InvalidInput("Objective::EvaluateLattice: costs must hold (2h+1)^2 values");
  }
  CountEvaluation(static_cast<std::int64_t>(side) * side);
  const DistanceField& field = *field_;
  const std::vector<float>& padded = field.PaddedSquaredValues(h);
  const int pw = field.width() + 2 * h;
  const double inv_res = 1.0 / field.resolution_meters();
  const double c = std::cos(center.theta()), s = std::sin(center.theta());
  const float tau2 = static_cast<float>(max_cost());
  std::vector<float> acc(static_cast<size_t>(side) * side, 0.0f);
  float outside = 0.0f;  // points whose every lattice pose is off the field
  for (const Eigen::Vector2d& p : source_) {
    const double u = (c * p.x() - s * p.y() + center.x() - field.origin().x()) * inv_res;
    const double v = (s * p.x() + c * p.y() + center.y() - field.origin().y()) * inv_res;
    const long iu = std::lround(u), iv = std::lround(v);
    // Within the unpadded grid the whole (2h+1)² block lies inside the padded one.
    if (iu < 0 || iv < 0 || iu >= field.width() || iv >= field.height()) {
      outside += tau2;  // approximation: treated as off the field for the whole block
      continue;
    }
    const float* base = padded.data() + static_cast<size_t>(iv) * pw + static_cast<size_t>(iu);
    for (int j = 0; j < side; ++j) {
      const float* row = base + static_cast<size_t>(j) * pw;
      float* out = acc.data() + static_cast<size_t>(j) * side;
      for (int i = 0; i < side; ++i) out[i] += row[i];
    }
  }
  const double inv_n = 1.0 / static_cast<double>(source_.size());
  for (size_t k = 0; k < acc.size(); ++k) costs[k] = (acc[k] + outside) * inv_n;
}

double Objective::EvaluateWithGradient(const core::Pose2& pose, Eigen::Vector3d* gradient) const {
  CountEvaluation();
  const double c = std::cos(pose.theta()), s = std::sin(pose.theta());
  double sum = 0.0;
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  for (const Eigen::Vector2d& p : source_) {
    double ddx, ddy;
    const double d =
        field_->Interpolate(c * p.x() - s * p.y() + pose.x(), s * p.x() + c * p.y() + pose.y(),
                            options_.interpolation, &ddx, &ddy);
    sum += d * d;
    g.x() += d * ddx;
    g.y() += d * ddy;
    g.z() += d * (ddx * (-s * p.x() - c * p.y()) + ddy * (c * p.x() - s * p.y()));
  }
  const double inv_n = 1.0 / static_cast<double>(source_.size());
  if (gradient) *gradient = (2.0 * inv_n) * g;
  return sum * inv_n;
}

void Objective::Residuals(const core::Pose2& pose, Eigen::VectorXd* residuals,
                          Eigen::MatrixX3d* jacobian) const {
  CountEvaluation();
  const double c = std::cos(pose.theta()), s = std::sin(pose.theta());
  const Eigen::Index n = static_cast<Eigen::Index>(source_.size());
  residuals->resize(n);
  if (jacobian) jacobian->resize(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector2d& p = source_[static_cast<size_t>(i)];
    double ddx, ddy;
    (*residuals)(i) =
        field_->Interpolate(c * p.x() - s * p.y() + pose.x(), s * p.x() + c * p.y() + pose.y(),
                            options_.interpolation, &ddx, &ddy);
    if (jacobian) {
      (*jacobian)(i, 0) = ddx;
      (*jacobian)(i, 1) = ddy;
      (*jacobian)(i, 2) = ddx * (-s * p.x() - c * p.y()) + ddy * (c * p.x() - s * p.y());
    }
  }
}

}  // namespace omnilrf::solvers
