// Dense decompositions behind plain functions on dynamic-size matrices, compiled once here.
// Eigen's decompositions are heavy templates — each use costs seconds of compile time, and many
// more under the sanitizers — while the callers (the calibration fits: circles, conics, boards,
// polynomials) run them a handful of times on small matrices, where the dynamic-size path costs
// nothing measurable. Hot paths (a 3 × 3 solve per scan-matching iteration) keep Eigen's
// fixed-size code inline.
#pragma once

#include <Eigen/Core>
#include <optional>

namespace omnilrf::core {

// x minimising ‖A x − b‖ (column-pivoting Householder QR: rank-revealing, so a rank-deficient A
// gives a basic solution instead of garbage).
Eigen::VectorXd LeastSquares(const Eigen::MatrixXd& a, const Eigen::VectorXd& b);

// A X = B for a symmetric positive (semi-)definite A by LDLᵀ with pivoting.
Eigen::MatrixXd SolveSymmetric(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

// A x = b for a square A by LU with full pivoting.
Eigen::VectorXd SolveFullPivot(const Eigen::MatrixXd& a, const Eigen::VectorXd& b);

// A⁻¹ by LU with full pivoting; nullopt when A is not invertible (Eigen's rank threshold).
std::optional<Eigen::MatrixXd> InverseFullPivot(const Eigen::MatrixXd& a);

// A symmetric matrix's eigenvalues (ascending) and unit eigenvectors (columns, in that order).
struct SymmetricEigen {
  Eigen::VectorXd values;
  Eigen::MatrixXd vectors;
};
SymmetricEigen EigenSymmetric(const Eigen::MatrixXd& a);

// A general real square matrix's eigenvalues and eigenvectors (columns), complex.
struct GeneralEigen {
  Eigen::VectorXcd values;
  Eigen::MatrixXcd vectors;
};
GeneralEigen EigenGeneral(const Eigen::MatrixXd& a);

// Singular value decomposition A = U Σ Vᵀ by two-sided Jacobi rotations (accurate for small
// matrices); singular values descending. `full`: square U (rows × rows) and V (cols × cols);
// otherwise the thin ones. U is computed only when `with_u`.
struct Svd {
  Eigen::VectorXd values;
  Eigen::MatrixXd u;
  Eigen::MatrixXd v;
};
Svd SingularValueDecomposition(const Eigen::MatrixXd& a, bool full, bool with_u = false);

}  // namespace omnilrf::core
