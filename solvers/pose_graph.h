// A 2D pose graph optimised with Ceres (Lu & Milios 1997; the least-squares back end of graph
// SLAM as in Kümmerle et al. 2009 and Hess et al. 2016 §V, and Ceres' own pose_graph_2d example):
// nodes are SE(2) poses, each edge a measured relative pose T_from⁻¹ T_to with its information
// matrix (x, y, θ in the `from` frame; the g2o EDGE_SE2 convention). The residual of an edge is
// L ᵀ ((T_from⁻¹ T_to) ⊖ measurement) with LLᵀ = information, the heading difference wrapped to
// (−π, π]; each node is one (x, y, θ) block on a manifold that wraps the heading (Ceres 2.1 has
// no AngleManifold). Loop-closure edges go through a Cauchy loss (scale
// `loop_closure_loss_sigmas` in σ of the whitened residual), so a wrong closure, whose residual is
// many σ, is down-weighted instead of bending the graph; odometry edges are plain least squares.
// The first node (lowest id) is held fixed. Ceres types stay in the .cc. Deterministic (one
// thread). Not thread-safe.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "models/core/option_schema.h"
#include "models/core/pose2.h"

namespace omnilrf::solvers {

struct PoseGraphEdge {
  int from = 0;
  int to = 0;
  core::Pose2 measurement;  // the pose of `to` in the frame of `from`
  // Information of (x, y, θ) in m⁻², m⁻¹rad⁻¹, rad⁻²; symmetric positive definite.
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();
  bool loop_closure = false;  // robust loss (see the file comment)
};

struct PoseGraphOptions {
  // Cauchy scale of loop-closure edges in whitened σ: 1 keeps a closure consistent to a few σ at
  // nearly full weight and one off by 10 σ at a hundredth.
  double loop_closure_loss_sigmas = 1.0;
  // Graduated non-convexity: the first stage's scale (tenfold smaller per stage down to
  // loop_closure_loss_sigmas), wide enough that correct closures pull a drifted guess home.
  double loop_closure_loss_start_sigmas = 1000.0;
  // Ceres' Levenberg–Marquardt budget; 100 iterations converge any graph of these logs.
  int max_iterations = 100;
  double function_tolerance = 1e-8;
  template <typename Visitor>
  void Visit(Visitor& v) {
    v("loop_closure_loss_sigmas", loop_closure_loss_sigmas, "sigma",
      "Cauchy loss scale of loop-closure edges (whitened)", core::GreaterThan(0.0));
    v("loop_closure_loss_start_sigmas", loop_closure_loss_start_sigmas, "sigma",
      "first stage's Cauchy scale (graduated, tenfold smaller per stage)", core::GreaterThan(0.0));
    v("max_iterations", max_iterations, "iterations", "optimiser iterations", core::AtLeast(1));
    v("function_tolerance", function_tolerance, "", "relative cost change to stop at",
      core::GreaterThan(0.0));
  }
  // Throws core::InvalidOptions naming the key, value and rule.
  void Validate() const;
};

struct PoseGraphSummary {
  double initial_cost = 0.0;  // ½ Σ ρ(‖r‖²) before and after
  double final_cost = 0.0;
  int iterations = 0;
  bool converged = false;
  std::string message;  // Ceres' termination message
  // One line: costs, iterations, termination.
  std::string BriefReport() const;
};

class PoseGraph {
 public:
  // Adds or replaces node `id`.
  void SetNode(int id, const core::Pose2& pose) { nodes_[id] = pose; }
  // Throws core::InvalidInput when a node is missing, from == to, or the information is not
  // symmetric positive definite.
  void AddEdge(const PoseGraphEdge& edge);

  const std::map<int, core::Pose2>& nodes() const { return nodes_; }
  const std::vector<PoseGraphEdge>& edges() const { return edges_; }

  // Optimises every node but the first in place (nodes no edge touches stay). Throws
  // core::InvalidInput on an empty graph.
  PoseGraphSummary Optimize(const PoseGraphOptions& options = {});

 private:
  std::map<int, core::Pose2> nodes_;
  std::vector<PoseGraphEdge> edges_;
};

// True when `information` is symmetric (to 1e-9 relative) and positive definite.
bool IsPositiveDefiniteInformation(const Eigen::Matrix3d& information);

}  // namespace omnilrf::solvers
