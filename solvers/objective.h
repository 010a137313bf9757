// The scan-matching objective every omnilrf solver is judged by (DESIGN.md, "Scan matching").
//
// The reference scan becomes a truncated Euclidean distance field on a regular grid, the map
// representation of Cartographer's 2D Ceres matcher (Hess et al. 2016, "Real-time loop closure in
// 2D LIDAR SLAM", §IV) and of chamfer matching (Barrow et al. 1977). Consecutive reference points
// closer than `max_segment_gap_meters` are joined by segments before the distance transform, so
// the field measures the distance to the sampled surface and not to its samples (at 1° beam
// spacing samples on a wall 5 m away are 9 cm apart, which alone would bias a 10 cm success test).
//
// Cost of a pose T for source points p_1..p_N (thesis §3.2, the "distance energy function" F(x)):
//
//     F(T) = (1/N) Σ_i min(d(T p_i), τ)²
//
// with d the interpolated field and τ the truncation. A point outside the field costs τ²
// (Cartographer pads its grid for the same reason: leaving the map must never look good), so
// F ∈ [0, τ²] and F is comparable across solvers, scans and poses.
//
// Every pose evaluation — single, batch, gradient, or the Jet path — is counted here, in one
// place (pagmo2's "counted in one wrapper"), in an EvaluationCounter shared by a whole match.
//
// The one-pose and batch evaluations (the PSO swarm's path) run one kernel over a packed copy of
// the field: per cell its four bilinear nodes as 16-bit fractions of τ in one 8-byte word, with
// an all-τ border so off-field points need no test, source points as single-precision
// structure of arrays, poses in tiles that share the point loads. The kernel is chosen once at
// run time (AVX-512F + BW, AVX2 + FMA, or the portable reference); on the 2-core AMD EPYC of the
// issue it reaches 1.2–2.2 × 10⁹ beam evaluations per second on one core (bench/).
//
// Threading: Evaluate* are const and touch only the counter (a plain integer) and the field's
// caches (built on first use); one Objective, or one field, must not be evaluated from two
// threads at once. Separate instances are independent.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "models/core/pose2.h"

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
  // Upper bound on grid nodes (4 bytes each, and 8 more in the batch kernels' packed copy);
  // above it the resolution is coarsened to fit.
  int max_cells = 1 << 20;

  template <typename Visitor>
  void Visit(Visitor& v) {
    v("resolution", resolution_meters, "m", "distance-field cell size");
    v("truncation", truncation_meters, "m", "distances are clamped here; unmatched cost");
    v("interpolation", interpolation, "", "nearest | bilinear | bicubic");
    v("max_segment_gap", max_segment_gap_meters, "m",
      "join consecutive reference points closer than this");
    v("simplify_tolerance", simplify_tolerance_meters, "m",
      "joined points merge into segments within this");
    v("max_range", max_range_meters, "m", "ignore reference points farther than this");
    v("max_cells", max_cells, "nodes", "grid size bound; resolution is coarsened to fit");
  }
  // Throws core::InvalidOptions("ObjectiveOptions::<field> = <value>; must be ...").
  void Validate() const;
  bool operator==(const ObjectiveOptions&) const = default;

  static ObjectiveOptions Default() { return {}; }
  // A wide, coarse field for global searches: 10 cm cells, 0.6 m truncation.
  static ObjectiveOptions Coarse() { return {.resolution_meters = 0.10, .truncation_meters = 0.6}; }
};

// The batch kernels behind Objective::EvaluateBatch: the portable reference, and on x86-64
// AVX2 + FMA and AVX-512F + BW versions of it (compiled in whatever -march says; the widest the CPU
// runs is chosen once, at first use).
enum class BatchKernel { kPortable, kAvx2, kAvx512 };
const char* ToString(BatchKernel kernel);
// The kernel EvaluateBatch uses on this CPU.
BatchKernel ActiveBatchKernel();
bool BatchKernelAvailable(BatchKernel kernel);

// Counts pose evaluations. One per match, shared by every Objective built during it.
struct EvaluationCounter {
  std::int64_t pose_evaluations = 0;
  std::int64_t point_evaluations = 0;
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
  float At(int i, int j) const { return values_[static_cast<size_t>(j) * width_ + i]; }
  const std::vector<float>& values() const { return values_; }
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
  std::vector<float> values_;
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

class Objective {
 public:
  // Builds the field of `reference` and keeps `source` (both in scan order, finite points only).
  // Evaluations are added to `*counter` when given (it must outlive the Objective).
  Objective(std::span<const Eigen::Vector2d> reference, std::span<const Eigen::Vector2d> source,
            const ObjectiveOptions& options = {}, EvaluationCounter* counter = nullptr);
  // Shares an already built field (e.g. a subsampled source against the same reference).
  Objective(const DistanceField* field, std::span<const Eigen::Vector2d> source,
            const ObjectiveOptions& options, EvaluationCounter* counter = nullptr);
  Objective(const Objective&) = delete;
  Objective& operator=(const Objective&) = delete;
  Objective(Objective&&) = default;

  // F(pose), see the file comment. Counts one evaluation. Nearest and bilinear use the batch
  // kernel (single precision, so equal to EvaluateBatch at the same pose); bicubic is double.
  double Evaluate(const core::Pose2& pose) const;
  // F at poses (x[k], y[k], theta[k]) into costs[k]; all spans of equal length. Counts
  // x.size() evaluations. Bilinear (nearest when so configured; bilinear also for bicubic) in
  // single precision: the swarm path. The nodes are read as 16-bit fractions of τ
  // (DistanceField::PackedCells), within τ/65535 of the field's values. A pose's cost does not
  // depend on the other poses of its batch.
  void EvaluateBatch(std::span<const double> x, std::span<const double> y,
                     std::span<const double> theta, std::span<double> costs) const;
  // The same with a given kernel (tests compare them); throws core::InvalidInput when the CPU
  // lacks it (BatchKernelAvailable).
  void EvaluateBatch(std::span<const double> x, std::span<const double> y,
                     std::span<const double> theta, std::span<double> costs,
                     BatchKernel kernel) const;
  // EvaluateBatch for a swarm that only needs to know which poses beat their bounds (a particle's
  // personal best): costs[k] is exact (bit for bit EvaluateBatch's) when it is below bounds[k];
  // otherwise it is some value >= bounds[k], as a pose's sum stops once its partial sum proves
  // that (every point's term is >= 0). Counts x.size() evaluations. +inf or NaN: no bound.
  void EvaluateBatchBelow(std::span<const double> x, std::span<const double> y,
                          std::span<const double> theta, std::span<const double> bounds,
                          std::span<double> costs, BatchKernel kernel = ActiveBatchKernel()) const;
  // F with nearest-node lookups at the (2h+1)² poses (center.x + i·res, center.y + j·res,
  // center.θ) for i, j ∈ [−h, h] (res = the field's cell), into costs[(j + h)(2h + 1) + i + h].
  // Counts (2h+1)² evaluations. The exhaustive-search kernel (Olson 2009): one heading's
  // translations are sliding sums over field rows, so the inner loop is contiguous.
  void EvaluateLattice(const core::Pose2& center, int half_cells, std::span<double> costs) const;
  // F and ∂F/∂(x, y, θ). Counts one evaluation.
  double EvaluateWithGradient(const core::Pose2& pose, Eigen::Vector3d* gradient) const;
  // Gauss–Newton pieces at `pose`: residuals r_i = min(d_i, τ) (so F = mean r²) and, when
  // `jacobian` is given, their N×3 Jacobian. Counts one evaluation.
  void Residuals(const core::Pose2& pose, Eigen::VectorXd* residuals,
                 Eigen::MatrixX3d* jacobian = nullptr) const;
  // Residual of source point `i` at pose (pose[0], pose[1], pose[2]) on any scalar type (the
  // Ceres-Jet path; bilinear). Counts nothing: callers count one evaluation per pass with
  // CountEvaluation(), since one pose evaluation visits every point.
  template <typename T>
  T PointResidual(const T* pose, size_t i) const;
  void CountEvaluation(std::int64_t poses = 1) const;

  size_t source_size() const { return source_.size(); }
  std::span<const Eigen::Vector2d> source() const { return source_; }
  const DistanceField& field() const { return *field_; }
  const ObjectiveOptions& options() const { return options_; }
  double max_cost() const { return options_.truncation_meters * options_.truncation_meters; }
  // Evaluations by this instance (the shared counter, when given, holds the match total).
  std::int64_t evaluations() const { return own_evaluations_; }

 private:
  void SetSource(std::span<const Eigen::Vector2d> source);
  // EvaluateBatch, or EvaluateBatchBelow with `bounds`.
  void RunBatch(std::span<const double> x, std::span<const double> y, std::span<const double> theta,
                const double* bounds, std::span<double> costs, BatchKernel kernel) const;

  ObjectiveOptions options_;
  std::unique_ptr<DistanceField> owned_field_;
  const DistanceField* field_ = nullptr;
  std::vector<Eigen::Vector2d> source_;
  // The batch path's single-precision structure of arrays, padded to a multiple of kLanes with
  // zero-weight points so the inner loop has no remainder.
  std::vector<float> source_x_;
  std::vector<float> source_y_;
  std::vector<float> source_weight_;
  EvaluationCounter* counter_ = nullptr;
  mutable std::int64_t own_evaluations_ = 0;
};

// ---- templates ----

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
  const double d00 = At(i, j), d10 = At(i + 1, j), d01 = At(i, j + 1), d11 = At(i + 1, j + 1);
  return (1.0 - fv) * ((1.0 - fu) * d00 + fu * d10) + fv * ((1.0 - fu) * d01 + fu * d11);
}

template <typename T>
T Objective::PointResidual(const T* pose, size_t i) const {
  using std::cos;
  using std::sin;
  const T c = cos(pose[2]);
  const T s = sin(pose[2]);
  const Eigen::Vector2d& p = source_[i];
  const T x = c * p.x() - s * p.y() + pose[0];
  const T y = s * p.x() + c * p.y() + pose[1];
  return field_->InterpolateBilinear(x, y);
}

}  // namespace omnilrf::solvers
