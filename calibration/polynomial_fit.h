// Least-squares polynomial y = Σ c_k x^k, used for the thesis' distance → pixel curve
// (§5.2.2 III, Table 5.5, Fig. 5.19: a quartic from 20 LRF-distance / image-radius pairs, after
// Scaramuzza et al. 2006 who model the omnidirectional projection by such a polynomial).
// Solved by column-pivoted Householder QR of the Vandermonde matrix in the caller's units, so
// the coefficients compare directly with the thesis' printed ones; 1σ of each coefficient from
// σ²(AᵀA)⁻¹ with σ² = Σ residual² / (n − degree − 1).
// Pure functions; thread-safe.
#pragma once

#include <span>
#include <vector>

namespace omnilrf::calibration {

struct PolynomialFitOptions {
  // The thesis fits a quartic (Fig. 5.19).
  int degree = 4;
  void Validate() const;
};

struct PolynomialFit {
  std::vector<double> coefficients;        // c_0 … c_degree (ascending powers)
  std::vector<double> coefficient_stddev;  // 1σ, same order; 0 when n == degree + 1
  std::vector<double> residuals;           // y_i − p(x_i), in input order
  double residual_rms = 0.0;
  double max_abs_residual = 0.0;

  double Evaluate(double x) const;
};

// Evaluates Σ c_k x^k (ascending coefficients) by Horner's rule.
double EvaluatePolynomial(std::span<const double> coefficients, double x);

// Throws core::InvalidInput when sizes differ, values are not finite, or there are fewer than
// degree + 1 distinct x.
PolynomialFit FitPolynomial(std::span<const double> x, std::span<const double> y,
                            const PolynomialFitOptions& options = {});

}  // namespace omnilrf::calibration
