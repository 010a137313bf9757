// The batch kernels behind Objective (internal to solvers/; objective.h is the public face):
// what they read, the packed cell words, and one entry per instruction set. The portable kernel
// is the reference; the AVX2 + FMA (batch_kernels_avx2.cc) and AVX-512F + BW
// (batch_kernels_avx512.cc) kernels compute the same expression, bit for bit the same costs
// (tests/solvers/objective_test.cc). Each vector file is compiled for its target whatever
// -march says (function attributes), and runs only on CPUs that have it (CpuHas).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "solvers/objective.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define OMNILRF_X86_KERNELS 1
#endif

namespace omnilrf::solvers::internal {

constexpr size_t kLanes = 16;  // the widest kernel's step
// Packed node values are 16-bit fractions of τ: 0 … kQuantum ↔ 0 … τ (τ / 65535 ≈ 2.3 µm at the
// default 0.15 m, far below the field's own accuracy).
constexpr float kQuantum = 65535.0f;

// What the batch kernels read: the source as padded structure of arrays and the packed field
// (DistanceField::PackedCells), in packed-grid coordinates: u = 1 + (x − origin.x) / resolution.
struct KernelInput {
  const float* px;
  const float* py;
  const float* pw;  // 1 for a point, 0 for padding
  size_t n;         // a multiple of kLanes
  // The packed field (DistanceField::PackedCells), or null: then the kernels build the same
  // words on the fly from the field's nodes (bit for bit the same costs, slower per pose, but no
  // packing, which costs as much as a few hundred poses on a large field).
  const std::uint64_t* cells;
  const DistanceField* field;  // its nodes (DistanceField::At), width × height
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
  const DistanceField& f = *in.field;
  return static_cast<std::uint64_t>(Quantise(f.At(c - 1, r - 1), in.to_quanta)) |
         static_cast<std::uint64_t>(Quantise(f.At(c, r - 1), in.to_quanta)) << 16 |
         static_cast<std::uint64_t>(Quantise(f.At(c - 1, r), in.to_quanta)) << 32 |
         static_cast<std::uint64_t>(Quantise(f.At(c, r), in.to_quanta)) << 48;
}

// CellAt for `count` lanes: the vector kernels' path without a packed field (a few poses only).
inline void CellsAt(const KernelInput& in, const std::int32_t* c, const std::int32_t* r, int count,
                    std::uint64_t* words) {
  for (int k = 0; k < count; ++k) words[k] = CellAt(in, c[k], r[k]);
}

// One pose in packed-grid units: (u, v) = (a x − b y + tu, b x + a y + tv).
struct PoseTerms {
  float a, b, tu, tv;
};

#ifdef OMNILRF_X86_KERNELS
// Gathers are the bound, so poses are evaluated in tiles of kTile that share the point loads
// (each pose still sums its points in the same order as alone, so a pose's cost does not depend
// on its batch).
constexpr int kTile = 4;  // 4 poses' terms and sums fit the 16 ymm registers of AVX2
// At most this many changed cells are loaded one by one instead of gathered.
constexpr int kFewLanes = 3;
#endif

// Sums of the `count` poses into `sums`, Σ w_i q_i² in quanta²; with `bounds`, a pose whose
// partial sum reaches its bound stops there (see Objective::EvaluateBatchBelow).
void PortableSums(bool nearest, const KernelInput& in, const PoseTerms* poses, size_t count,
                  float* sums, const float* bounds);
void Avx2Sums(bool nearest, const KernelInput& in, const PoseTerms* poses, size_t count,
              float* sums, const float* bounds);
void Avx512Sums(bool nearest, const KernelInput& in, const PoseTerms* poses, size_t count,
                float* sums, const float* bounds);

// Objective::Residuals on a bilinear field for points [0, k) of `points`, k the largest multiple
// of four <= n, returned: r[i] = field.BilinearWithGradient(x_i, y_i, &gx[i], &gy[i]) at
// (x_i, y_i) = (c p.x − s p.y + tx, s p.x + c p.y + ty), pose = {c, s, tx, ty}, bit for bit. AVX2
// (the caller checks CpuHas(kAvx2)); 0 where the vector kernels are not compiled.
size_t BilinearResidualsAvx2(const DistanceField& field, const Eigen::Vector2d* points, size_t n,
                             const double pose[4], double* r, double* gx, double* gy);

// One segment's capsule in one field row, in the field's frame (m, single precision): the segment
// starts at (ax, ay) and runs along (ex, ey), 1 / |e|² (0 for a point), the cell, and the row's
// y − ay.
struct CapsuleRow {
  float ax, ex, ey, inv_e2, res, qy;
};
// Nodes [i0, i1] of one field row, whose tiles (columns first, first + kTileSize, …; count of
// them) hold the row at base + offsets[t]: each becomes min(itself, squared distance to the
// segment). Every version computes the same operations in the same order, so the same bits (a
// −0 in the clamp becomes +0, which changes no distance). The field's rasterisation
// (DistanceField's constructor), here so that tests can hold the versions against each other.
using RowKernel = void (*)(float* base, const size_t* offsets, int count, int first, int i0, int i1,
                           const CapsuleRow& c);

void CapsuleRowPortable(float* base, const size_t* offsets, int count, int first, int i0, int i1,
                        const CapsuleRow& c);
// AVX2, a tile row (8 nodes) per step; where the CPU has it (CpuHas(kAvx2)).
void CapsuleRowAvx2(float* base, const size_t* offsets, int count, int first, int i0, int i1,
                    const CapsuleRow& c);

// Objective::LatticeNodes' terms: the heading's cos and sin, the centre, the field's origin and
// 1 / cell, its nodes.
struct LatticeTerms {
  double c, s, center_x, center_y, origin_x, origin_y, inv_res;
  int width, height;
};
// Objective::LatticeNodes for points [0, k) of `points`, k the largest multiple of four <= n,
// returned: the nodes of the points on the field appended at u[*stored], v[*stored] (in point
// order, *stored counting them), *outside counting the others; bit for bit the scalar pass. AVX2
// (the caller checks CpuHas(kAvx2)); 0 where the vector kernels are not compiled.
size_t LatticeNodesAvx2(const Eigen::Vector2d* points, size_t n, const LatticeTerms& t,
                        std::int32_t* u, std::int32_t* v, size_t* stored, size_t* outside);

// Whether this CPU runs `kernel`, detected once.
bool CpuHas(BatchKernel kernel);
// The sums with `kernel` (which the CPU must have).
void RunKernel(BatchKernel kernel, bool nearest, const KernelInput& in, const PoseTerms* poses,
               size_t count, float* sums, const float* bounds = nullptr);

}  // namespace omnilrf::solvers::internal
