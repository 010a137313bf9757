// Circle fitting to 2D points: the algebraic fits of Kåsa (1976), Pratt (1987), Taubin (1991)
// and Hyper (Al-Sharadqah & Chernov 2009), and the geometric (orthogonal-distance) fit of
// Gander, Golub & Strebel 1994 ("Least-squares fitting of circles and ellipses", BIT 34) by
// Levenberg–Marquardt, started from the Hyper fit. The thesis fits its projection-centre circle
// (§4.2.3, Eq. 4.6) "through least square method [Gander et al. 1994]"; this is that fit.
//
// The algebraic fits solve  M A = η N A  for A = (A, B, C, D) of  A(x²+y²) + Bx + Cy + D = 0,
// with M the moment matrix of Z = [x²+y², x, y, 1] and N the method's constraint (Pratt:
// B²+C²−4AD, Taubin: the mean squared gradient, Hyper: 2·Taubin − Pratt), taking the smallest
// non-negative root η of det(M − ηN) by Newton's method from 0 (Chernov 2010, "Circular and
// Linear Regression", §5–7). Data are centred and scaled first for conditioning.
//
// Uncertainty: the geometric fit reports the covariance σ²(JᵀJ)⁻¹ of (centre, radius) with
// σ² = Σ residual² / (n − 3); algebraic fits report the same covariance evaluated at their own
// estimate (a first-order figure, not a separate error analysis of each estimator).
//
// Pure functions; thread-safe.
#pragma once

#include <Eigen/Core>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "models/core/rng.h"

namespace omnilrf::calibration {

enum class CircleFitMethod { kKasa, kPratt, kTaubin, kHyper, kGeometric };
// "kasa", "pratt", "taubin", "hyper", "geometric".
std::string_view ToString(CircleFitMethod method);
// Throws core::InvalidOptions naming the known methods for an unknown name.
CircleFitMethod CircleFitMethodFromString(std::string_view name);

struct Circle {
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();
  double radius_px = 0.0;
};

struct CircleFitOptions {
  // Geometric is the maximum-likelihood fit under isotropic Gaussian noise; the algebraic ones
  // are non-iterative and serve as its start or as cheap estimates.
  CircleFitMethod method = CircleFitMethod::kGeometric;
  // Levenberg–Marquardt iterations of the geometric fit; it converges in < 10 on real rims.
  int max_iterations = 100;
  // Stop when the parameter step is below this (px); far below any useful precision.
  double step_tolerance_px = 1e-10;

  // Throws core::InvalidOptions on max_iterations < 1 or a non-positive tolerance.
  void Validate() const;
};

struct CircleFitResult {
  Circle circle;
  CircleFitMethod method = CircleFitMethod::kGeometric;
  // Orthogonal distances |p − c| − r, one per point, in input order.
  std::vector<double> residuals_px;
  double residual_rms_px = 0.0;
  // 1σ of centre x, centre y and radius (px), from σ²(JᵀJ)⁻¹; zero for 3 points.
  Eigen::Vector2d centre_stddev_px = Eigen::Vector2d::Zero();
  double radius_stddev_px = 0.0;
  int iterations = 0;  // geometric only; 0 for algebraic fits
  bool converged = true;
};

// Fits a circle to >= 3 points. Throws core::InvalidInput for fewer than 3 points, non-finite
// coordinates, or collinear points (no finite circle).
CircleFitResult FitCircle(std::span<const Eigen::Vector2d> points,
                          const CircleFitOptions& options = {});

// The circle through three points; false when they are (nearly) collinear.
bool CircleThroughThreePoints(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                              const Eigen::Vector2d& c, Circle* circle);

struct RobustCircleFitOptions {
  // A point is an inlier when its orthogonal distance to the circle is below this (px); real
  // rim edges scatter by ~0.3 px, clutter by tens of px.
  double inlier_threshold_px = 2.0;
  // RANSAC trials of three points; 500 finds a 30 %-inlier circle with probability > 1 − 1e-5.
  int ransac_iterations = 500;
  // Circles with radii outside [min, max] are rejected during sampling (px; 0 = no bound).
  double min_radius_px = 0.0;
  double max_radius_px = 0.0;
  // After RANSAC the geometric fit is re-run on the inliers of the previous fit this many times
  // with the threshold shrinking to `final_sigma_multiple` × the residual σ (at least 0.5 px).
  int refine_rounds = 5;
  double final_sigma_multiple = 3.0;
  // Base seed; the sample stream is core::DeriveSeed(seed, "robust-circle").
  std::uint64_t seed = 1;

  void Validate() const;
};

struct RobustCircleFitResult {
  CircleFitResult fit;          // the final geometric fit on the inliers
  std::vector<size_t> inliers;  // indices into the input
};

// RANSAC over 3-point circles, then an iteratively trimmed geometric fit (Gander et al. 1994).
// Throws core::InvalidInput if fewer than 3 points or no circle with >= 3 inliers is found.
RobustCircleFitResult FitCircleRobust(std::span<const Eigen::Vector2d> points,
                                      const RobustCircleFitOptions& options = {});

}  // namespace omnilrf::calibration
