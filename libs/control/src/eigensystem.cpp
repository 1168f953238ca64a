#include "clearance/control/eigensystem.hpp"

#include <algorithm>

namespace clearance::control {

Eigensystem::Eigensystem(int m)
    : tridiagonal(std::max(m, 1)),
      solver(std::max(m, 1)),
      diagonal(Eigen::VectorXd::Zero(m)),
      subdiagonal(Eigen::VectorXd::Zero(std::max(m - 1, 0))),
      workspace(Eigen::VectorXd::Zero(m)),
      Q(Eigen::MatrixXd::Identity(m, m)),
      values(Eigen::VectorXd::Zero(m)),
      vectors(Eigen::MatrixXd::Identity(m, m)) {
  if (m > 0) compute(Eigen::MatrixXd::Identity(m, m));  // sizes every internal buffer
}

void Eigensystem::compute(const Eigen::MatrixXd& gram) noexcept {
  const Eigen::Index m = gram.rows();
  if (m == 1) {
    values[0] = gram(0, 0);
    vectors(0, 0) = 1.0;
    return;
  }
  // G = Q T Qᵀ, T = Z Λ Zᵀ, so G = (Q Z) Λ (Q Z)ᵀ.
  tridiagonal.compute(gram);
  diagonal = tridiagonal.diagonal();
  subdiagonal = tridiagonal.subDiagonal();
  solver.computeFromTridiagonal(diagonal, subdiagonal, Eigen::ComputeEigenvectors);
  tridiagonal.matrixQ().evalTo(Q, workspace);
  values = solver.eigenvalues();
  vectors.noalias() = Q * solver.eigenvectors();
}

void reserveGramWorkspaces(int max_size, std::vector<Eigen::MatrixXd>& gram,
                           std::vector<Eigensystem>& eigen) {
  gram.resize(static_cast<std::size_t>(max_size) + 1);
  eigen.clear();
  eigen.reserve(static_cast<std::size_t>(max_size) + 1);
  for (int m = 0; m <= max_size; ++m) {
    gram[static_cast<std::size_t>(m)] = Eigen::MatrixXd::Zero(m, m);
    eigen.emplace_back(m);
  }
}

}  // namespace clearance::control
