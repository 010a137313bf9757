// The truncated distance field every omnilrf scan-matching cost reads (see objective.h for the
// cost): the reference scan joined into segments (consecutive points closer than
// `max_segment_gap_meters`, so the field measures the distance to the sampled surface and not to
// its samples), distance-transformed on a regular grid and clamped to τ — the map representation
// of Cartographer's 2D Ceres matcher (Hess et al. 2016, §IV) and of chamfer matching (Barrow et
// al. 1977).
//
// Storage follows the points, not the area: the grid is cut into kTileSize × kTileSize node tiles
// and only tiles that a segment's τ-capsule reaches are stored (a directory of one index per tile
// says where; every other tile is the shared far tile, all τ). Preparing a field therefore costs
// in proportion to the reference's points (their band), not to its extent; the node values are
// those of a dense grid over the same extent, bit for bit.
//
// Threading: interpolation is const; the caches (padded and packed copies) are built on first
// use, so one field must not be used from two threads at once.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#ifdef __SSE2__
#include <immintrin.h>
#endif

#include "models/core/option_schema.h"

namespace omnilrf::solvers {

enum class Interpolation {
  kNearest,   // one lookup; piecewise constant (used by exhaustive searches)
  kBilinear,  // the default: exact on affine fields, continuous, cheap
  kBicubic,   // Catmull–Rom on 4×4 nodes: C¹ gradients, 4× the lookups
};
const char* ToString(Interpolation interpolation);
bool FromString(std::string_view text, Interpolation* interpolation);
std::string KnownValues(Interpolation);

struct ObjectiveOptions {
  // 5 cm: a quarter of the 0.10 m success bound and finer than the 1–3 cm-accurate truth needs
  // after bilinear interpolation; 2.5 cm quadruples the preparation time for no measured gain on
  // 1° scans. The grid is coarsened automatically if it would exceed `max_cells`.
  double resolution_meters = 0.05;
  // 0.15 m: beyond it a point counts as unmatched. Measured on the intel pairs (large motion, much
  // unshared structure): the objective's minimum lies within 0.10 m / 2° of the truth for 95.9 %
  // of the trials at 0.15 m, 94.9 % at 0.2 m and 93.4 % at 0.3 m. Wider basins come from the
  // coarse fields of the global and multi-stage solvers, not from this one.
  double truncation_meters = 0.15;
  Interpolation interpolation = Interpolation::kBilinear;
  // Consecutive reference points at most this far apart are joined by a segment; larger gaps are
  // depth discontinuities (joining them would invent walls). 1° beams at 10 m are 0.17 m apart.
  double max_segment_gap_meters = 0.4;
  // Runs of joined points are simplified into segments within this distance of every point (the
  // field is then built from ~30 segments instead of ~180): 1 cm, the range noise of the LRFs.
  double simplify_tolerance_meters = 0.01;
  // Reference points farther than this from the reference sensor are not rasterised: they bound
  // the field's area (and its preparation time) and are too sparse to help.
  double max_range_meters = 40.0;
  // Upper bound on the grid's nodes, stored or not; above it the resolution is coarsened to fit.
  // The field stores only the tiles its points reach (and one directory word per tile), but the
  // copies built on demand for many poses — the batch kernels' packed cells (8 bytes a node),
  // the exhaustive lattice's padded squares — are dense over the grid (bnb's pyramid is not).
  int max_cells = 1 << 20;

  template <typename Visitor>
  void Visit(Visitor& v) {
    v({"resolution_m", "resolution"}, resolution_meters, "m", "distance-field cell size",
      core::GreaterThan(0.0));
    v({"truncation_m", "truncation"}, truncation_meters, "m",
      "distances are clamped here; unmatched cost", core::GreaterThan(0.0));
    v("interpolation", interpolation, "", "nearest | bilinear | bicubic");
    v({"max_segment_gap_m", "max_segment_gap"}, max_segment_gap_meters, "m",
      "join consecutive reference points closer than this", core::AtLeast(0.0));
    v({"simplify_tolerance_m", "simplify_tolerance"}, simplify_tolerance_meters, "m",
      "joined points merge into segments within this", core::AtLeast(0.0));
    v({"max_range_m", "max_range"}, max_range_meters, "m",
      "ignore reference points farther than this", core::GreaterThan(0.0));
    v("max_cells", max_cells, "nodes", "grid size bound; resolution is coarsened to fit",
      core::AtLeast(64));
  }
  // Throws core::InvalidOptions naming the key, value, unit and rule.
  void Validate() const;
  bool operator==(const ObjectiveOptions&) const = default;

  static ObjectiveOptions Default() { return {}; }
  // A wide, coarse field for global searches: 10 cm cells, 0.6 m truncation.
  static ObjectiveOptions Coarse() { return {.resolution_meters = 0.10, .truncation_meters = 0.6}; }
};

// A truncated distance field over the reference points, in the reference frame.
// Node (i, j) sits at origin + (i, j) * resolution; values are meters, clamped to τ.
class DistanceField {
 public:
  DistanceField() = default;
  // `reference` in scan order (segments join consecutive points). Throws core::InvalidInput when
  // no point is finite.
  DistanceField(std::span<const Eigen::Vector2d> reference, const ObjectiveOptions& options);

  // A field with given node values (row-major, width × height, meters; clamped to
  // `truncation_meters`), e.g. from an occupancy grid's distance transform, or for tests.
  static DistanceField FromValues(int width, int height, double resolution_meters,
                                  const Eigen::Vector2d& origin, double truncation_meters,
                                  std::vector<float> values);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution_meters() const { return resolution_; }
  double truncation_meters() const { return truncation_; }
  Eigen::Vector2d origin() const { return {origin_x_, origin_y_}; }
  // Node value, meters; callers keep 0 <= i < width, 0 <= j < height.
  float At(int i, int j) const {
    const std::int32_t tile = directory_[static_cast<size_t>(j >> kTileShift) * tiles_x_ +
                                         static_cast<size_t>(i >> kTileShift)];
    return tiles_[static_cast<size_t>(tile) * kTileNodes +
                  static_cast<size_t>(((j & kTileMask) << kTileShift) | (i & kTileMask))];
  }
  // The four nodes of cell (i, j): (i, j), (i+1, j), (i, j+1), (i+1, j+1); callers keep
  // 0 <= i < width − 1, 0 <= j < height − 1. One tile lookup when the cell is inside a tile.
  void CellNodes(int i, int j, float nodes[4]) const {
    if ((i & kTileMask) != kTileMask && (j & kTileMask) != kTileMask) {
      const float* n =
          tiles_.data() +
          static_cast<size_t>(directory_[static_cast<size_t>(j >> kTileShift) * tiles_x_ +
                                         static_cast<size_t>(i >> kTileShift)]) *
              kTileNodes +
          static_cast<size_t>(((j & kTileMask) << kTileShift) | (i & kTileMask));
      nodes[0] = n[0];
      nodes[1] = n[1];
      nodes[2] = n[kTileSize];
      nodes[3] = n[kTileSize + 1];
      return;
    }
    nodes[0] = At(i, j);
    nodes[1] = At(i + 1, j);
    nodes[2] = At(i, j + 1);
    nodes[3] = At(i + 1, j + 1);
  }
  // Row j's node values, width() of them, into `out`.
  void CopyRow(int j, float* out) const;
  // The sparse storage: kTileSize × kTileSize node tiles, row-major within a tile; tile t's
  // nodes at tiles()[t · kTileNodes …]; tile 0 is the far tile (every node τ), the one every
  // tile of the directory (tiles_x() per row, row-major) names unless a segment reaches it.
  static constexpr int kTileShift = 3;
  static constexpr int kTileSize = 1 << kTileShift;
  static constexpr int kTileMask = kTileSize - 1;
  static constexpr int kTileNodes = kTileSize * kTileSize;
  int tiles_x() const { return tiles_x_; }
  int tiles_y() const { return tiles_y_; }
  const std::vector<std::int32_t>& directory() const { return directory_; }
  const std::vector<float>& tiles() const { return tiles_; }
  // Tiles stored besides the far tile.
  size_t stored_tiles() const { return tiles_.size() / kTileNodes - 1; }
  // Squared values padded by `pad` nodes of τ² on every side, row-major with width + 2·pad
  // columns; built on first use and cached (so not thread-safe, like the rest of a match).
  const std::vector<float>& PaddedSquaredValues(int pad) const;
  // The batch kernels' layout, (width + 1) × (height + 1) words: word (j + 1)(width + 1) + i + 1
  // holds the four nodes of cell (i, j) — (i, j), (i+1, j), (i, j+1), (i+1, j+1) in bits 0, 16,
  // 32, 48 — as 16-bit fractions of τ, so a bilinear lookup is one 8-byte load. A border of
  // all-τ words (first and last row and column) catches every point off the field once its
  // coordinates are clamped, with no test. Built on first use and cached.
  const std::vector<std::uint64_t>& PackedCells() const;
  // Node value → 16-bit quanta factor of the packed cells.
  float ToQuanta() const;
  // Adds `poses` to the poses evaluated on this field and returns the total (the batch path
  // packs the field once it is worth it).
  std::int64_t CountPosesForPacking(size_t poses) const;

  // Interpolated distance at (x, y) meters, τ outside the grid. Gradient (per meter) optional.
  double Interpolate(double x, double y, Interpolation interpolation, double* d_dx = nullptr,
                     double* d_dy = nullptr) const;

  // Interpolate(x, y, kBilinear, d_dx, d_dy), inline: the refinements' hot path (the same
  // operations in the same order, so the same bits; the two divisions by the cell are one packed
  // division where SSE2 is).
  double BilinearWithGradient(double x, double y, double* d_dx, double* d_dy) const;

  // Bilinear interpolation on any scalar type T (double, or an automatic-differentiation type
  // whose value part is the member `.a`, as ceres::Jet). Derivatives flow through the weights.
  template <typename T>
  T InterpolateBilinear(const T& x, const T& y) const;

 private:
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 1.0;
  double truncation_ = 0.0;
  double origin_x_ = 0.0;
  double origin_y_ = 0.0;
  // Sizes the grid's tile directory (all far) for width_ × height_ nodes.
  void ResetTiles(float far_value);
  // The tile holding node (i, j), stored (filled with `fill`) on first use.
  float* TileFor(int i, int j, float fill);

  int tiles_x_ = 0;
  int tiles_y_ = 0;
  std::vector<std::int32_t> directory_;
  std::vector<float> tiles_;
  mutable int padded_pad_ = -1;
  mutable std::vector<float> padded_squared_;
  mutable std::vector<std::uint64_t> packed_cells_;
  mutable std::int64_t poses_evaluated_ = 0;
};

// The value part of a scalar: itself for double, `.a` for an automatic-differentiation type.
template <typename T>
double ScalarPart(const T& value) {
  if constexpr (std::is_floating_point_v<T>) {
    return static_cast<double>(value);
  } else {
    return value.a;
  }
}

// (a / r, b / r), each correctly rounded as the scalar division.
inline void DivideBoth(double a, double b, double r, double* qa, double* qb) {
#ifdef __SSE2__
  const __m128d q = _mm_div_pd(_mm_set_pd(b, a), _mm_set1_pd(r));
  *qa = _mm_cvtsd_f64(q);
  *qb = _mm_cvtsd_f64(_mm_unpackhi_pd(q, q));
#else
  *qa = a / r;
  *qb = b / r;
#endif
}

inline double DistanceField::BilinearWithGradient(double x, double y, double* d_dx,
                                                  double* d_dy) const {
  double u, v;
  DivideBoth(x - origin_x_, y - origin_y_, resolution_, &u, &v);
  if (!(u >= 0.0 && v >= 0.0 && u < width_ - 1 && v < height_ - 1)) {
    *d_dx = 0.0;
    *d_dy = 0.0;
    return truncation_;
  }
  const int i = static_cast<int>(u);
  const int j = static_cast<int>(v);
  const double fu = u - i, fv = v - j;
  float nodes[4];
  CellNodes(i, j, nodes);
  const double d00 = nodes[0], d10 = nodes[1], d01 = nodes[2], d11 = nodes[3];
  DivideBoth((1.0 - fv) * (d10 - d00) + fv * (d11 - d01),
             (1.0 - fu) * (d01 - d00) + fu * (d11 - d10), resolution_, d_dx, d_dy);
  return (1.0 - fv) * ((1.0 - fu) * d00 + fu * d10) + fv * ((1.0 - fu) * d01 + fu * d11);
}

template <typename T>
T DistanceField::InterpolateBilinear(const T& x, const T& y) const {
  const T u = (x - origin_x_) / resolution_;
  const T v = (y - origin_y_) / resolution_;
  const double us = ScalarPart(u);
  const double vs = ScalarPart(v);
  if (!(us >= 0.0 && vs >= 0.0 && us < width_ - 1 && vs < height_ - 1)) return T(truncation_);
  const int i = static_cast<int>(us);
  const int j = static_cast<int>(vs);
  const T fu = u - static_cast<double>(i);
  const T fv = v - static_cast<double>(j);
  float nodes[4];
  CellNodes(i, j, nodes);
  const double d00 = nodes[0], d10 = nodes[1], d01 = nodes[2], d11 = nodes[3];
  return (1.0 - fv) * ((1.0 - fu) * d00 + fu * d10) + fv * ((1.0 - fu) * d01 + fu * d11);
}

}  // namespace omnilrf::solvers
