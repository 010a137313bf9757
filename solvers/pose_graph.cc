#include "solvers/pose_graph.h"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <utility>

#include "models/core/error.h"

namespace omnilrf::solvers {
namespace {

template <typename T>
T WrapAngle(const T& angle) {
  using std::atan2, std::cos, std::sin;
  return atan2(sin(angle), cos(angle));
}

// The manifold of one node's (x, y, θ): Euclidean in x and y, the heading wrapped (Ceres 2.1 has
// no AngleManifold). Both Jacobians are the identity; one 3-vector block per node keeps the
// normal equations' blocks 3 × 3.
class PlanarPoseManifold final : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 3; }
  int TangentSize() const override { return 3; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override {
    x_plus_delta[0] = x[0] + delta[0];
    x_plus_delta[1] = x[1] + delta[1];
    x_plus_delta[2] = WrapAngle(x[2] + delta[2]);
    return true;
  }
  bool PlusJacobian(const double* /*x*/, double* jacobian) const override {
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(jacobian).setIdentity();
    return true;
  }
  bool Minus(const double* y, const double* x, double* y_minus_x) const override {
    y_minus_x[0] = y[0] - x[0];
    y_minus_x[1] = y[1] - x[1];
    y_minus_x[2] = WrapAngle(y[2] - x[2]);
    return true;
  }
  bool MinusJacobian(const double* /*x*/, double* jacobian) const override {
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(jacobian).setIdentity();
    return true;
  }
};

// L ᵀ ((T_a⁻¹ T_b) ⊖ measurement), L the Cholesky factor of the information.
struct EdgeResidual {
  EdgeResidual(const core::Pose2& measurement, const Eigen::Matrix3d& whitening)
      : x(measurement.x()),
        y(measurement.y()),
        theta(measurement.theta()),
        sqrt_information(whitening) {}
  template <typename T>
  bool operator()(const T* a, const T* b, T* residual) const {
    using std::cos, std::sin;
    const T dx = b[0] - a[0], dy = b[1] - a[1];
    const T c = cos(a[2]), s = sin(a[2]);
    Eigen::Matrix<T, 3, 1> error;
    error(0) = c * dx + s * dy - T(x);
    error(1) = -s * dx + c * dy - T(y);
    error(2) = WrapAngle(b[2] - a[2] - T(theta));
    const Eigen::Matrix<T, 3, 1> whitened = sqrt_information.template cast<T>() * error;
    for (int i = 0; i < 3; ++i) residual[i] = whitened(i);
    return true;
  }
  double x, y, theta;
  Eigen::Matrix3d sqrt_information;
};

}  // namespace

bool IsPositiveDefiniteInformation(const Eigen::Matrix3d& information) {
  if (!information.allFinite()) return false;
  const double scale = information.cwiseAbs().maxCoeff();
  if (!(scale > 0.0) ||
      (information - information.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) {
    return false;
  }
  const Eigen::LLT<Eigen::Matrix3d> llt(information);
  return llt.info() == Eigen::Success && llt.matrixL().toDenseMatrix().diagonal().minCoeff() > 0.0;
}

void PoseGraphOptions::Validate() const { core::CheckRules(*this, "pose graph"); }

std::string PoseGraphSummary::BriefReport() const {
  char text[256];
  std::snprintf(text, sizeof(text), "cost %.6g -> %.6g in %d iterations (%s)", initial_cost,
                final_cost, iterations, converged ? "converged" : "not converged");
  return std::string(text) + (message.empty() ? "" : ": " + message);
}

void PoseGraph::AddEdge(const PoseGraphEdge& edge) {
  if (!nodes_.contains(edge.from) || !nodes_.contains(edge.to)) {
    throw core::InvalidInput("PoseGraph::AddEdge: edge " + std::to_string(edge.from) + " -> " +
                             std::to_string(edge.to) + " names a missing node");
  }
  if (edge.from == edge.to) {
    throw core::InvalidInput("PoseGraph::AddEdge: edge from node " + std::to_string(edge.from) +
                             " to itself");
  }
  if (!IsPositiveDefiniteInformation(edge.information)) {
    throw core::InvalidInput("PoseGraph::AddEdge: edge " + std::to_string(edge.from) + " -> " +
                             std::to_string(edge.to) +
                             ": information is not symmetric positive definite");
  }
  edges_.push_back(edge);
}

namespace {

using NodeState = std::map<int, std::array<double, 3>>;  // (x, y, θ)

// One Levenberg–Marquardt solve of the graph with loop closures under Cauchy(scale).
ceres::Solver::Summary SolveStage(NodeState* state, const std::vector<PoseGraphEdge>& edges,
                                  double scale, const PoseGraphOptions& options) {
  ceres::Problem problem;
  // The problem owns the manifold once it is set on a block (shared by all nodes).
  ceres::Manifold* manifold = new PlanarPoseManifold;
  // The first pose exists even when no edge touches its node, so it can be held.
  problem.AddParameterBlock(state->begin()->second.data(), 3, manifold);
  for (const PoseGraphEdge& edge : edges) {
    // Lᵀ with LLᵀ = Ω: ‖Lᵀe‖² = eᵀ Ω e.
    const Eigen::Matrix3d sqrt_information = edge.information.llt().matrixU();
    auto* cost = new ceres::AutoDiffCostFunction<EdgeResidual, 3, 3, 3>(
        new EdgeResidual(edge.measurement, sqrt_information));
    ceres::LossFunction* loss = edge.loop_closure ? new ceres::CauchyLoss(scale) : nullptr;
    double* a = state->at(edge.from).data();
    double* b = state->at(edge.to).data();
    for (double* block : {a, b}) {
      if (!problem.HasParameterBlock(block)) problem.AddParameterBlock(block, 3, manifold);
    }
    problem.AddResidualBlock(cost, loss, a, b);
  }
  problem.SetParameterBlockConstant(state->begin()->second.data());

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = options.function_tolerance;
  solver_options.num_threads = 1;
  solver_options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);
  return summary;
}

}  // namespace

PoseGraphSummary PoseGraph::Optimize(const PoseGraphOptions& options) {
  options.Validate();
  if (nodes_.empty()) throw core::InvalidInput("PoseGraph::Optimize: no nodes");
  PoseGraphSummary summary;
  if (edges_.empty()) return summary;
  // One (x, y, θ) block per node an edge touches, in id order; the other nodes stay as they are.
  NodeState state;
  for (const PoseGraphEdge& edge : edges_) {
    for (const int id : {edge.from, edge.to}) {
      const core::Pose2& pose = nodes_.at(id);
      state[id] = {pose.x(), pose.y(), pose.theta()};
    }
  }
  const int first_id = nodes_.begin()->first;
  if (!state.contains(first_id)) {
    const core::Pose2& pose = nodes_.begin()->second;
    state[first_id] = {pose.x(), pose.y(), pose.theta()};
  }
  // Graduated non-convexity (Yang et al. 2020): the Cauchy scale starts wide, so that closures
  // far from a drifted initial guess still pull, and shrinks tenfold per stage to the final one,
  // where a closure inconsistent with the rest is down-weighted.
  std::vector<double> scales;
  for (double s = options.loop_closure_loss_start_sigmas; s > options.loop_closure_loss_sigmas;
       s /= 10.0) {
    scales.push_back(s);
  }
  scales.push_back(options.loop_closure_loss_sigmas);
  for (size_t stage = 0; stage < scales.size(); ++stage) {
    NodeState trial = state;
    const ceres::Solver::Summary result = SolveStage(&trial, edges_, scales[stage], options);
    if (stage == 0) summary.initial_cost = result.initial_cost;
    summary.final_cost = result.final_cost;
    summary.iterations += static_cast<int>(result.iterations.size());
    summary.converged = result.termination_type == ceres::CONVERGENCE;
    summary.message = result.message;
    if (!result.IsSolutionUsable()) return summary;  // nodes unchanged
    state = std::move(trial);
  }
  for (auto& [id, block] : state) {
    nodes_[id] = core::Pose2(block[0], block[1], WrapAngle(block[2]));
  }
  return summary;
}

}  // namespace omnilrf::solvers
