#include "clearance/control/eigensystem.hpp"

#include <Eigen/Householder>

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

void orthonormalComplement(const Eigen::Ref<const Eigen::MatrixXd>& U, Eigen::MatrixXd& H,
                           Eigen::VectorXd& tau, Eigen::VectorXd& work, Eigen::MatrixXd& Z) {
  const auto nv = U.rows(), r = U.cols(), k = nv - r;
  auto h = H.leftCols(r);
  h = U;
  for (Eigen::Index j = 0; j < r; ++j) {
    double beta = 0.0;
    h.col(j).tail(nv - j).makeHouseholderInPlace(tau[j], beta);
    h(j, j) = beta;
    if (j + 1 < r)
      h.bottomRightCorner(nv - j, r - j - 1)
          .applyHouseholderOnTheLeft(h.col(j).tail(nv - j - 1), tau[j], work.data());
  }
  auto z = Z.leftCols(k);
  z.setZero();
  z.bottomRows(k).setIdentity();
  for (Eigen::Index j = r - 1; j >= 0; --j)
    z.bottomRows(nv - j).applyHouseholderOnTheLeft(h.col(j).tail(nv - j - 1), tau[j], work.data());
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
