#include "solvers/objective.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "models/core/error.h"
#include "solvers/batch_kernels.h"
#include "solvers/fast_sincos.h"

namespace omnilrf::solvers {

using internal::CpuHas;
using internal::KernelInput;
using internal::kLanes;
using internal::kPackAfterPoses;
using internal::kQuantum;
using internal::PoseTerms;
using internal::RunKernel;
using internal::SinCos;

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
                       .field = &field,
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
  std::vector<std::int32_t> us, vs;
  float outside = 0.0f;
  LatticeNodes(center, &us, &vs, &outside);
  std::vector<float> acc(static_cast<size_t>(side) * side, 0.0f);
  for (size_t k = 0; k < us.size(); ++k) {
    // Within the unpadded grid the whole (2h+1)² block lies inside the padded one.
    const float* base =
        padded.data() + static_cast<size_t>(vs[k]) * pw + static_cast<size_t>(us[k]);
    for (int j = 0; j < side; ++j) {
      const float* row = base + static_cast<size_t>(j) * pw;
      float* out = acc.data() + static_cast<size_t>(j) * side;
      for (int i = 0; i < side; ++i) out[i] += row[i];
    }
  }
  const double inv_n = 1.0 / static_cast<double>(source_.size());
  for (size_t k = 0; k < acc.size(); ++k) costs[k] = (acc[k] + outside) * inv_n;
}

void Objective::LatticeNodes(const core::Pose2& center, std::vector<std::int32_t>* u,
                             std::vector<std::int32_t>* v, float* outside) const {
  const DistanceField& field = *field_;
  const double inv_res = 1.0 / field.resolution_meters();
  const double c = std::cos(center.theta()), s = std::sin(center.theta());
  const float tau2 = static_cast<float>(max_cost());
  u->resize(source_.size());
  v->resize(source_.size());
  *outside = 0.0f;
  size_t first = 0, stored = 0, off_field = 0;
  if (ActiveBatchKernel() != BatchKernel::kPortable && CpuHas(BatchKernel::kAvx2)) {
    const internal::LatticeTerms terms{.c = c,
                                       .s = s,
                                       .center_x = center.x(),
                                       .center_y = center.y(),
                                       .origin_x = field.origin().x(),
                                       .origin_y = field.origin().y(),
                                       .inv_res = inv_res,
                                       .width = field.width(),
                                       .height = field.height()};
    first = internal::LatticeNodesAvx2(source_.data(), source_.size(), terms, u->data(), v->data(),
                                       &stored, &off_field);
    // τ² once per point off the field, as the scalar pass adds it (all terms equal: the order
    // of the points does not matter).
    for (size_t k = 0; k < off_field; ++k) *outside += tau2;
  }
  for (const Eigen::Vector2d& p : std::span(source_).subspan(first)) {
    const double pu = (c * p.x() - s * p.y() + center.x() - field.origin().x()) * inv_res;
    const double pv = (s * p.x() + c * p.y() + center.y() - field.origin().y()) * inv_res;
    // std::lround (halves away from zero) without the library call, a tenth of a lattice's
    // time: the cast truncates, and x minus its truncation is exact.
    auto round = [](double x) {
      const long t = static_cast<long>(x);
      const double fraction = x - static_cast<double>(t);
      return t + static_cast<long>(fraction >= 0.5) - static_cast<long>(fraction <= -0.5);
    };
    const bool far = !(std::abs(pu) < 1e9 && std::abs(pv) < 1e9);  // NaN too
    const long iu = far ? -1 : round(pu), iv = far ? -1 : round(pv);
    if (iu < 0 || iv < 0 || iu >= field.width() || iv >= field.height()) {
      *outside += tau2;  // approximation: treated as off the field for the whole block
      continue;
    }
    (*u)[stored] = static_cast<std::int32_t>(iu);
    (*v)[stored++] = static_cast<std::int32_t>(iv);
  }
  u->resize(stored);
  v->resize(stored);
}

double Objective::EvaluateWithGradient(const core::Pose2& pose, Eigen::Vector3d* gradient) const {
  CountEvaluation();
  const double c = std::cos(pose.theta()), s = std::sin(pose.theta());
  double sum = 0.0;
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  const bool bilinear = options_.interpolation == Interpolation::kBilinear;
  for (const Eigen::Vector2d& p : source_) {
    double ddx, ddy;
    const double x = c * p.x() - s * p.y() + pose.x(), y = s * p.x() + c * p.y() + pose.y();
    const double d = bilinear ? field_->BilinearWithGradient(x, y, &ddx, &ddy)
                              : field_->Interpolate(x, y, options_.interpolation, &ddx, &ddy);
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
  const bool bilinear = options_.interpolation == Interpolation::kBilinear;
  Eigen::Index first = 0;
  if (bilinear && ActiveBatchKernel() != BatchKernel::kPortable && CpuHas(BatchKernel::kAvx2)) {
    // The field gradients straight into the Jacobian's first two columns (or scratch).
    thread_local std::vector<double> scratch;
    double *gx, *gy;
    if (jacobian) {
      gx = jacobian->col(0).data();
      gy = jacobian->col(1).data();
    } else {
      scratch.resize(2 * static_cast<size_t>(n));
      gx = scratch.data();
      gy = gx + n;
    }
    const double terms[4] = {c, s, pose.x(), pose.y()};
    first = static_cast<Eigen::Index>(internal::BilinearResidualsAvx2(
        *field_, source_.data(), source_.size(), terms, residuals->data(), gx, gy));
    for (Eigen::Index i = 0; jacobian && i < first; ++i) {
      const Eigen::Vector2d& p = source_[static_cast<size_t>(i)];
      const double ddx = gx[i], ddy = gy[i];
      (*jacobian)(i, 2) = ddx * (-s * p.x() - c * p.y()) + ddy * (c * p.x() - s * p.y());
    }
  }
  for (Eigen::Index i = first; i < n; ++i) {
    const Eigen::Vector2d& p = source_[static_cast<size_t>(i)];
    double ddx, ddy;
    const double x = c * p.x() - s * p.y() + pose.x(), y = s * p.x() + c * p.y() + pose.y();
    (*residuals)(i) = bilinear ? field_->BilinearWithGradient(x, y, &ddx, &ddy)
                               : field_->Interpolate(x, y, options_.interpolation, &ddx, &ddy);
    if (jacobian) {
      (*jacobian)(i, 0) = ddx;
      (*jacobian)(i, 1) = ddy;
      (*jacobian)(i, 2) = ddx * (-s * p.x() - c * p.y()) + ddy * (c * p.x() - s * p.y());
    }
  }
}

}  // namespace omnilrf::solvers
