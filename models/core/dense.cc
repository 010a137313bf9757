#include "models/core/dense.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>

namespace omnilrf::core {

Eigen::VectorXd LeastSquares(const Eigen::MatrixXd& a, const Eigen::VectorXd& b) {
  return a.colPivHouseholderQr().solve(b);
}

Eigen::MatrixXd SolveSymmetric(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.ldlt().solve(b);
}

Eigen::VectorXd SolveFullPivot(const Eigen::MatrixXd& a, const Eigen::VectorXd& b) {
  return a.fullPivLu().solve(b);
}

std::optional<Eigen::MatrixXd> InverseFullPivot(const Eigen::MatrixXd& a) {
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(a);
  if (!lu.isInvertible()) return std::nullopt;
  return lu.inverse();
}

SymmetricEigen EigenSymmetric(const Eigen::MatrixXd& a) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(a);
  return {solver.eigenvalues(), solver.eigenvectors()};
}

GeneralEigen EigenGeneral(const Eigen::MatrixXd& a) {
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(a);
  return {solver.eigenvalues(), solver.eigenvectors()};
}

Svd SingularValueDecomposition(const Eigen::MatrixXd& a, bool full, bool with_u) {
  unsigned int options = full ? Eigen::ComputeFullV : Eigen::ComputeThinV;
  if (with_u) options |= full ? Eigen::ComputeFullU : Eigen::ComputeThinU;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, options);
  Svd result{.values = svd.singularValues(), .u = {}, .v = svd.matrixV()};
  if (with_u) result.u = svd.matrixU();
  return result;
}

}  // namespace omnilrf::core
