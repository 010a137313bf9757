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
// The double-precision passes of the refinements (Residuals on a bilinear field) and of the
// lattices (LatticeNodes) run four points at a time with AVX2 where the CPU has it, the scalar
// operations in the same order (no FMA), so the same bits as the scalar passes.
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
#include <vector>

#include "models/core/pose2.h"
#include "solvers/distance_field.h"

namespace omnilrf::solvers {

// The batch kernels behind Objective::EvaluateBatch: the portable reference, and on x86-64
// AVX2 + FMA and AVX-512F + BW versions of it (compiled in whatever -march says; the widest the CPU
// runs is chosen once, at first use).
enum class BatchKernel { kPortable, kAvx2, kAvx512 };
const char* ToString(BatchKernel kernel);
// The kernel EvaluateBatch uses: the widest this CPU runs, or the one the environment variable
// OMNILRF_KERNEL names (portable, avx2 or avx512; so one machine can measure each). Throws
// core::InvalidOptions when it names an unknown kernel or one this CPU cannot run.
BatchKernel ActiveBatchKernel();
bool BatchKernelAvailable(BatchKernel kernel);

// Counts pose evaluations. One per match, shared by every Objective built during it.
struct EvaluationCounter {
  std::int64_t pose_evaluations = 0;
  std::int64_t point_evaluations = 0;
};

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
  // EvaluateLattice's first step, shared with the branch-and-bound search of the same lattice: the
  // nearest field node (u[k], v[k]) of each source point on the field at `center`, in source
  // order, and the τ² sum of the others (a point whose node is off the field counts τ² at every
  // translation of the lattice). Counts nothing.
  void LatticeNodes(const core::Pose2& center, std::vector<std::int32_t>* u,
                    std::vector<std::int32_t>* v, float* outside) const;
  // F and ∂F/∂(x, y, θ). Counts one evaluation.
  double EvaluateWithGradient(const core::Pose2& pose, Eigen::Vector3d* gradient) const;
  // Gauss–Newton pieces at `pose`: residuals r_i = min(d_i, τ) (so F = mean r²) and, when
  // `jacobian` is given, their N×3 Jacobian. Counts one evaluation.
  void Residuals(const core::Pose2& pose, Eigen::VectorXd* residuals,
                 Eigen::MatrixX3d* jacobian = nullptr) const;
  // Counts `poses` evaluations (for callers that reuse one evaluation's results).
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

}  // namespace omnilrf::solvers
