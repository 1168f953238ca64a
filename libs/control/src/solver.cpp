#include "clearance/control/solver.hpp"

#include <cmath>

namespace clearance::control {

LevelStack::LevelStack(int max_levels, int max_rows_, int nv_) : nv(nv_), max_rows(max_rows_) {
  levels.resize(static_cast<std::size_t>(max_levels));
  for (Level& level : levels) {
    level.J = Eigen::MatrixXd::Zero(max_rows, nv);
    level.r = Eigen::VectorXd::Zero(max_rows);
  }
}

ProjectionSolver::Eigensystem::Eigensystem(int m)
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

void ProjectionSolver::Eigensystem::compute(const Eigen::MatrixXd& gram) noexcept {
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

ProjectionSolver::ProjectionSolver(int max_rows, int nv, DampingSettings damping)
    : damping_(damping),
      P_(Eigen::MatrixXd::Identity(nv, nv)),
      A_(max_rows, nv),
      B_(max_rows, nv),
      C_(max_rows, nv),
      residual_(max_rows),
      y_(max_rows),
      sigma2_(max_rows),
      base_eps2_(max_rows),
      step_eps2_(max_rows) {
  gram_.resize(static_cast<std::size_t>(max_rows) + 1);
  eigen_.reserve(static_cast<std::size_t>(max_rows) + 1);
  for (int m = 0; m <= max_rows; ++m) {
    gram_[static_cast<std::size_t>(m)] = Eigen::MatrixXd::Zero(m, m);
    eigen_.emplace_back(m);
  }
}

void ProjectionSolver::solve(const LevelStack& stack, Eigen::Ref<Eigen::VectorXd> qdot,
                             SolveReport& report) noexcept {
  qdot.setZero();
  P_.setIdentity();
  pending_rows_ = 0;
  for (int i = 0; i < stack.count; ++i) {
    const LevelStack::Level& level = stack.levels[static_cast<std::size_t>(i)];
    const int m = level.rows;
    report.min_singular[static_cast<std::size_t>(i)] = 0.0;
    report.damped[static_cast<std::size_t>(i)] = false;
    report.rank[static_cast<std::size_t>(i)] = 0;
    report.step[static_cast<std::size_t>(i)] = 0.0;
    if (m == 0) continue;
    const double t = damping_.threshold;
    auto A = A_.topRows(m);
    auto B = B_.topRows(m);
    A.noalias() = level.J.topRows(m) * P_;
    auto res = residual_.head(m);
    res = level.r.head(m);
    res.noalias() -= level.J.topRows(m) * qdot;

    Eigen::MatrixXd& G = gram_[static_cast<std::size_t>(m)];
    G.noalias() = A * A.transpose();
    auto& eig = eigen_[static_cast<std::size_t>(m)];
    eig.compute(G);
    const Eigen::VectorXd& s2 = eig.values;  // ascending, σ²
    const Eigen::MatrixXd& U = eig.vectors;
    const double largest = std::max(s2[m - 1], 0.0);
    const double zero = damping_.rank_tolerance * damping_.rank_tolerance * std::max(largest, 1.0);
    double min_sigma = 0.0;
    // C = Uᵀ A (its rows are σ_k times the right singular vectors), B = f(Σ) C.
    auto C = C_.topRows(m);
    C.noalias() = U.transpose() * A;
    B = C;
    auto y = y_.head(m);
    y.noalias() = U.transpose() * res;
    int rank = 0;
    const double g = level.goal_damping;
    for (int k = 0; k < m; ++k) {
      const double sigma2 = std::max(s2[k], 0.0);
      sigma2_[k] = sigma2;
      base_eps2_[k] = -1.0;  // structural zero
      step_eps2_[k] = 0.0;
      if (sigma2 > zero) {
        const double sigma = std::sqrt(sigma2);
        ++rank;
        if (min_sigma == 0.0 || sigma < min_sigma) min_sigma = sigma;
        base_eps2_[k] = 0.0;
        if (sigma < t) {
          base_eps2_[k] = damping_.damping * damping_.damping * (1.0 - sigma2 / (t * t));
          report.damped[static_cast<std::size_t>(i)] = true;
        }
        step_eps2_[k] = base_eps2_[k];
        if (sigma < g) {
          step_eps2_[k] = std::max(step_eps2_[k], g * g * (1.0 - sigma2 / (g * g)));
          report.damped[static_cast<std::size_t>(i)] = true;
        }
      }
    }
    const double extra = trustDamping(m, level.trust_radius);
    report.trimmed[static_cast<std::size_t>(i)] = extra > 0.0;
    // The step takes the trust damping; the projector does not, so that the levels below stay
    // out of this level's directions whether or not its step was shortened.
    for (int k = 0; k < m; ++k) {
      if (base_eps2_[k] < 0.0) {
        B.row(k).setZero();
        y[k] = 0.0;
        continue;
      }
      B.row(k) *= 1.0 / (sigma2_[k] + base_eps2_[k]);
      y[k] *= 1.0 / (sigma2_[k] + step_eps2_[k] + extra);
    }
    report.min_singular[static_cast<std::size_t>(i)] = min_sigma;
    report.rank[static_cast<std::size_t>(i)] = rank;
    // q̇ += Aᵀ U f Uᵀ res (eq. 4);  P −= Aᵀ U f Uᵀ A (eq. 5), the last level's on request.
    double step2 = 0.0;  // ‖Σ_k v_k σ_k f_k y_k‖² (C's rows are σ_k v_kᵀ, orthogonal)
    for (int k = 0; k < m; ++k)
      if (base_eps2_[k] >= 0.0) step2 += sigma2_[k] * y[k] * y[k];
    report.step[static_cast<std::size_t>(i)] = std::sqrt(step2);
    qdot.noalias() += C.transpose() * y;
    if (i + 1 < stack.count)
      P_.noalias() -= C.transpose() * B;
    else
      pending_rows_ = m;
  }
}

double ProjectionSolver::trustDamping(int m, double radius) const noexcept {
  // ‖Δq̇(ε²)‖² = Σ σ_k² y_k² / (σ_k² + ε_k² + ε²)², decreasing in ε²: bisection on a log scale
  // between 0 and the ε² that meets the radius when every σ_k² + ε_k² is dropped.
  if (!std::isfinite(radius)) return 0.0;
  auto length2 = [&](double extra) {
    double sum = 0.0;
    for (int k = 0; k < m; ++k) {
      if (base_eps2_[k] < 0.0) continue;
      const double v = std::sqrt(sigma2_[k]) * y_[k] / (sigma2_[k] + step_eps2_[k] + extra);
      sum += v * v;
    }
    return sum;
  };
  const double r2 = radius * radius;
  if (length2(0.0) <= r2) return 0.0;
  double hi = 0.0;
  for (int k = 0; k < m; ++k)
    if (base_eps2_[k] >= 0.0) hi += std::sqrt(sigma2_[k]) * std::abs(y_[k]);
  hi = std::max(hi / radius, 1e-12);  // Σ σ|y| / ε² ≥ the step's length, so this ε² suffices
  double lo = 0.0;
  for (int iteration = 0; iteration < kTrustIterations; ++iteration) {
    const double mid = lo == 0.0 ? 0.5 * hi : std::sqrt(lo * hi);
    (length2(mid) > r2 ? lo : hi) = mid;
    if (hi - lo <= 1e-6 * hi) break;
  }
  return hi;
}

const Eigen::MatrixXd& ProjectionSolver::nullSpaceProjector() const {
  if (pending_rows_ > 0) {
    P_.noalias() -= C_.topRows(pending_rows_).transpose() * B_.topRows(pending_rows_);
    pending_rows_ = 0;
  }
  return P_;
}

}  // namespace clearance::control
