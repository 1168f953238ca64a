#pragma once
// The eigen-decomposition of a small symmetric matrix with every buffer it needs, for the
// solvers' Gram matrices. Eigen's SelfAdjointEigenSolver::compute allocates a Householder
// workspace on each call; this runs its two stages (tridiagonalisation, implicit QL on the
// tridiagonal) with a kept workspace, so compute() allocates nothing for its own size m.

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <vector>

namespace clearance::control {

struct Eigensystem {
  explicit Eigensystem(int m);
  /// `gram`: m x m, symmetric.
  void compute(const Eigen::MatrixXd& gram) noexcept;
  Eigen::Tridiagonalization<Eigen::MatrixXd> tridiagonal;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver;
  Eigen::VectorXd diagonal, subdiagonal, workspace;
  Eigen::MatrixXd Q;
  Eigen::VectorXd values;   ///< ascending
  Eigen::MatrixXd vectors;  ///< columns, orthonormal
};

/// Z (nv x (nv − r), written into the first nv − r columns of `Z`): an orthonormal basis of the
/// complement of the r orthonormal columns of `U`, as the last columns of the orthogonal factor
/// of U's Householder QR. `H` (nv x ≥ r), `tau` and `work` (nv) are workspaces. No allocation.
void orthonormalComplement(const Eigen::Ref<const Eigen::MatrixXd>& U, Eigen::MatrixXd& H,
                           Eigen::VectorXd& tau, Eigen::VectorXd& work, Eigen::MatrixXd& Z);

/// Gram matrices and eigensystems of every size 0..max_size (indexed by size), so that a
/// solver's cycle finds the one of each size it meets already allocated.
void reserveGramWorkspaces(int max_size, std::vector<Eigen::MatrixXd>& gram,
                           std::vector<Eigensystem>& eigen);

}  // namespace clearance::control
