// Least-squares hyperbola fit to 2D edge points and the mirror it describes (thesis §4.3.2
// Figs. 4.22–4.23, §5.5.1 Eq. 5.7–5.8; O'Leary & Murray 2004, "Least squares fitting of
// hyperbolae"; the constrained conic of Fitzgibbon, Pilu & Fisher 1999 with the sign of the
// constraint flipped).
//
// The conic  A x² + B xy + C y² + D x + E y + F = 0  is fitted to Hartley-normalised points
// (centroid at 0, mean distance √2) as the right singular vector of the design matrix
// [x², xy, y², x, y, 1] with the smallest singular value — the SVD least-squares fit of the thesis.
// When that conic is not a hyperbola (B² − 4AC <= 0, e.g. few points near the apex), the fit is
// repeated under the hyperbola constraint B² − 4AC = 1 (generalised eigenproblem S p = μ K p,
// the eigenvector with the smallest positive μ). The conic is then refined by Gauss–Newton on the
// Sampson distance (the first-order geometric distance), which removes the algebraic fit's bias
// towards flatter curves on a short arc.
//
// Semi-axes: the transverse axis (through the two vertices and foci) and the conjugate one. For a
// mirror profile photographed with its axis vertical (calibration/mirror_fit.h) the
// transverse semi-axis is the mirror's b (vertical), the conjugate one its a (radial), and
// c = √(a² + b²) (thesis Eq. 5.7 names them the other way round;
// models/camera/hyperbolic_camera.h).
//
// Pure functions; thread-safe.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <span>
#include <vector>

namespace omnilrf::calibration {

struct HyperbolaFitOptions {
  // Sampson refinement iterations (Gauss–Newton on the 6 conic coefficients); 0 keeps the
  // algebraic SVD fit, as the thesis did.
  int refine_iterations = 20;

  void Validate() const;
};

struct HyperbolaFit {
  // A, B, C, D, E, F in the input coordinates, scaled to unit norm.
  std::array<double, 6> conic{};
  bool constrained = false;  // the unconstrained SVD fit was not a hyperbola
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  // Unit direction of the transverse axis (sign arbitrary).
  Eigen::Vector2d transverse_axis = Eigen::Vector2d::UnitY();
  double transverse_semi_axis = 0.0;  // the mirror's b
  double conjugate_semi_axis = 0.0;   // the mirror's a
  double focal_distance = 0.0;        // c = √(a² + b²)
  // Sampson distances of the points to the final conic (≈ orthogonal distances).
  double residual_rms = 0.0;
  size_t points = 0;
};

// Throws core::InvalidInput for fewer than 5 points, non-finite points, or points that admit no
// hyperbola (e.g. all on one line).
HyperbolaFit FitHyperbola(std::span<const Eigen::Vector2d> points,
                          const HyperbolaFitOptions& options = {});

// The geometry (centre, axes, semi-axes, focal distance) of a conic A..F; residual_rms and points
// are left 0. Throws core::InvalidInput when the conic is not a non-degenerate hyperbola.
HyperbolaFit HyperbolaFromConic(const std::array<double, 6>& conic);

}  // namespace omnilrf::calibration
