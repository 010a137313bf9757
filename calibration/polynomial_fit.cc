#include "calibration/polynomial_fit.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "models/core/dense.h"
#include "models/core/error.h"

namespace omnilrf::calibration {

void PolynomialFitOptions::Validate() const {
  if (degree < 0 || degree > 12) {
    throw core::InvalidOptions("PolynomialFitOptions::degree = " + std::to_string(degree) +
                               "; must be in [0, 12]");
  }
}

double EvaluatePolynomial(std::span<const double> coefficients, double x) {
  double value = 0.0;
  for (size_t k = coefficients.size(); k-- > 0;) value = value * x + coefficients[k];
  return value;
}

double PolynomialFit::Evaluate(double x) const { return EvaluatePolynomial(coefficients, x); }

PolynomialFit FitPolynomial(std::span<const double> x, std::span<const double> y,
                            const PolynomialFitOptions& options) {
  options.Validate();
  if (x.size() != y.size()) {
    throw core::InvalidInput("FitPolynomial: " + std::to_string(x.size()) + " x values but " +
                             std::to_string(y.size()) + " y values");
  }
  std::set<double> distinct;
  for (size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      throw core::InvalidInput("FitPolynomial: pair " + std::to_string(i) + " is not finite");
    }
    distinct.insert(x[i]);
  }
  const int terms = options.degree + 1;
  if (static_cast<int>(distinct.size()) < terms) {
    throw core::InvalidInput("FitPolynomial: " + std::to_string(distinct.size()) +
                             " distinct x values; degree " + std::to_string(options.degree) +
                             " needs at least " + std::to_string(terms));
  }
  const Eigen::Index n = static_cast<Eigen::Index>(x.size());
  Eigen::MatrixXd a(n, terms);
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    double power = 1.0;
    for (int k = 0; k < terms; ++k) {
      a(i, k) = power;
      power *= x[i];
    }
    b(i) = y[i];
  }
  const Eigen::VectorXd c = core::LeastSquares(a, b);
  PolynomialFit fit;
  fit.coefficients.assign(c.data(), c.data() + c.size());
  const Eigen::VectorXd r = b - a * c;
  fit.residuals.assign(r.data(), r.data() + r.size());
  fit.residual_rms = std::sqrt(r.squaredNorm() / static_cast<double>(n));
  fit.max_abs_residual = r.cwiseAbs().maxCoeff();
  fit.coefficient_stddev.assign(terms, 0.0);
  const auto inverse = n > terms ? core::InverseFullPivot(a.transpose() * a) : std::nullopt;
  if (inverse) {
    const double sigma_sq = r.squaredNorm() / static_cast<double>(n - terms);
    const Eigen::MatrixXd cov = sigma_sq * *inverse;
    for (int k = 0; k < terms; ++k) fit.coefficient_stddev[k] = std::sqrt(std::max(0.0, cov(k, k)));
  }
  return fit;
}

}  // namespace omnilrf::calibration
