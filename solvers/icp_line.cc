#include "solvers/icp_line.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "solvers/kd_tree.h"
#include "solvers/option_schema.h"

namespace omnilrf::solvers {

void IcpLineOptions::Validate() const {
  using internal::Require;
  constexpr std::string_view kOwner = "IcpLineOptions";
  Require(max_iterations >= 1, kOwner, "max_iterations", max_iterations, ">= 1");
  Require(max_correspondence_distance_meters > 0.0, kOwner, "max_correspondence_distance_meters",
          max_correspondence_distance_meters, "> 0");
  Require(max_segment_length_meters > 0.0, kOwner, "max_segment_length_meters",
          max_segment_length_meters, "> 0");
  Require(trim_fraction > 0.0 && trim_fraction <= 1.0, kOwner, "trim_fraction", trim_fraction,
          "in (0, 1]");
  Require(min_correspondences >= 3, kOwner, "min_correspondences", min_correspondences, ">= 3");
  Require(translation_tolerance_meters >= 0.0, kOwner, "translation_tolerance_meters",
          translation_tolerance_meters, ">= 0");
  Require(rotation_tolerance_radians >= 0.0, kOwner, "rotation_tolerance_radians",
          rotation_tolerance_radians, ">= 0");
}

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

SearchOutcome IcpLineScanMatcher::DoMatch(const MatchProblem& problem, const core::Pose2& start) {
  const std::span<const Eigen::Vector2d> reference = problem.reference();
  const std::span<const Eigen::Vector2d> source = problem.source();
  const KdTree2 tree(reference);
  const double gate2 =
      options_.max_correspondence_distance_meters * options_.max_correspondence_distance_meters;
  const double segment2 = options_.max_segment_length_meters * options_.max_segment_length_meters;
  struct Pair {
    double squared_error;
    Eigen::Vector4d a;
    double b;
  };
  std::vector<Pair> pairs;
  pairs.reserve(source.size());
  SearchOutcome outcome;
  outcome.pose = start;
  outcome.termination = TerminationReason::kMaxIterations;
  const int last = static_cast<int>(reference.size()) - 1;
  for (int iteration = 0; iteration < options_.max_iterations; ++iteration) {
    outcome.iterations = iteration + 1;
    pairs.clear();
    for (const Eigen::Vector2d& p : source) {
      const Eigen::Vector2d q = outcome.pose.TransformPoint(p);
      const KdTree2::Neighbour nn = tree.Nearest(q, gate2);
      if (nn.index < 0) continue;
      const int j = nn.index;
      // The closer scan neighbour that forms a line with j.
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
      // residual = n·(R p + t − q_j) = aᵀ (tx, ty, c, s) − b
      Pair pair;
      pair.squared_error = error * error;
      pair.a = Eigen::Vector4d(n.x(), n.y(), n.x() * p.x() + n.y() * p.y(),
                               n.y() * p.x() - n.x() * p.y());
      pair.b = n.dot(reference[j]);
      pairs.push_back(pair);
    }
    const size_t keep =
        static_cast<size_t>(std::ceil(options_.trim_fraction * static_cast<double>(pairs.size())));
    if (keep < static_cast<size_t>(options_.min_correspondences)) {
      outcome.termination = TerminationReason::kNoCorrespondences;
      outcome.message = std::to_string(pairs.size()) + " point-to-line pairs within the gate";
      return outcome;
    }
    std::nth_element(
        pairs.begin(), pairs.begin() + (keep - 1), pairs.end(),
        [](const Pair& x, const Pair& y) { return x.squared_error < y.squared_error; });
    Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
    Eigen::Vector4d g = Eigen::Vector4d::Zero();
    for (size_t k = 0; k < keep; ++k) {
      m.noalias() += pairs[k].a * pairs[k].a.transpose();
      g += pairs[k].b * pairs[k].a;
    }
    core::Pose2 next;
    const double regulariser = 1e-6 * (m(0, 0) + m(1, 1)) + 1e-12;
    if (!SolvePointToLineStep(m, g, outcome.pose.translation(), regulariser, &next)) {
      outcome.termination = TerminationReason::kNumericalFailure;
      outcome.message = "singular point-to-line system";
      return outcome;
    }
    const bool small_step =
        next.TranslationDistance(outcome.pose) < options_.translation_tolerance_meters &&
        next.RotationDistance(outcome.pose) < options_.rotation_tolerance_radians;
    outcome.pose = next;
    if (small_step) {
      outcome.converged = true;
      outcome.termination = TerminationReason::kConverged;
      break;
    }
  }
  return outcome;
}

std::unique_ptr<ScanMatcher> MakeIcpLineMatcher(core::OptionMap* options,
                                                const std::string& prefix) {
  return std::make_unique<IcpLineScanMatcher>(
      ReadOptions(options, IcpLineOptions::Default(), prefix));
}

}  // namespace omnilrf::solvers
