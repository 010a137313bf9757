#include "solvers/icp_line.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "solvers/kd_tree.h"
#include "solvers/registry.h"

namespace omnilrf::solvers {

void IcpLineOptions::Validate() const { core::CheckRules(*this, "icp-line"); }

bool SolvePointToLineStep(const Eigen::Matrix4d& m, const Eigen::Vector4d& g,
                          const Eigen::Vector2d& t_prior, double t_regulariser, core::Pose2* pose) {
  const Eigen::Matrix2d a = m.topLeftCorner<2, 2>() + t_regulariser * Eigen::Matrix2d::Identity();
  const Eigen::Matrix2d b = m.topRightCorner<2, 2>();
  const Eigen::Matrix2d d = m.bottomRightCorner<2, 2>();
  const Eigen::Vector2d g_t = g.head<2>() + t_regulariser * t_prior;
  const Eigen::Vector2d g_z = g.tail<2>();
  const double det = a.determinant();
  if (!(std::abs(det) > 1e-300)) return false;
  const Eigen::Matrix2d a_inv = a.inverse();
  // J(z) = zᵀ Q z − 2 hᵀ z + const on |z| = 1, z = (cos θ, sin θ).
  Eigen::Matrix2d q = d - b.transpose() * a_inv * b;
  q = 0.5 * (q + q.transpose());
  const Eigen::Vector2d h = g_z - b.transpose() * a_inv * g_t;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(q);
  const Eigen::Vector2d lambda_q = eigen.eigenvalues();  // ascending
  const Eigen::Vector2d hp = eigen.eigenvectors().transpose() * h;
  const double h_norm = h.norm();
  Eigen::Vector2d zp = Eigen::Vector2d::Zero();
  if (h_norm < 1e-300) {
    zp = Eigen::Vector2d(1.0, 0.0);  // any unit vector minimises zᵀQz at the smallest eigenvalue
  } else {
    // (Q + λI) z = h with |z| = 1 and λ > −q1: |z(λ)| decreases monotonically in λ.
    auto norm2 = [&](double lambda) {
      const double z0 = hp(0) / (lambda_q(0) + lambda), z1 = hp(1) / (lambda_q(1) + lambda);
      return z0 * z0 + z1 * z1;
    };
    double low = -lambda_q(0), high = -lambda_q(0) + h_norm;
    if (std::abs(hp(0)) < 1e-12 * h_norm) {
      // Hard case: if even at λ = −q1 the second component is shorter than 1, z gets an e1 part.
      const double z1 = hp(1) / (lambda_q(1) - lambda_q(0));
      if (lambda_q(1) - lambda_q(0) > 0.0 && z1 * z1 <= 1.0) {
        zp = Eigen::Vector2d(std::sqrt(1.0 - z1 * z1), z1);
        low = high;  // skip the bisection
      }
    }
    if (low < high) {
      low += 1e-15 * std::max(1.0, std::abs(low));
      for (int k = 0; k < 200 && high - low > 1e-15 * std::max(1.0, std::abs(high)); ++k) {
        const double mid = 0.5 * (low + high);
        (norm2(mid) > 1.0 ? low : high) = mid;
      }
      const double lambda = 0.5 * (low + high);
      zp = Eigen::Vector2d(hp(0) / (lambda_q(0) + lambda), hp(1) / (lambda_q(1) + lambda));
    }
  }
  Eigen::Vector2d z = eigen.eigenvectors() * zp;
  if (!(z.norm() > 0.0) || !std::isfinite(z.x()) || !std::isfinite(z.y())) return false;
  z.normalize();
  const Eigen::Vector2d t = a_inv * (g_t - b * z);
  *pose = core::Pose2(t.x(), t.y(), std::atan2(z.y(), z.x()));
  return std::isfinite(t.x()) && std::isfinite(t.y());
}

IcpLineScanMatcher::IcpLineScanMatcher(const IcpLineOptions& options) : options_(options) {
  options_.Validate();
}

namespace {

// Point-to-line pairs (the nearest reference point and the closer scan neighbour forming a line
// with it) and the exact constrained step of SolvePointToLineStep.
struct PointToLine {
  struct Pair {
    double squared_error;
    Eigen::Vector4d a;  // residual = n·(R p + t − q_j) = aᵀ (tx, ty, c, s) − b
    double b;
  };
  const MatchProblem& problem;
  const KdTree2& tree;
  double gate2;
  double segment2;

  void Collect(const core::Pose2& pose, std::vector<Pair>* pairs) const {
    const std::span<const Eigen::Vector2d> reference = problem.reference();
    const int last = static_cast<int>(reference.size()) - 1;
    for (const Eigen::Vector2d& p : problem.source()) {
      const Eigen::Vector2d q = pose.TransformPoint(p);
      const KdTree2::Neighbour nn = tree.Nearest(q, gate2);
      if (nn.index < 0) continue;
      const int j = nn.index;
      int other = -1;
      double other_d2 = std::numeric_limits<double>::infinity();
      for (int k : {j - 1, j + 1}) {
        if (k < 0 || k > last) continue;
        if ((reference[k] - reference[j]).squaredNorm() > segment2) continue;
        const double d2 = (reference[k] - q).squaredNorm();
        if (d2 < other_d2) {
          other_d2 = d2;
          other = k;
        }
      }
      if (other < 0) continue;
      const Eigen::Vector2d direction = (reference[other] - reference[j]).normalized();
      const Eigen::Vector2d n(-direction.y(), direction.x());
      const double error = n.dot(q - reference[j]);
      pairs->push_back({error * error,
                        Eigen::Vector4d(n.x(), n.y(), n.x() * p.x() + n.y() * p.y(),
                                        n.y() * p.x() - n.x() * p.y()),
                        n.dot(reference[j])});
    }
  }

  bool Solve(std::span<const Pair> kept, const core::Pose2& pose, core::Pose2* next) const {
    Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
    Eigen::Vector4d g = Eigen::Vector4d::Zero();
    for (const Pair& pair : kept) {
      m.noalias() += pair.a * pair.a.transpose();
      g += pair.b * pair.a;
    }
    const double regulariser = 1e-6 * (m(0, 0) + m(1, 1)) + 1e-12;
    return SolvePointToLineStep(m, g, pose.translation(), regulariser, next);
  }

  static const char* PairsName() { return "point-to-line pairs"; }
};

}  // namespace

SearchOutcome IcpLineScanMatcher::DoMatch(const MatchProblem& problem, const core::Pose2& start) {
  const double gate = options_.loop.max_correspondence_distance_meters;
  const double segment = options_.max_segment_length_meters;
  PointToLine kind{problem, problem.Tree(), gate * gate, segment * segment};
  return RunIcpLoop(problem, start, options_.loop, kind);
}

SolverEntry IcpLineSolver() {
  return SolverEntryFor<IcpLineScanMatcher, IcpLineOptions>(
      "icp-line", "point-to-line ICP, Censi's PLICP closed-form step (local)");
}

}  // namespace omnilrf::solvers
