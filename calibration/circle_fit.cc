#include "calibration/circle_fit.h"

#include <Eigen/Core>
#include <Eigen/LU>
#include <array>
#include <cmath>
#include <limits>

#include "models/core/dense.h"
#include "models/core/error.h"

namespace omnilrf::calibration {
namespace {

using Eigen::Matrix3d;
using Eigen::Matrix4d;
using Eigen::Vector2d;
using Eigen::Vector3d;
using Eigen::Vector4d;

void CheckPoints(std::span<const Vector2d> points) {
  if (points.size() < 3) {
    throw core::InvalidInput("FitCircle: " + std::to_string(points.size()) +
                             " points; a circle needs at least 3");
  }
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      throw core::InvalidInput("FitCircle: point " + std::to_string(i) + " is not finite");
    }
  }
}

// Centring and scaling that make the moment matrices well conditioned.
struct Normalisation {
  Vector2d mean = Vector2d::Zero();
  double scale = 1.0;
};

Normalisation Normalise(std::span<const Vector2d> points) {
  Normalisation n;
  for (const auto& p : points) n.mean += p;
  n.mean /= static_cast<double>(points.size());
  double sum_sq = 0.0;
  for (const auto& p : points) sum_sq += (p - n.mean).squaredNorm();
  n.scale = std::sqrt(sum_sq / static_cast<double>(points.size()));
  if (!(n.scale > 0.0)) throw core::InvalidInput("FitCircle: all points coincide");
  return n;
}

std::vector<Vector2d> Apply(const Normalisation& n, std::span<const Vector2d> points) {
  std::vector<Vector2d> out;
  out.reserve(points.size());
  for (const auto& p : points) out.push_back((p - n.mean) / n.scale);
  return out;
}

Circle FromNormalised(const Normalisation& n, const Circle& c) {
  return {.centre_px = n.mean + n.scale * c.centre_px, .radius_px = n.scale * c.radius_px};
}

Circle FromAlgebraic(const Vector4d& a) {
  // A(x²+y²) + Bx + Cy + D = 0.
  if (!(std::abs(a(0)) > 1e-14 * a.norm())) {
    throw core::InvalidInput("FitCircle: points are collinear (the best fit is a line)");
  }
  const Vector2d centre(-a(1) / (2.0 * a(0)), -a(2) / (2.0 * a(0)));
  const double disc = a(1) * a(1) + a(2) * a(2) - 4.0 * a(0) * a(3);
  return {.centre_px = centre,
          .radius_px = std::sqrt(std::max(0.0, disc)) / (2.0 * std::abs(a(0)))};
}

Circle KasaFit(std::span<const Vector2d> p) {
  Eigen::MatrixXd a(p.size(), 3);
  Eigen::VectorXd b(p.size());
  for (size_t i = 0; i < p.size(); ++i) {
    a.row(i) << p[i].x(), p[i].y(), 1.0;
    b(i) = -p[i].squaredNorm();
  }
  const Vector3d s = core::LeastSquares(a, b);
  return FromAlgebraic(Vector4d(1.0, s(0), s(1), s(2)));
}

// The smallest non-negative root of det(M − ηN) (a polynomial of degree <= 4), by Newton from 0.
double SmallestRoot(const Matrix4d& m, const Matrix4d& n) {
  // Exact polynomial coefficients from five samples (Vandermonde solve).
  Eigen::Matrix<double, 5, 5> v;
  Eigen::Matrix<double, 5, 1> d;
  for (int k = 0; k < 5; ++k) {
    const double eta = 0.25 * k;
    for (int j = 0; j < 5; ++j) v(k, j) = std::pow(eta, j);
    d(k) = (m - eta * n).determinant();
  }
  const Eigen::Matrix<double, 5, 1> c = core::SolveFullPivot(v, d);
  auto poly = [&](double x, double* derivative) {
    double value = 0.0, slope = 0.0;
    for (int j = 4; j >= 0; --j) {
      slope = slope * x + value;
      value = value * x + c(j);
    }
    *derivative = slope;
    return value;
  };
  double eta = 0.0;
  for (int iteration = 0; iteration < 100; ++iteration) {
    double slope = 0.0;
    const double value = poly(eta, &slope);
    if (value == 0.0 || slope == 0.0) break;
    const double next = eta - value / slope;
    if (!std::isfinite(next) || next < 0.0) break;
    if (std::abs(next - eta) <= 1e-15 * std::max(1.0, std::abs(next))) {
      eta = next;
      break;
    }
    eta = next;
  }
  return eta;
}

Circle ConstrainedFit(std::span<const Vector2d> p, CircleFitMethod method) {
  Matrix4d m = Matrix4d::Zero();
  double zbar = 0.0, xbar = 0.0, ybar = 0.0;
  for (const auto& q : p) {
    const Vector4d z(q.squaredNorm(), q.x(), q.y(), 1.0);
    m += z * z.transpose();
    zbar += z(0);
    xbar += q.x();
    ybar += q.y();
  }
  const double count = static_cast<double>(p.size());
  m /= count;
  zbar /= count;
  xbar /= count;
  ybar /= count;
  Matrix4d pratt = Matrix4d::Zero();
  pratt(1, 1) = pratt(2, 2) = 1.0;
  pratt(0, 3) = pratt(3, 0) = -2.0;
  Matrix4d taubin = Matrix4d::Zero();
  taubin(0, 0) = 4.0 * zbar;
  taubin(0, 1) = taubin(1, 0) = 2.0 * xbar;
  taubin(0, 2) = taubin(2, 0) = 2.0 * ybar;
  taubin(1, 1) = taubin(2, 2) = 1.0;
  Matrix4d n;
  switch (method) {
    case CircleFitMethod::kPratt:
      n = pratt;
      break;
    case CircleFitMethod::kTaubin:
      n = taubin;
      break;
    default:
      n = 2.0 * taubin - pratt;
      break;
  }
  const double eta = SmallestRoot(m, n);
  return FromAlgebraic(core::SingularValueDecomposition(m - eta * n, /*full=*/true).v.col(3));
}

// Residuals and the Jacobian of r_i = |p_i − c| − R with respect to (cx, cy, R).
void Linearise(std::span<const Vector2d> p, const Vector3d& x, Eigen::VectorXd* r,
               Eigen::MatrixXd* j) {
  r->resize(p.size());
  j->resize(p.size(), 3);
  for (size_t i = 0; i < p.size(); ++i) {
    const Vector2d delta = p[i] - x.head<2>();
    const double dist = delta.norm();
    (*r)(i) = dist - x(2);
    if (dist > 0.0) {
      j->row(i) << -delta.x() / dist, -delta.y() / dist, -1.0;
    } else {
      j->row(i) << 0.0, 0.0, -1.0;
    }
  }
}

void FillStatistics(std::span<const Vector2d> p, CircleFitResult* result) {
  const Vector3d x(result->circle.centre_px.x(), result->circle.centre_px.y(),
                   result->circle.radius_px);
  Eigen::VectorXd r;
  Eigen::MatrixXd j;
  Linearise(p, x, &r, &j);
  result->residuals_px.assign(r.data(), r.data() + r.size());
  result->residual_rms_px = std::sqrt(r.squaredNorm() / static_cast<double>(p.size()));
  if (p.size() > 3) {
    const double sigma_sq = r.squaredNorm() / static_cast<double>(p.size() - 3);
    const Matrix3d jtj = j.transpose() * j;
    if (const auto inverse = core::InverseFullPivot(jtj)) {
      const Matrix3d cov = sigma_sq * *inverse;
      result->centre_stddev_px =
          Vector2d(std::sqrt(std::max(0.0, cov(0, 0))), std::sqrt(std::max(0.0, cov(1, 1))));
      result->radius_stddev_px = std::sqrt(std::max(0.0, cov(2, 2)));
    }
  }
}

// Levenberg–Marquardt on the orthogonal distances (Gander et al. 1994, §3).
Circle GeometricFit(std::span<const Vector2d> p, const Circle& start,
                    const CircleFitOptions& options, int* iterations, bool* converged) {
  Vector3d x(start.centre_px.x(), start.centre_px.y(), start.radius_px);
  Eigen::VectorXd r;
  Eigen::MatrixXd j;
  Linearise(p, x, &r, &j);
  double cost = r.squaredNorm();
  double lambda = 1e-3;
  *converged = false;
  *iterations = 0;
  for (int it = 0; it < options.max_iterations; ++it) {
    *iterations = it + 1;
    const Matrix3d jtj = j.transpose() * j;
    const Vector3d g = j.transpose() * r;
    bool improved = false;
    Vector3d step = Vector3d::Zero();
    for (int attempt = 0; attempt < 30; ++attempt) {
      Matrix3d a = jtj;
      a.diagonal() += lambda * jtj.diagonal().cwiseMax(1e-12);
      step = -core::SolveSymmetric(a, g);
      const Vector3d candidate = x + step;
      Eigen::VectorXd rc;
      Eigen::MatrixXd jc;
      Linearise(p, candidate, &rc, &jc);
      const double cc = rc.squaredNorm();
      if (cc <= cost) {
        x = candidate;
        r = std::move(rc);
        j = std::move(jc);
        cost = cc;
        lambda = std::max(1e-12, lambda * 0.1);
        improved = true;
        break;
      }
      lambda *= 10.0;
    }
    if (!improved || step.norm() < options.step_tolerance_px * std::max(1.0, x.norm() * 1e-6)) {
      *converged = true;
      break;
    }
  }
  if (x(2) < 0.0) x(2) = -x(2);
  return {.centre_px = x.head<2>(), .radius_px = x(2)};
}

}  // namespace

std::string_view ToString(CircleFitMethod method) {
  switch (method) {
    case CircleFitMethod::kKasa:
      return "kasa";
    case CircleFitMethod::kPratt:
      return "pratt";
    case CircleFitMethod::kTaubin:
      return "taubin";
    case CircleFitMethod::kHyper:
      return "hyper";
    case CircleFitMethod::kGeometric:
      return "geometric";
  }
  return "geometric";
}

CircleFitMethod CircleFitMethodFromString(std::string_view name) {
  for (const auto m : {CircleFitMethod::kKasa, CircleFitMethod::kPratt, CircleFitMethod::kTaubin,
                       CircleFitMethod::kHyper, CircleFitMethod::kGeometric}) {
    if (ToString(m) == name) return m;
  }
  throw core::InvalidOptions("unknown circle fit method \"" + std::string(name) +
                             "\"; known: kasa, pratt, taubin, hyper, geometric");
}

void CircleFitOptions::Validate() const {
  if (max_iterations < 1) {
    throw core::InvalidOptions(
        "CircleFitOptions::max_iterations = " + std::to_string(max_iterations) + "; must be >= 1");
  }
  if (!(step_tolerance_px > 0.0)) {
    throw core::InvalidOptions("CircleFitOptions::step_tolerance_px = " +
                               std::to_string(step_tolerance_px) + "; must be > 0");
  }
}

CircleFitResult FitCircle(std::span<const Vector2d> points, const CircleFitOptions& options) {
  options.Validate();
  CheckPoints(points);
  const Normalisation norm = Normalise(points);
  const std::vector<Vector2d> q = Apply(norm, points);
  {
    Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
    for (const auto& p : q) scatter += p * p.transpose();
    const Eigen::Vector2d eigen = core::EigenSymmetric(scatter).values;
    if (!(eigen(0) > 1e-14 * eigen(1))) {
      throw core::InvalidInput("FitCircle: points are collinear (no finite circle)");
    }
  }
  CircleFitResult result;
  result.method = options.method;
  Circle unit;
  switch (options.method) {
    case CircleFitMethod::kKasa:
      unit = KasaFit(q);
      break;
    case CircleFitMethod::kPratt:
    case CircleFitMethod::kTaubin:
    case CircleFitMethod::kHyper:
      unit = ConstrainedFit(q, options.method);
      break;
    case CircleFitMethod::kGeometric: {
      const Circle start = ConstrainedFit(q, CircleFitMethod::kHyper);
      unit = GeometricFit(q, start, options, &result.iterations, &result.converged);
      break;
    }
  }
  if (!unit.centre_px.allFinite() || !std::isfinite(unit.radius_px) || unit.radius_px > 1e8) {
    throw core::InvalidInput("FitCircle: points are collinear (no finite circle)");
  }
  result.circle = FromNormalised(norm, unit);
  FillStatistics(points, &result);
  return result;
}

bool CircleThroughThreePoints(const Vector2d& a, const Vector2d& b, const Vector2d& c,
                              Circle* circle) {
  const Vector2d ab = b - a, ac = c - a;
  const double det = 2.0 * (ab.x() * ac.y() - ab.y() * ac.x());
  const double scale = ab.squaredNorm() * ac.squaredNorm();
  if (!(std::abs(det) > 1e-12 * std::sqrt(std::max(scale, 1e-300)))) return false;
  const double ab2 = ab.squaredNorm(), ac2 = ac.squaredNorm();
  const Vector2d offset((ac.y() * ab2 - ab.y() * ac2) / det, (ab.x() * ac2 - ac.x() * ab2) / det);
  circle->centre_px = a + offset;
  circle->radius_px = offset.norm();
  return true;
}

void RobustCircleFitOptions::Validate() const {
  auto fail = [](const std::string& field, double value, const char* rule) {
    throw core::InvalidOptions("RobustCircleFitOptions::" + field + " = " + std::to_string(value) +
                               "; " + rule);
  };
  if (!(inlier_threshold_px > 0.0)) fail("inlier_threshold_px", inlier_threshold_px, "must be > 0");
  if (ransac_iterations < 1) fail("ransac_iterations", ransac_iterations, "must be >= 1");
  if (min_radius_px < 0.0) fail("min_radius_px", min_radius_px, "must be >= 0");
  if (max_radius_px < 0.0 || (max_radius_px > 0.0 && max_radius_px < min_radius_px)) {
    fail("max_radius_px", max_radius_px, "must be 0 (no bound) or >= min_radius_px");
  }
  if (refine_rounds < 0) fail("refine_rounds", refine_rounds, "must be >= 0");
  if (!(final_sigma_multiple > 0.0)) {
    fail("final_sigma_multiple", final_sigma_multiple, "must be > 0");
  }
}

RobustCircleFitResult FitCircleRobust(std::span<const Vector2d> points,
                                      const RobustCircleFitOptions& options) {
  options.Validate();
  CheckPoints(points);
  core::Rng rng(core::DeriveSeed(options.seed, "robust-circle"));
  const size_t n = points.size();
  auto inliers_of = [&](const Circle& c, double threshold) {
    std::vector<size_t> in;
    for (size_t i = 0; i < n; ++i) {
      if (std::abs((points[i] - c.centre_px).norm() - c.radius_px) < threshold) in.push_back(i);
    }
    return in;
  };
  Circle best;
  size_t best_count = 0;
  for (int it = 0; it < options.ransac_iterations; ++it) {
    const size_t i = rng.UniformIndex(n), j = rng.UniformIndex(n), k = rng.UniformIndex(n);
    if (i == j || j == k || i == k) continue;
    Circle c;
    if (!CircleThroughThreePoints(points[i], points[j], points[k], &c)) continue;
    if (c.radius_px < options.min_radius_px) continue;
    if (options.max_radius_px > 0.0 && c.radius_px > options.max_radius_px) continue;
    size_t count = 0;
    for (size_t m = 0; m < n; ++m) {
      if (std::abs((points[m] - c.centre_px).norm() - c.radius_px) < options.inlier_threshold_px) {
        ++count;
      }
    }
    if (count > best_count) {
      best_count = count;
      best = c;
    }
  }
  if (best_count < 3) {
    throw core::InvalidInput("FitCircleRobust: no circle with at least 3 inliers among " +
                             std::to_string(n) + " points");
  }
  RobustCircleFitResult result;
  result.inliers = inliers_of(best, options.inlier_threshold_px);
  double threshold = options.inlier_threshold_px;
  for (int round = 0; round <= options.refine_rounds; ++round) {
    std::vector<Vector2d> subset;
    subset.reserve(result.inliers.size());
    for (size_t i : result.inliers) subset.push_back(points[i]);
    result.fit = FitCircle(subset, {.method = CircleFitMethod::kGeometric});
    if (round == options.refine_rounds) break;
    threshold = std::min(options.inlier_threshold_px,
                         std::max(0.5, options.final_sigma_multiple * result.fit.residual_rms_px));
    std::vector<size_t> next = inliers_of(result.fit.circle, threshold);
    if (next.size() < 3 || next == result.inliers) break;
    result.inliers = std::move(next);
  }
  return result;
}

}  // namespace omnilrf::calibration
