#include "clearance/control/solver.hpp"

#include <cmath>

namespace clearance::control {

LevelStack::LevelStack(int max_levels, int max_rows_, int nv_) : nv(nv_), max_rows(max_rows_) {
  levels.resize(static_cast<std::size_t>(max_levels));
  for (Level& level : levels) {
    level.J = Eigen::MatrixXd::Zero(max_rows, nv);
    level.r = Eigen::VectorXd::Zero(max_rows);
    level.lower = Eigen::VectorXd::Zero(max_rows);
    level.upper = Eigen::VectorXd::Zero(max_rows);
    level.inequality.assign(static_cast<std::size_t>(max_rows), 0);
  }
}

ProjectionSolver::ProjectionSolver(int max_rows, int nv, DampingSettings damping, int max_levels)
    : damping_(damping),
      P_(Eigen::MatrixXd::Identity(nv, nv)),
      A_(max_rows, nv),
      B_(max_rows, nv),
      C_(max_rows, nv),
      residual_(max_rows),
      y_(max_rows),
      sigma2_(max_rows),
      base_eps2_(max_rows),
      step_eps2_(max_rows),
      R_(nv, nv),
      H_(nv, nv),
      T_(max_rows, nv),
      Z_(nv, nv),
      tau_(nv),
      householder_(nv),
      basis_z_(nv),
      basis_w_(nv),
      previous_step_(static_cast<std::size_t>(max_levels), Eigen::VectorXd::Zero(nv)),
      previous_valid_(static_cast<std::size_t>(max_levels), 0),
      before_(nv),
      memory_p_(std::max(max_rows, nv)) {
  reserveGramWorkspaces(max_rows, gram_, eigen_);
}

void ProjectionSolver::solve(const LevelStack& stack, Eigen::Ref<Eigen::VectorXd> qdot,
                             SolveReport& report) noexcept {
  qdot.setZero();
  pending_rows_ = 0;
  pending_basis_ = 0;
  removed_ = 0;
  // While nothing is damped, P_{i-1} = I − R Rᵀ with R's columns the unit directions the levels
  // above took (orthonormal: each level's rows act in the null space of the ones above), so P
  // is kept by R alone: J P = J − (J R) Rᵀ costs 2r/nv of the dense product and no level pays
  // the nv x nv update of eq. 5. The first damped level (a partial removal, which R cannot
  // express) makes P explicit for the rest of the solve.
  implicit_ = true;
  for (int i = 0; i < stack.count; ++i) {
    const LevelStack::Level& level = stack.levels[static_cast<std::size_t>(i)];
    const int m = level.rows;
    const auto index = static_cast<std::size_t>(i);
    report.min_singular[index] = 0.0;
    report.damped[index] = false;
    report.rank[index] = 0;
    report.step[index] = 0.0;
    report.trimmed[index] = false;
    const bool remembers = level.step_memory > 0.0 && index < previous_step_.size();
    if (m == 0) {
      if (remembers) previous_valid_[index] = 0;
      continue;
    }
    if (remembers) before_ = qdot;
    memory_on_ = remembers && previous_valid_[index];
    auto res = residual_.head(m);
    res = level.r.head(m);
    res.noalias() -= level.J.topRows(m) * qdot;
    const bool last = i + 1 == stack.count;
    // The last level needs no projector update, only its step; when the levels above left a
    // null space of k < m dimensions, (J P)⁺ = Z (J Z)⁺ with Z an orthonormal basis of it, and
    // the k x k Gram replaces the m x m one (JVRC-1's posture: 13 x 13 instead of 34 x 34).
    if (use_basis_ && last && implicit_ && removed_ > 0 && removed_ < stack.nv &&
        stack.nv - removed_ < m) {
      solveInNullSpaceBasis(level, report, index, qdot);
      rememberStep(remembers, index, qdot);
      continue;
    }
    auto A = A_.topRows(m);
    auto B = B_.topRows(m);
    if (!implicit_) {
      A.noalias() = level.J.topRows(m) * P_;
    } else {
      A = level.J.topRows(m);
      if (removed_ > 0) {
        auto T = T_.topLeftCorner(m, removed_);
        T.noalias() = level.J.topRows(m) * R_.leftCols(removed_);
        A.noalias() -= T * R_.leftCols(removed_).transpose();
      }
    }
    Eigen::MatrixXd& G = gram_[static_cast<std::size_t>(m)];
    G.noalias() = A * A.transpose();
    auto& eig = eigen_[static_cast<std::size_t>(m)];
    eig.compute(G);
    const Eigen::MatrixXd& U = eig.vectors;
    // C = Uᵀ A (its rows are σ_k times the right singular vectors), B = f(Σ) C.
    auto C = C_.topRows(m);
    C.noalias() = U.transpose() * A;
    B = C;
    auto y = y_.head(m);
    y.noalias() = U.transpose() * res;
    if (memory_on_) {
      // v_kᵀ Δq̇_prev = C_k Δq̇_prev / σ_k (σ_k = 0 directions are structural zeros: unused).
      auto p = memory_p_.head(m);
      p.noalias() = C * previous_step_[index];
      for (int k = 0; k < m; ++k)
        p[k] = eig.values[k] > 0.0 ? p[k] / std::sqrt(eig.values[k]) : 0.0;
    }
    classifySpectrum(m, eig.values, level, report, index);
    bool damped = false;
    for (int k = 0; k < m; ++k) {
      if (base_eps2_[k] < 0.0) {
        B.row(k).setZero();
        y[k] = 0.0;
        continue;
      }
      damped = damped || base_eps2_[k] > 0.0;
      B.row(k) *= 1.0 / (sigma2_[k] + base_eps2_[k]);
      y[k] *= 1.0 / (sigma2_[k] + step_eps2_[k] + trust_eps2_);
    }
    // q̇ += Aᵀ U f Uᵀ res (eq. 4);  P −= Aᵀ U f Uᵀ A (eq. 5), the last level's on request.
    qdot.noalias() += C.transpose() * y;
    rememberStep(remembers, index, qdot);
    if (last) {
      pending_rows_ = m;
      continue;
    }
    if (implicit_ && damped) makeProjectorExplicit();
    if (!implicit_) {
      P_.noalias() -= C.transpose() * B;
      continue;
    }
    for (int k = 0; k < m && removed_ < stack.nv; ++k)
      if (base_eps2_[k] >= 0.0) R_.col(removed_++) = C.row(k).transpose() / std::sqrt(sigma2_[k]);
  }
}

void ProjectionSolver::rememberStep(bool remembers, std::size_t index,
                                    const Eigen::Ref<const Eigen::VectorXd>& qdot) noexcept {
  if (!remembers) return;
  previous_step_[index] = qdot - before_;
  previous_valid_[index] = 1;
}

void ProjectionSolver::makeProjectorExplicit() const noexcept {
  P_.setIdentity();
  if (removed_ > 0) P_.noalias() -= R_.leftCols(removed_) * R_.leftCols(removed_).transpose();
  implicit_ = false;
}

void ProjectionSolver::classifySpectrum(int m, const Eigen::VectorXd& s2,
                                        const LevelStack::Level& level, SolveReport& report,
                                        std::size_t index) noexcept {
  const double t = damping_.threshold;
  const double g = level.goal_damping;
  const double largest = std::max(s2[m - 1], 0.0);
  const double zero = damping_.rank_tolerance * damping_.rank_tolerance * std::max(largest, 1.0);
  double min_sigma = 0.0;
  int rank = 0;
  for (int k = 0; k < m; ++k) {
    const double sigma2 = std::max(s2[k], 0.0);
    sigma2_[k] = sigma2;
    base_eps2_[k] = -1.0;  // structural zero
    step_eps2_[k] = 0.0;
    if (sigma2 <= zero) continue;
    const double sigma = std::sqrt(sigma2);
    ++rank;
    if (min_sigma == 0.0 || sigma < min_sigma) min_sigma = sigma;
    base_eps2_[k] = 0.0;
    if (sigma < t) {
      base_eps2_[k] = damping_.damping * damping_.damping * (1.0 - sigma2 / (t * t));
      report.damped[index] = true;
    }
    step_eps2_[k] = base_eps2_[k];
    if (sigma < g) {
      step_eps2_[k] = std::max(step_eps2_[k], g * g * (1.0 - sigma2 / (g * g)));
      report.damped[index] = true;
    }
    if (memory_on_) {
      // Level::step_memory: σ y + ε₁² p over σ² + ε² + ε₁² (y is the residual's share, y σ the
      // undamped step's numerator).
      const double e1 = level.step_memory * level.step_memory;
      y_[k] += e1 * memory_p_[k] / sigma;
      step_eps2_[k] += e1;
    }
  }
  report.min_singular[index] = min_sigma;
  report.rank[index] = rank;
  // The step takes the trust damping; the projector does not, so that the levels below stay
  // out of this level's directions whether or not its step was shortened.
  trust_eps2_ = trustDamping(m, level.trust_radius);
  report.trimmed[index] = trust_eps2_ > 0.0;
  double step2 = 0.0;  // ‖Σ_k v_k σ_k f_k y_k‖², y before scaling (the v_k are orthonormal)
  for (int k = 0; k < m; ++k) {
    if (base_eps2_[k] < 0.0) continue;
    const double f = 1.0 / (sigma2_[k] + step_eps2_[k] + trust_eps2_);
    step2 += sigma2_[k] * y_[k] * y_[k] * f * f;
  }
  report.step[index] = std::sqrt(step2);
}

void ProjectionSolver::solveInNullSpaceBasis(const LevelStack::Level& level, SolveReport& report,
                                             std::size_t index,
                                             Eigen::Ref<Eigen::VectorXd> qdot) noexcept {
  const int nv = static_cast<int>(P_.rows());
  const int r = removed_;
  const int k = nv - r;
  const int m = level.rows;
  // Householder QR of R (nv x r): Q = H_0 ⋯ H_{r-1}, and Z = Q's last k columns, the orthonormal
  // complement of R's columns, i.e. of the directions the levels above took (P = Z Zᵀ).
  orthonormalComplement(R_.leftCols(r), H_, tau_, householder_, Z_);  // R_ stays intact
  auto Z = Z_.leftCols(k);
  // (J Z)⁺ from the k x k Gram (J Z)ᵀ(J Z) = V Σ² Vᵀ: (J Z)⁺ res = V f(Σ) Vᵀ (J Z)ᵀ res, with the
  // level's damping, rank tolerance and trust radius applied to the same singular values as the
  // m x m route (those of J P = (J Z) Zᵀ).
  auto M = A_.topLeftCorner(m, k);
  M.noalias() = level.J.topRows(m) * Z;
  Eigen::MatrixXd& G = gram_[static_cast<std::size_t>(k)];
  G.noalias() = M.transpose() * M;
  auto& eig = eigen_[static_cast<std::size_t>(k)];
  eig.compute(G);
  const Eigen::MatrixXd& V = eig.vectors;
  auto z = basis_z_.head(k);
  z.noalias() = M.transpose() * residual_.head(m);
  auto y = y_.head(k);
  y.noalias() = V.transpose() * z;  // σ_k times the m x m route's Uᵀ res
  const double largest = std::max(eig.values[k - 1], 0.0);
  const double zero = damping_.rank_tolerance * damping_.rank_tolerance * std::max(largest, 1.0);
  for (int c = 0; c < k; ++c) {
    const double sigma2 = std::max(eig.values[c], 0.0);
    y[c] = sigma2 > zero ? y[c] / std::sqrt(sigma2) : 0.0;
  }
  if (memory_on_) {
    // The level's unit directions are Z V: p = Vᵀ Zᵀ Δq̇_prev.
    auto zp = basis_w_.head(k);
    zp.noalias() = Z.transpose() * previous_step_[index];
    memory_p_.head(k).noalias() = V.transpose() * zp;
  }
  classifySpectrum(k, eig.values, level, report, index);
  auto w = basis_w_.head(k);  // σ f y per direction, so that the step is V w
  for (int c = 0; c < k; ++c) {
    w[c] = base_eps2_[c] < 0.0
               ? 0.0
               : std::sqrt(sigma2_[c]) * y[c] / (sigma2_[c] + step_eps2_[c] + trust_eps2_);
    // The projector's weights, for nullSpaceProjector(): σ² / (σ² + ε²_base).
    sigma2_[c] = base_eps2_[c] < 0.0 ? 0.0 : sigma2_[c] / (sigma2_[c] + base_eps2_[c]);
  }
  z.noalias() = V * w;
  qdot.noalias() += Z * z;
  pending_basis_ = k;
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
  if (implicit_) makeProjectorExplicit();
  if (pending_rows_ > 0) {
    P_.noalias() -= C_.topRows(pending_rows_).transpose() * B_.topRows(pending_rows_);
    pending_rows_ = 0;
  }
  if (pending_basis_ > 0) {
    // P_n = P_{n-1} − Z V diag(σ²/(σ² + ε²)) Vᵀ Zᵀ (outside the cycle: this allocates).
    const int k = pending_basis_;
    const Eigen::MatrixXd ZV = Z_.leftCols(k) * eigen_[static_cast<std::size_t>(k)].vectors;
    P_.noalias() -= ZV * sigma2_.head(k).asDiagonal() * ZV.transpose();
    pending_basis_ = 0;
  }
  return P_;
}

}  // namespace clearance::control
