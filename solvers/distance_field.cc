#include "solvers/distance_field.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#ifdef __SSE2__
#include <immintrin.h>
#endif

#include "models/core/error.h"
#include "models/core/option_schema.h"
#include "solvers/batch_kernels.h"

namespace omnilrf::solvers {
namespace {

using internal::CapsuleRow;
using internal::CapsuleRowAvx2;
using internal::CapsuleRowPortable;
using internal::CpuHas;
using internal::kFarCell;
using internal::kQuantum;
using internal::Quantise;
using internal::RowKernel;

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

// Every value's square root, correctly rounded as std::sqrt, four at a time where SSE2 is (it
// is on every x86-64; std::sqrt's errno semantics keep the compiler from vectorising it). Most
// stored nodes are still τ² (`far`), whose root is the same constant: four of them are stored
// without a square root.
void SquareRoots(std::vector<float>& values, float far) {
  size_t k = 0;
#ifdef __SSE2__
  const __m128 far4 = _mm_set1_ps(far), root4 = _mm_sqrt_ps(far4);
  for (; k + 4 <= values.size(); k += 4) {
    const __m128 v = _mm_loadu_ps(values.data() + k);
    const bool all_far = _mm_movemask_ps(_mm_cmpneq_ps(v, far4)) == 0;
    _mm_storeu_ps(values.data() + k, all_far ? root4 : _mm_sqrt_ps(v));
  }
#endif
  for (; k < values.size(); ++k) values[k] = std::sqrt(values[k]);
}

#ifdef OMNILRF_X86_KERNELS
// SquareRoots eight at a time, without a branch (vsqrtps is correctly rounded too).
__attribute__((target("avx2"))) void SquareRootsAvx2(std::vector<float>& values) {
  size_t k = 0;
  for (; k + 8 <= values.size(); k += 8) {
    _mm256_storeu_ps(values.data() + k, _mm256_sqrt_ps(_mm256_loadu_ps(values.data() + k)));
  }
  for (; k < values.size(); ++k) values[k] = std::sqrt(values[k]);
}
#endif

}  // namespace

namespace internal {
void CapsuleRowPortable(float* base, const size_t* offsets, int count, int first, int i0, int i1,
                        const CapsuleRow& c) {
  constexpr int kSize = DistanceField::kTileSize;
  for (int t = 0; t < count; ++t, first += kSize) {
    float* row = base + offsets[t];
    const int lo = std::max(i0 - first, 0), hi = std::min(i1 - first, kSize - 1);
#ifdef __SSE2__
    for (int x = lo & ~3; x <= hi; x += 4) {  // four nodes per step, the lanes of [lo, hi] only
      const __m128i lanes = _mm_add_epi32(_mm_set1_epi32(x), _mm_setr_epi32(0, 1, 2, 3));
      const __m128 qx =
          _mm_sub_ps(_mm_mul_ps(_mm_cvtepi32_ps(_mm_add_epi32(lanes, _mm_set1_epi32(first))),
                                _mm_set1_ps(c.res)),
                     _mm_set1_ps(c.ax));
      const __m128 projected =
          _mm_mul_ps(_mm_add_ps(_mm_mul_ps(qx, _mm_set1_ps(c.ex)),
                                _mm_mul_ps(_mm_set1_ps(c.qy), _mm_set1_ps(c.ey))),
                     _mm_set1_ps(c.inv_e2));
      const __m128 s = _mm_min_ps(_mm_max_ps(projected, _mm_setzero_ps()), _mm_set1_ps(1.0f));
      const __m128 dx = _mm_sub_ps(qx, _mm_mul_ps(s, _mm_set1_ps(c.ex)));
      const __m128 dy = _mm_sub_ps(_mm_set1_ps(c.qy), _mm_mul_ps(s, _mm_set1_ps(c.ey)));
      const __m128 d2 = _mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy));
      const __m128 old = _mm_loadu_ps(row + x);
      const __m128 in_range =
          _mm_castsi128_ps(_mm_and_si128(_mm_cmpgt_epi32(lanes, _mm_set1_epi32(lo - 1)),
                                         _mm_cmplt_epi32(lanes, _mm_set1_epi32(hi + 1))));
      const __m128 take = _mm_and_ps(in_range, _mm_cmplt_ps(d2, old));
      _mm_storeu_ps(row + x, _mm_or_ps(_mm_and_ps(take, d2), _mm_andnot_ps(take, old)));
    }
#else
    for (int x = lo; x <= hi; ++x) {
      const float qx = static_cast<float>(first + x) * c.res - c.ax;
      const float s = std::clamp((qx * c.ex + c.qy * c.ey) * c.inv_e2, 0.0f, 1.0f);
      const float dx = qx - s * c.ex, dy = c.qy - s * c.ey;
      row[x] = std::min(row[x], dx * dx + dy * dy);
    }
#endif
  }
}

#ifdef OMNILRF_X86_KERNELS
// A tile row (kTileSize = 8 nodes) per step. No FMA in the target: nothing can be fused.
__attribute__((target("avx2"))) void CapsuleRowAvx2(float* base, const size_t* offsets, int count,
                                                    int first, int i0, int i1,
                                                    const CapsuleRow& c) {
  static_assert(DistanceField::kTileSize == 8);
  const __m256i lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256 res = _mm256_set1_ps(c.res), ax = _mm256_set1_ps(c.ax);
  const __m256 ex = _mm256_set1_ps(c.ex), ey = _mm256_set1_ps(c.ey);
  const __m256 qy = _mm256_set1_ps(c.qy), qy_ey = _mm256_mul_ps(qy, ey);
  const __m256 inv_e2 = _mm256_set1_ps(c.inv_e2), one = _mm256_set1_ps(1.0f);
  for (int t = 0; t < count; ++t, first += 8) {
    float* row = base + offsets[t];
    const int lo = std::max(i0 - first, 0), hi = std::min(i1 - first, 7);
    const __m256 qx = _mm256_sub_ps(
        _mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_add_epi32(lanes, _mm256_set1_epi32(first))), res),
        ax);
    const __m256 projected = _mm256_mul_ps(_mm256_add_ps(_mm256_mul_ps(qx, ex), qy_ey), inv_e2);
    const __m256 s = _mm256_min_ps(_mm256_max_ps(projected, _mm256_setzero_ps()), one);
    const __m256 dx = _mm256_sub_ps(qx, _mm256_mul_ps(s, ex));
    const __m256 dy = _mm256_sub_ps(qy, _mm256_mul_ps(s, ey));
    const __m256 d2 = _mm256_add_ps(_mm256_mul_ps(dx, dx), _mm256_mul_ps(dy, dy));
    const __m256 old = _mm256_loadu_ps(row);
    const __m256 in_range =
        _mm256_castsi256_ps(_mm256_and_si256(_mm256_cmpgt_epi32(lanes, _mm256_set1_epi32(lo - 1)),
                                             _mm256_cmpgt_epi32(_mm256_set1_epi32(hi + 1), lanes)));
    const __m256 take = _mm256_and_ps(in_range, _mm256_cmp_ps(d2, old, _CMP_LT_OQ));
    _mm256_storeu_ps(row, _mm256_blendv_ps(old, d2, take));
  }
}
#else
void CapsuleRowAvx2(float* base, const size_t* offsets, int count, int first, int i0, int i1,
                    const CapsuleRow& c) {
  CapsuleRowPortable(base, offsets, count, first, i0, i1, c);
}
#endif

}  // namespace internal

namespace {

// What the rasterisation writes into: the field's grid and its tile storage.
struct RasterGrid {
  double origin_x, origin_y, resolution, inv_res, tau;
  int width, height, tiles_x;
  float tau2;  // a new tile's nodes
  std::vector<std::int32_t>* directory;
  std::vector<float>* tiles;
  size_t* row_offsets;  // scratch: tiles_x + 1
  size_t used_tiles;    // tiles in use (the storage may hold more, all τ²)
};

// Squared distance to segment a–b (a point when a == b) for the nodes within τ of it: per row,
// only the x-interval the capsule can reach (a long diagonal wall would otherwise sweep its
// whole bounding box), tile by tile. Compiled twice (RasteriseSegmentPortable and, with SSE4.1's
// rounding and the AVX2 row kernel, RasteriseSegmentAvx2): the same operations, the same bits.
template <bool kAvx2>
[[gnu::always_inline]] inline void RasteriseSegment(RasterGrid& g, const Eigen::Vector2d& a,
                                                    const Eigen::Vector2d& b) {
  constexpr int kShift = DistanceField::kTileShift, kMask = DistanceField::kTileMask;
  const double tau = g.tau;
  const int j0 = std::max(
      0, static_cast<int>(std::floor((std::min(a.y(), b.y()) - tau - g.origin_y) * g.inv_res)));
  const int j1 = std::min(
      g.height - 1,
      static_cast<int>(std::ceil((std::max(a.y(), b.y()) + tau - g.origin_y) * g.inv_res)));
  const float ax = static_cast<float>(a.x() - g.origin_x),
              ay = static_cast<float>(a.y() - g.origin_y);
  const float ex = static_cast<float>(b.x() - a.x()), ey = static_cast<float>(b.y() - a.y());
  const float e2 = ex * ex + ey * ey;
  const float inv_e2 = e2 > 0.0f ? 1.0f / e2 : 0.0f;
  const float res = static_cast<float>(g.resolution);
  CapsuleRow capsule{.ax = ax, .ex = ex, .ey = ey, .inv_e2 = inv_e2, .res = res, .qy = 0.0f};
  const double dy_seg = b.y() - a.y();
  for (int j = j0; j <= j1; ++j) {
    const double y = g.origin_y + j * g.resolution;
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
    const int i0 = std::max(
        0, static_cast<int>(std::floor((std::min(xa, xb) - tau - g.origin_x) * g.inv_res)));
    const int i1 =
        std::min(g.width - 1,
                 static_cast<int>(std::ceil((std::max(xa, xb) + tau - g.origin_x) * g.inv_res)));
    if (i0 > i1) continue;
    // The row's tiles (allocated first: allocating may move the storage), then its nodes.
    int count = 0;
    const size_t tile_row = static_cast<size_t>(j >> kShift) * static_cast<size_t>(g.tiles_x);
    const size_t within = static_cast<size_t>((j & kMask) << kShift);
    for (int first = i0 & ~kMask; first <= i1; first += DistanceField::kTileSize) {
      std::int32_t& tile = (*g.directory)[tile_row + static_cast<size_t>(first >> kShift)];
      if (tile == 0) {  // as DistanceField::TileFor
        // Storage grows by many tiles at a time (the unused ones are cut at the end).
        if (g.used_tiles * DistanceField::kTileNodes == g.tiles->size()) {
          g.tiles->resize(g.tiles->size() + 32 * DistanceField::kTileNodes, g.tau2);
        }
        tile = static_cast<std::int32_t>(g.used_tiles++);
      }
      g.row_offsets[count++] = static_cast<size_t>(tile) * DistanceField::kTileNodes + within;
    }
    capsule.qy = static_cast<float>(j) * res - ay;
    (kAvx2 ? CapsuleRowAvx2 : CapsuleRowPortable)(g.tiles->data(), g.row_offsets, count,
                                                  i0 & ~kMask, i0, i1, capsule);
  }
}

void RasteriseSegmentPortable(RasterGrid& g, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  RasteriseSegment<false>(g, a, b);
}

#ifdef OMNILRF_X86_KERNELS
__attribute__((target("avx2"))) void RasteriseSegmentAvx2(RasterGrid& g, const Eigen::Vector2d& a,
                                                          const Eigen::Vector2d& b) {
  RasteriseSegment<true>(g, a, b);
}
#else
void RasteriseSegmentAvx2(RasterGrid& g, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  RasteriseSegment<false>(g, a, b);
}
#endif

}  // namespace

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
  core::CheckRules(*this, "objective");
  if (truncation_meters < resolution_meters) {
    throw core::InvalidOptions(
        "objective: truncation_m = " + core::internal::FormatOptionValue(truncation_meters) +
        " m; must be >= resolution_m (" + core::internal::FormatOptionValue(resolution_meters) +
        " m)");
  }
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
  ResetTiles(tau2);
  // A wall's band is about (2τ / tile side + 1) tiles wide; reserve for a few per point.
  tiles_.reserve(static_cast<size_t>(kTileNodes) * (4 * points.size() + 16));
  const double inv_res = 1.0 / resolution_;
  const double gap2 = options.max_segment_gap_meters * options.max_segment_gap_meters;

  std::vector<size_t> row_offsets(static_cast<size_t>(tiles_x_) + 1);
  RasterGrid grid{.origin_x = origin_x_,
                  .origin_y = origin_y_,
                  .resolution = resolution_,
                  .inv_res = inv_res,
                  .tau = truncation_,
                  .width = width_,
                  .height = height_,
                  .tiles_x = tiles_x_,
                  .tau2 = tau2,
                  .directory = &directory_,
                  .tiles = &tiles_,
                  .row_offsets = row_offsets.data(),
                  .used_tiles = tiles_.size() / kTileNodes};
  const auto rasterise_segment =
      ActiveBatchKernel() != BatchKernel::kPortable && CpuHas(BatchKernel::kAvx2)
          ? RasteriseSegmentAvx2
          : RasteriseSegmentPortable;
  auto rasterise = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    rasterise_segment(grid, a, b);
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
  tiles_.resize(grid.used_tiles * kTileNodes);
  // The far tile too: τ² → τ.
#ifdef OMNILRF_X86_KERNELS
  if (rasterise_segment == RasteriseSegmentAvx2) {
    SquareRootsAvx2(tiles_);
  } else {
    SquareRoots(tiles_, tau2);
  }
#else
  SquareRoots(tiles_, tau2);
#endif
}

void DistanceField::ResetTiles(float far_value) {
  tiles_x_ = (width_ + kTileMask) >> kTileShift;
  tiles_y_ = (height_ + kTileMask) >> kTileShift;
  directory_.assign(static_cast<size_t>(tiles_x_) * tiles_y_, 0);
  tiles_.assign(kTileNodes, far_value);
}

float* DistanceField::TileFor(int i, int j, float fill) {
  std::int32_t& tile = directory_[static_cast<size_t>(j >> kTileShift) * tiles_x_ +
                                  static_cast<size_t>(i >> kTileShift)];
  if (tile == 0) {
    tile = static_cast<std::int32_t>(tiles_.size() / kTileNodes);
    tiles_.resize(tiles_.size() + kTileNodes, fill);
  }
  return tiles_.data() + static_cast<size_t>(tile) * kTileNodes;
}

void DistanceField::CopyRow(int j, float* out) const {
  const std::int32_t* tiles = directory_.data() + static_cast<size_t>(j >> kTileShift) * tiles_x_;
  const float* within = tiles_.data() + ((j & kTileMask) << kTileShift);
  for (int tx = 0; tx < tiles_x_; ++tx) {
    const float* source = within + static_cast<size_t>(tiles[tx]) * kTileNodes;
    const int count = std::min(kTileSize, width_ - (tx << kTileShift));
    std::copy_n(source, count, out + (tx << kTileShift));
  }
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
  field.ResetTiles(tau);
  for (int j = 0; j < height; ++j) {
    for (int i = 0; i < width; ++i) {
      field.TileFor(i, j, tau)[((j & kTileMask) << kTileShift) | (i & kTileMask)] =
          std::clamp(values[static_cast<size_t>(j) * width + i], 0.0f, tau);
    }
  }
  return field;
}

const std::vector<float>& DistanceField::PaddedSquaredValues(int pad) const {
  if (pad != padded_pad_) {
    const int pw = width_ + 2 * pad;
    const float tau2 = static_cast<float>(truncation_ * truncation_);
    padded_squared_.assign(static_cast<size_t>(pw) * (height_ + 2 * pad), tau2);
    for (int j = 0; j < height_; ++j) {
      float* out = padded_squared_.data() + static_cast<size_t>(j + pad) * pw + pad;
      CopyRow(j, out);
      for (int i = 0; i < width_; ++i) out[i] *= out[i];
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
    std::vector<float> source(static_cast<size_t>(width_));
    CopyRow(0, source.data());
    for (int i = 0; i < width_; ++i) next[i] = Quantise(source[i], to_quanta);
    for (int j = 0; j + 1 < height_; ++j) {
      std::swap(row, next);
      CopyRow(j + 1, source.data());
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
  if (d_dx || d_dy) {
    double gx, gy;
    const double value = BilinearWithGradient(x, y, &gx, &gy);
    if (d_dx) *d_dx = gx;
    if (d_dy) *d_dy = gy;
    return value;
  }
  // BilinearWithGradient's value alone (the degeneracy test reads five a point).
  float nodes[4];
  CellNodes(i, j, nodes);
  const double d00 = nodes[0], d10 = nodes[1], d01 = nodes[2], d11 = nodes[3];
  return (1.0 - fv) * ((1.0 - fu) * d00 + fu * d10) + fv * ((1.0 - fu) * d01 + fu * d11);
}

}  // namespace omnilrf::solvers
