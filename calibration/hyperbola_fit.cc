#include "calibration/hyperbola_fit.h"

#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <string>

#include "models/core/dense.h"
#include "models/core/error.h"

namespace omnilrf::calibration {
namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;

Vector6d Monomials(const Eigen::Vector2d& p) {
  Vector6d z;
  z << p.x() * p.x(), p.x() * p.y(), p.y() * p.y(), p.x(), p.y(), 1.0;
  return z;
}

double Discriminant(const Vector6d& p) { return p(1) * p(1) - 4.0 * p(0) * p(2); }

// Sampson distance of point q to conic p: f / |∇f|.
double Sampson(const Vector6d& p, const Eigen::Vector2d& q) {
  const double f = p.dot(Monomials(q));
  const double gx = 2.0 * p(0) * q.x() + p(1) * q.y() + p(3);
  const double gy = p(1) * q.x() + 2.0 * p(2) * q.y() + p(4);
  const double g = std::sqrt(gx * gx + gy * gy);
  return g > 0.0 ? f / g : f;
}

// Minimises pᵀ S p subject to B² − 4AC = 1 (Halir & Flusser's reduction of Fitzgibbon's
// eigenproblem to 3 × 3, with the hyperbola's sign).
std::optional<Vector6d> ConstrainedHyperbola(const Eigen::Matrix<double, 6, 6>& s) {
  const Eigen::Matrix3d s1 = s.topLeftCorner<3, 3>();
  const Eigen::Matrix3d s2 = s.topRightCorner<3, 3>();
  const Eigen::Matrix3d s3 = s.bottomRightCorner<3, 3>();
  const Eigen::Matrix3d t = -core::SolveSymmetric(s3, s2.transpose());
  const Eigen::Matrix3d reduced = s1 + s2 * t;
  Eigen::Matrix3d k;  // pᵀ K p = B² − 4AC
  k << 0, 0, -2, 0, 1, 0, -2, 0, 0;
  const core::GeneralEigen solver = core::EigenGeneral(k.inverse() * reduced);
  std::optional<Vector6d> best;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (std::abs(solver.values(i).imag()) > 1e-9) continue;
    const Eigen::Vector3d p1 = solver.vectors.col(i).real();
    const double constraint = p1.dot(k * p1);
    if (!(constraint > 0.0)) continue;
    Vector6d p;
    p << p1, t * p1;
    const double cost = p.dot(s * p) / constraint;
    if (cost < best_cost) {
      best_cost = cost;
      best = p / p.norm();
    }
  }
  return best;
}

}  // namespace

void HyperbolaFitOptions::Validate() const {
  if (refine_iterations < 0) {
    throw core::InvalidOptions("HyperbolaFitOptions::refine_iterations = " +
                               std::to_string(refine_iterations) + "; must be >= 0");
  }
}

HyperbolaFit FitHyperbola(std::span<const Eigen::Vector2d> points,
                          const HyperbolaFitOptions& options) {
  options.Validate();
  if (points.size() < 5) {
    throw core::InvalidInput("FitHyperbola: needs >= 5 points, got " +
                             std::to_string(points.size()));
  }
  // Hartley normalisation.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) {
    if (!p.allFinite()) throw core::InvalidInput("FitHyperbola: a point is not finite");
    mean += p;
  }
  mean /= static_cast<double>(points.size());
  double spread = 0.0;
  for (const auto& p : points) spread += (p - mean).norm();
  spread /= static_cast<double>(points.size());
  if (!(spread > 0.0)) throw core::InvalidInput("FitHyperbola: all points coincide");
  const double scale = std::sqrt(2.0) / spread;
  std::vector<Eigen::Vector2d> q;
  q.reserve(points.size());
  for (const auto& p : points) q.push_back(scale * (p - mean));

  Eigen::MatrixXd design(q.size(), 6);
  for (size_t i = 0; i < q.size(); ++i) design.row(i) = Monomials(q[i]).transpose();
  Vector6d p = core::SingularValueDecomposition(design, /*full=*/false).v.col(5);
  HyperbolaFit fit;
  if (!(Discriminant(p) > 0.0)) {
    const auto constrained = ConstrainedHyperbola(design.transpose() * design);
    if (!constrained) throw core::InvalidInput("FitHyperbola: the points admit no hyperbola");
    p = *constrained;
    fit.constrained = true;
  }
  // Sampson refinement (Gauss–Newton, numerical Jacobian, unit-norm parameters).
  const auto residuals = [&](const Vector6d& conic) {
    Eigen::VectorXd r(q.size());
    for (size_t i = 0; i < q.size(); ++i) r(i) = Sampson(conic, q[i]);
    return r;
  };
  Eigen::VectorXd r = residuals(p);
  for (int iteration = 0; iteration < options.refine_iterations; ++iteration) {
    Eigen::MatrixXd jacobian(q.size(), 6);
    for (int k = 0; k < 6; ++k) {
      Vector6d step = p;
      step(k) += 1e-7;
      jacobian.col(k) = (residuals(step) - r) / 1e-7;
    }
    // Constrain the step to be orthogonal to p (the scale of a conic is free).
    const Eigen::Matrix<double, 6, 6> projector =
        Eigen::Matrix<double, 6, 6>::Identity() - p * p.transpose();
    const Eigen::MatrixXd j = jacobian * projector;
    const Vector6d delta = -core::SolveSymmetric(
        j.transpose() * j + 1e-12 * Eigen::Matrix<double, 6, 6>::Identity(), j.transpose() * r);
    Vector6d next = p + projector * delta;
    next /= next.norm();
    const Eigen::VectorXd next_r = residuals(next);
    if (!(next_r.squaredNorm() < r.squaredNorm()) || !(Discriminant(next) > 0.0)) break;
    const bool done = (next - p).norm() < 1e-13;
    p = next;
    r = next_r;
    if (done) break;
  }
  const double a = p(0), b = p(1), c = p(2), d = p(3), e = p(4), f = p(5);
  // The conic in input coordinates: substitute x' = s (x − m).
  const double s = scale, mx = mean.x(), my = mean.y();
  Vector6d out;
  out(0) = a * s * s;
  out(1) = b * s * s;
  out(2) = c * s * s;
  out(3) = -2.0 * a * s * s * mx - b * s * s * my + d * s;
  out(4) = -2.0 * c * s * s * my - b * s * s * mx + e * s;
  out(5) =
      a * s * s * mx * mx + b * s * s * mx * my + c * s * s * my * my - d * s * mx - e * s * my + f;
  HyperbolaFit geometry = HyperbolaFromConic({out(0), out(1), out(2), out(3), out(4), out(5)});
  geometry.constrained = fit.constrained;
  geometry.residual_rms = std::sqrt(r.squaredNorm() / static_cast<double>(q.size())) / scale;
  geometry.points = q.size();
  return geometry;
}

HyperbolaFit HyperbolaFromConic(const std::array<double, 6>& conic) {
  Vector6d p(conic.data());
  if (!p.allFinite() || !(p.norm() > 0.0)) {
    throw core::InvalidInput("HyperbolaFromConic: the coefficients are not finite or all zero");
  }
  p /= p.norm();
  const double a = p(0), b = p(1), c = p(2), d = p(3), e = p(4), f = p(5);
  Eigen::Matrix2d m;
  m << a, b / 2.0, b / 2.0, c;
  if (!(Discriminant(p) > 0.0)) {
    throw core::InvalidInput("HyperbolaFromConic: not a hyperbola (B^2 - 4AC <= 0)");
  }
  const Eigen::Vector2d centre = -0.5 * m.inverse() * Eigen::Vector2d(d, e);
  const double f0 = f + 0.5 * (d * centre.x() + e * centre.y());
  const core::SymmetricEigen eig = core::EigenSymmetric(m);
  const Eigen::Vector2d lambda = eig.values;
  if (f0 == 0.0) throw core::InvalidInput("HyperbolaFromConic: a degenerate pair of lines");
  HyperbolaFit fit;
  const int transverse = lambda(0) * -f0 > 0.0 ? 0 : 1;
  const int conjugate = 1 - transverse;
  fit.transverse_semi_axis = std::sqrt(-f0 / lambda(transverse));
  fit.conjugate_semi_axis = std::sqrt(f0 / lambda(conjugate));
  fit.focal_distance = std::hypot(fit.transverse_semi_axis, fit.conjugate_semi_axis);
  fit.transverse_axis = eig.vectors.col(transverse);
  fit.centre = centre;
  for (int k = 0; k < 6; ++k) fit.conic[k] = p(k);
  return fit;
}

}  // namespace omnilrf::calibration
