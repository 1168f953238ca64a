#include "clearance/control/hqp_solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace clearance::control {
namespace {

/// A working-set row whose remainder after Gram-Schmidt is below this share of its norm lies in
/// the span of the rows before it (consistent, since the iterate satisfies both): it adds no
/// direction and gets no multiplier.
constexpr double kDependent = 1e-9;
/// Steps along a row below this (in its units per unit step) do not move it toward its bound.
constexpr double kParallel = 1e-14;
/// A multiplier above this holds its bound strictly (the optimum cannot slide off it for free).
constexpr double kStrictMultiplier = 1e-9;

}  // namespace

HqpSolver::HqpSolver(int max_levels, int max_rows, int nv, HqpSettings settings)
    : settings_(settings),
      nv_(nv),
      max_rows_(max_rows),
      x_(Eigen::VectorXd::Zero(nv)),
      p_(Eigen::VectorXd::Zero(nv)),
      start_(Eigen::VectorXd::Zero(nv)),
      last_(Eigen::VectorXd::Zero(nv)),
      grad_(Eigen::VectorXd::Zero(nv)),
      hard_(Eigen::MatrixXd::Zero(max_levels * max_rows, nv)),
      hard_lo_(Eigen::VectorXd::Zero(max_levels * max_rows)),
      hard_hi_(Eigen::VectorXd::Zero(max_levels * max_rows)),
      hard_state_(static_cast<std::size_t>(max_levels * max_rows), kFree),
      hard_from_inequality_(static_cast<std::size_t>(max_levels * max_rows), 0),
      hard_level_(static_cast<std::size_t>(max_levels * max_rows), 0),
      hard_row_(static_cast<std::size_t>(max_levels * max_rows), 0),
      hard_x_(Eigen::VectorXd::Zero(max_levels * max_rows)),
      hard_p_(Eigen::VectorXd::Zero(max_levels * max_rows)),
      level_x_(Eigen::VectorXd::Zero(std::max(max_rows, nv))),
      level_p_(Eigen::VectorXd::Zero(std::max(max_rows, nv))),
      U_(Eigen::MatrixXd::Zero(nv, nv)),
      L_(Eigen::MatrixXd::Zero(nv, nv)),
      basis_of_(static_cast<std::size_t>(nv), -1),
      coeff_(Eigen::VectorXd::Zero(nv)),
      pass_(Eigen::VectorXd::Zero(nv)),
      lambda_(Eigen::VectorXd::Zero(nv)),
      work_(static_cast<std::size_t>(max_levels * max_rows), -1),
      rows_(Eigen::MatrixXd::Zero(max_rows, nv)),
      target_(Eigen::VectorXd::Zero(max_rows)),
      residual_(Eigen::VectorXd::Zero(max_rows)),
      A_(Eigen::MatrixXd::Zero(max_rows, nv)),
      T_(Eigen::MatrixXd::Zero(max_rows, nv)),
      row_of_(static_cast<std::size_t>(max_rows), -1),
      Z_(Eigen::MatrixXd::Zero(nv, nv)),
      H_(Eigen::MatrixXd::Zero(nv, nv)),
      tau_(Eigen::VectorXd::Zero(nv)),
      householder_(Eigen::VectorXd::Zero(nv)),
      zk_(Eigen::VectorXd::Zero(nv)),
      zc_(Eigen::VectorXd::Zero(nv)),
      old_(Eigen::MatrixXd::Zero(nv, nv)),
      y_(Eigen::VectorXd::Zero(std::max(max_rows, nv))),
      level_state_(static_cast<std::size_t>(max_rows), kFree),
      slack_(Eigen::VectorXd::Zero(max_rows)),
      warm_(static_cast<std::size_t>(max_levels),
            std::vector<unsigned char>(static_cast<std::size_t>(max_rows), kFree)),
      warm_rows_(static_cast<std::size_t>(max_levels), -1),
      P_(Eigen::MatrixXd::Identity(nv, nv)) {
  reserveGramWorkspaces(std::max(max_rows, nv), gram_, eigen_);
}

void HqpSolver::solve(const LevelStack& stack, Eigen::Ref<Eigen::VectorXd> qdot,
                      SolveReport& report) noexcept {
  // The lexicographic optimum does not depend on where the active-set search starts; the
  // previous cycle's q̇ is usually close to it (few bounds cross on the way: JVRC-1's ball run
  // took 70 iterations a cycle from q̇ = 0, with the acceleration box of the joint bounds).
  x_ = last_;
  hard_count_ = 0;
  work_count_ = 0;
  unique_level_ = -1;
  Z_.setIdentity();  // the null space of an empty working set
  z_cols_ = nv_;
  z_valid_ = true;
  basis_ = 0;
  report.iterations = 0;
  report.active = 0;
  report.cap_reached = false;
  for (int i = 0; i < stack.count; ++i) {
    const auto index = static_cast<std::size_t>(i);
    report.min_singular[index] = 0.0;
    report.damped[index] = false;
    report.rank[index] = 0;
    report.trimmed[index] = false;
    report.step[index] = 0.0;
    const LevelStack::Level& level = stack.levels[index];
    if (level.rows == 0) continue;
    start_ = x_;  // the level's share of q̇, for the report
    report.iterations += solveLevel(&level, i, report);
    report.step[index] = (x_ - start_).norm();
    // An equality level whose rows have full rank in the null space left to it fixes q̇ (a
    // full-rank posture closing the stack usually does): its objective is strictly convex there,
    // so no level below can move q̇, and neither they nor the least-norm refinement need its rows
    // as constraints. (Inequality rows do not qualify: one held at its bound with no violation
    // adds curvature to the step's problem that the level's own optimum does not have; nor does
    // a bound of a level above held with a zero multiplier: q̇ could leave it at no cost.)
    if (report.rank[index] == nv_ - basis_ && !report.damped[index] &&
        std::none_of(level.inequality.begin(), level.inequality.begin() + level.rows,
                     [](unsigned char f) { return f != 0; }) &&
        boundsAreStrict()) {
      unique_level_ = i;
      unique_rows_ = level.rows;
      break;
    }
    fixLevel(level, i);
  }
  if (unique_level_ < 0) report.iterations += solveLevel(nullptr, -1, report);
  // Active: inequality rows on a bound at the end (in the working set, or tight there after a
  // later level fixed the same direction), and the violated ones, fixed at what they reached.
  for (int h = 0; h < hard_count_; ++h) {
    const auto hs = static_cast<std::size_t>(h);
    if (!hard_from_inequality_[hs]) continue;
    const double s = hard_.row(h).dot(x_), tol = settings_.feasibility_tolerance * 10;
    if (hard_state_[hs] != kFree || std::abs(s - hard_lo_[h]) <= tol ||
        std::abs(s - hard_hi_[h]) <= tol)
      ++report.active;
  }
  if (unique_level_ >= 0)
    for (int k = 0; k < unique_rows_; ++k)
      if (level_state_[static_cast<std::size_t>(k)] != kFree) ++report.active;
  qdot = x_;
  last_ = x_;
  // The next cycle starts each inequality row where the whole solve left it: at a bound only
  // when it is in the final working set (the states at the end of its own level would keep a
  // row there that a level below released, and every cycle would release it again).
  for (int i = 0; i < stack.count; ++i)
    std::fill(warm_[static_cast<std::size_t>(i)].begin(), warm_[static_cast<std::size_t>(i)].end(),
              static_cast<unsigned char>(kFree));
  for (int h = 0; h < hard_count_; ++h) {
    const auto hs = static_cast<std::size_t>(h);
    if (hard_from_inequality_[hs] && (hard_state_[hs] == kLower || hard_state_[hs] == kUpper))
      warm_[static_cast<std::size_t>(hard_level_[hs])][static_cast<std::size_t>(hard_row_[hs])] =
          hard_state_[hs];
  }
  if (unique_level_ >= 0)
    for (int k = 0; k < unique_rows_; ++k)
      warm_[static_cast<std::size_t>(unique_level_)][static_cast<std::size_t>(k)] =
          level_state_[static_cast<std::size_t>(k)];
}

int HqpSolver::solveLevel(const LevelStack::Level* level, int level_index,
                          SolveReport& report) noexcept {
  const int m = level ? level->rows : 0;
  const double tol = settings_.feasibility_tolerance;
  const bool warm = level && warm_rows_[static_cast<std::size_t>(level_index)] == m;
  track_z_ = nv_ - basis_ < m;
  struct Untrack {
    bool& flag;
    ~Untrack() { flag = false; }
  } untrack{track_z_};
  // The level's inequality rows start at a bound when they violate it, or when they ended the
  // previous cycle there (warm start); their slack makes either start feasible.
  for (int k = 0; k < m; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    level_state_[ks] = kFree;
    slack_[k] = 0.0;
    if (!level->inequality[ks]) continue;
    const double s = level->J.row(k).dot(x_);
    const unsigned char before =
        warm ? warm_[static_cast<std::size_t>(level_index)][ks] : static_cast<unsigned char>(kFree);
    if (std::isfinite(level->lower[k]) && (s < level->lower[k] - tol || before == kLower)) {
      level_state_[ks] = kLower;
      slack_[k] = s - level->lower[k];
    } else if (std::isfinite(level->upper[k]) && (s > level->upper[k] + tol || before == kUpper)) {
      level_state_[ks] = kUpper;
      slack_[k] = s - level->upper[k];
    }
  }

  for (int iteration = 0; iteration < settings_.max_iterations; ++iteration) {
    // The equality-constrained step on this working set.
    int n = 0;
    for (int k = 0; k < m; ++k) {
      const auto ks = static_cast<std::size_t>(k);
      if (level->inequality[ks] && level_state_[ks] == kFree) continue;
      rows_.row(n) = level->J.row(k);
      target_[n] = !level->inequality[ks]       ? level->r[k]
                   : level_state_[ks] == kLower ? level->lower[k]
                                                : level->upper[k];
      row_of_[static_cast<std::size_t>(n)] = k;
      ++n;
    }
    if (!level) {
      // The least-norm point of the lexicographic optimum: p = −(I − U Uᵀ) x.
      p_ = -x_;
      if (basis_ > 0) {
        coeff_.head(basis_).noalias() = U_.leftCols(basis_).transpose() * x_;
        p_.noalias() += U_.leftCols(basis_) * coeff_.head(basis_);
      }
    } else if (n == 0) {
      p_.setZero();
    } else {
      leastSquaresStep(n, level, level_index, report);
    }

    // Ratio test: the first bound the step meets, of a hard row or of one of the level's free
    // inequality rows (whose slack goes to 0 along the step: v(α) = (1 − α) v).
    double alpha = 1.0;
    int block_hard = -1, block_row = -1;
    unsigned char block_state = kFree;
    // Row values and rates by matrix-vector products (the matrices are column-major).
    auto hard_x = hard_x_.head(hard_count_), hard_p = hard_p_.head(hard_count_);
    hard_x.noalias() = hard_.topRows(hard_count_) * x_;
    hard_p.noalias() = hard_.topRows(hard_count_) * p_;
    auto level_x = level_x_.head(m), level_p = level_p_.head(m);
    if (m > 0) {
      level_x.noalias() = level->J.topRows(m) * x_;
      level_p.noalias() = level->J.topRows(m) * p_;
    }
    for (int h = 0; h < hard_count_; ++h) {
      if (hard_state_[static_cast<std::size_t>(h)] != kFree) continue;
      const double ap = hard_p[h];
      if (std::abs(ap) <= kParallel) continue;
      const double ax = hard_x[h];
      const double bound = ap < 0 ? hard_lo_[h] : hard_hi_[h];
      if (!std::isfinite(bound)) continue;
      const double t = std::max(0.0, (bound - ax) / ap);
      if (t < alpha) {
        alpha = t;
        block_hard = h;
        block_row = -1;
        block_state = ap < 0 ? kLower : kUpper;
      }
    }
    for (int k = 0; k < m; ++k) {
      const auto ks = static_cast<std::size_t>(k);
      if (!level->inequality[ks] || level_state_[ks] != kFree) continue;
      const double d = level_p[k] + slack_[k];
      if (std::abs(d) <= kParallel) continue;
      const double value = level_x[k] - slack_[k];
      const double bound = d < 0 ? level->lower[k] : level->upper[k];
      if (!std::isfinite(bound)) continue;
      const double t = std::max(0.0, (bound - value) / d);
      if (t < alpha) {
        alpha = t;
        block_row = k;
        block_hard = -1;
        block_state = d < 0 ? kLower : kUpper;
      }
    }
    x_.noalias() += alpha * p_;
    for (int k = 0; k < m; ++k) {
      const auto ks = static_cast<std::size_t>(k);
      if (!level->inequality[ks]) continue;
      if (level_state_[ks] == kFree)
        slack_[k] *= 1.0 - alpha;
      else
        slack_[k] = level_x[k] + alpha * level_p[k] -
                    (level_state_[ks] == kLower ? level->lower[k] : level->upper[k]);
    }
    if (block_hard >= 0) {
      hard_state_[static_cast<std::size_t>(block_hard)] = block_state;
      addWorking(block_hard);
      continue;
    }
    if (block_row >= 0) {
      level_state_[static_cast<std::size_t>(block_row)] = block_state;
      slack_[block_row] = 0.0;  // on its bound, exactly
      continue;
    }

    // A full step: optimal on this working set. Multipliers decide whether it is optimal.
    if (!level) {
      grad_ = x_;
    } else {
      grad_.setZero();
      for (int j = 0; j < n; ++j)
        grad_ += (rows_.row(j).dot(x_) - target_[j]) * rows_.row(j).transpose();
    }
    multipliers();
    double worst = settings_.dual_tolerance;
    int drop_hard = -1, drop_row = -1;
    for (int b = 0; b < basis_; ++b) {
      const int h = basis_of_[static_cast<std::size_t>(b)];
      const unsigned char s = hard_state_[static_cast<std::size_t>(h)];
      const double wrong = s == kLower ? -lambda_[b] : s == kUpper ? lambda_[b] : 0.0;
      if (wrong > worst) {
        worst = wrong;
        drop_hard = h;
        drop_row = -1;
      }
    }
    for (int k = 0; k < m; ++k) {
      const auto ks = static_cast<std::size_t>(k);
      if (!level->inequality[ks] || level_state_[ks] == kFree) continue;
      // At a lower bound the multiplier is −v: a row that the objective would pull inside its
      // bounds (v > 0) leaves the working set; at an upper bound, +v.
      const double wrong = level_state_[ks] == kLower ? slack_[k] : -slack_[k];
      if (wrong > worst) {
        worst = wrong;
        drop_row = k;
        drop_hard = -1;
      }
    }
    if (drop_hard >= 0) {
      hard_state_[static_cast<std::size_t>(drop_hard)] = kFree;
      removeWorking(drop_hard);
    } else if (drop_row >= 0) {
      level_state_[static_cast<std::size_t>(drop_row)] = kFree;
    } else {
      return iteration + 1;
    }
  }
  report.cap_reached = true;
  return settings_.max_iterations;
}

bool HqpSolver::boundsAreStrict() const noexcept {
  // After the last dual check: every working row is independent, and every inequality among
  // them holds with a multiplier clearly of the right sign.
  if (work_count_ != basis_) return false;
  for (int b = 0; b < basis_; ++b) {
    const unsigned char s =
        hard_state_[static_cast<std::size_t>(basis_of_[static_cast<std::size_t>(b)])];
    if (s == kFixed) continue;
    const double signed_multiplier = s == kLower ? lambda_[b] : -lambda_[b];
    if (!(signed_multiplier > kStrictMultiplier)) return false;
  }
  return true;
}

void HqpSolver::appendToBasis(int h) noexcept {
  // Classical Gram-Schmidt, twice (enough for orthogonality to rounding: Giraud et al. 2005),
  // on contiguous columns.
  if (basis_ >= nv_) return;
  auto w = U_.col(basis_);
  w = hard_.row(h).transpose();
  const double norm = w.norm();
  if (!(norm > 0)) return;
  auto c = coeff_.head(basis_);
  c.setZero();
  if (basis_ > 0) {
    auto step = pass_.head(basis_);
    for (int pass = 0; pass < 2; ++pass) {
      step.noalias() = U_.leftCols(basis_).transpose() * w;
      w.noalias() -= U_.leftCols(basis_) * step;
      c += step;
    }
  }
  const double rest = w.norm();
  if (!(rest > kDependent * norm)) return;
  w /= rest;
  L_.row(basis_).head(basis_) = c.transpose();
  L_(basis_, basis_) = rest;
  basis_of_[static_cast<std::size_t>(basis_)] = h;
  ++basis_;
  // Z is kept by rotations only inside a level that steps through it (a posture's blocking
  // bounds); elsewhere (a solved level's rows, many at once) one QR at the next use is cheaper.
  if (z_valid_ && track_z_)
    removeFromNullSpace(basis_ - 1);
  else
    z_valid_ = false;
}

void HqpSolver::removeFromNullSpace(int column) noexcept {
  // The new direction u lies in span Z (it is orthogonal to the rest of the basis): Givens
  // rotations of Z's columns gather it into the last one, which is then dropped. O(nv·k).
  const int k = z_cols_;
  auto Z = Z_.leftCols(k);
  auto c = zc_.head(k);
  c.noalias() = Z.transpose() * U_.col(column);
  for (int i = 0; i + 1 < k; ++i) {
    const double a = c[i], b = c[i + 1], r = std::hypot(a, b);
    if (!(r > 0)) continue;
    const double cs = b / r, sn = a / r;
    for (int row = 0; row < nv_; ++row) {
      const double zi = Z(row, i), zj = Z(row, i + 1);
      Z(row, i) = cs * zi - sn * zj;
      Z(row, i + 1) = sn * zi + cs * zj;
    }
    c[i] = 0.0;
    c[i + 1] = r;
  }
  --z_cols_;
}

void HqpSolver::addWorking(int h) noexcept {
  work_[static_cast<std::size_t>(work_count_++)] = h;
  appendToBasis(h);
}

void HqpSolver::removeWorking(int h) noexcept {
  int i = 0;
  while (i < work_count_ && work_[static_cast<std::size_t>(i)] != h)
    ++i;
  if (i == work_count_) return;
  for (int j = i + 1; j < work_count_; ++j)
    work_[static_cast<std::size_t>(j - 1)] = work_[static_cast<std::size_t>(j)];
  --work_count_;
  // A dependent row left no direction: the basis stands. Otherwise the basis up to h's
  // direction stands (every row before h is spanned by it) and the rows after h are taken again.
  int b = 0;
  while (b < basis_ && basis_of_[static_cast<std::size_t>(b)] != h)
    ++b;
  if (b == basis_) return;
  // The rebuilt basis spans a subspace of the old one, of one dimension less or the same: the
  // null space gains the old direction the new basis misses, or nothing.
  const int before = basis_;
  old_.leftCols(before) = U_.leftCols(before);
  const bool z_was_valid = z_valid_;
  z_valid_ = false;
  basis_ = b;
  for (int j = i; j < work_count_; ++j)
    appendToBasis(work_[static_cast<std::size_t>(j)]);
  z_valid_ = z_was_valid && track_z_;
  if (!z_valid_ || basis_ == before) return;
  // The old column farthest from the new basis gives the direction (two passes of projection).
  int best = -1;
  double best_norm = 0.0;
  auto w = zc_.head(nv_);
  for (int j = 0; j < before; ++j) {
    w = old_.col(j);
    for (int pass = 0; pass < 2; ++pass) {
      auto step = pass_.head(basis_);
      step.noalias() = U_.leftCols(basis_).transpose() * w;
      w.noalias() -= U_.leftCols(basis_) * step;
    }
    const double n = w.norm();
    if (n > best_norm) best_norm = n, best = j;
  }
  if (best < 0 || !(best_norm > 0.5) || z_cols_ >= nv_) {
    z_valid_ = false;  // rebuilt from the basis at the next use
    return;
  }
  w = old_.col(best);
  for (int pass = 0; pass < 2; ++pass) {
    auto step = pass_.head(basis_);
    step.noalias() = U_.leftCols(basis_).transpose() * w;
    w.noalias() -= U_.leftCols(basis_) * step;
    auto zstep = pass_.head(z_cols_);  // and away from Z, against rounding
    zstep.noalias() = Z_.leftCols(z_cols_).transpose() * w;
    w.noalias() -= Z_.leftCols(z_cols_) * zstep;
  }
  Z_.col(z_cols_++) = w / w.norm();
}

void HqpSolver::multipliers() noexcept {
  // grad = Σ_b λ_b a_b with a_b = Σ_j L(b, j) u_j: Lᵀ λ = Uᵀ grad, an upper-triangular solve.
  auto c = coeff_.head(basis_);
  c.noalias() = U_.leftCols(basis_).transpose() * grad_;
  for (int b = basis_ - 1; b >= 0; --b) {
    double s = c[b];
    for (int k = b + 1; k < basis_; ++k)
      s -= L_(k, b) * lambda_[k];
    lambda_[b] = s / L_(b, b);
  }
}

void HqpSolver::dampedInverse(const Eigen::VectorXd& values, Eigen::Ref<Eigen::VectorXd> y,
                              double goal_damping, std::size_t index,
                              SolveReport& report) const noexcept {
  // y_k /= σ_k² + ε_k² over the Gram's eigenvalues σ², with the projection solver's variable
  // damping below its threshold and the level's step damping below goal_damping; structural
  // zeros (below the rank tolerance) give 0.
  const DampingSettings& d = settings_.damping;
  const double t = d.threshold, g = goal_damping;
  const auto n = y.size();
  const double largest = std::max(values[n - 1], 0.0);
  const double zero = d.rank_tolerance * d.rank_tolerance * std::max(largest, 1.0);
  double min_sigma = 0.0;
  int rank = 0;
  bool damped = false;
  for (Eigen::Index k = 0; k < n; ++k) {
    const double s2 = std::max(values[k], 0.0);
    if (s2 <= zero) {
      y[k] = 0.0;
      continue;
    }
    const double sigma = std::sqrt(s2);
    ++rank;
    if (min_sigma == 0.0 || sigma < min_sigma) min_sigma = sigma;
    double eps2 = 0.0;
    if (sigma < t) eps2 = d.damping * d.damping * (1.0 - s2 / (t * t));
    if (sigma < g) eps2 = std::max(eps2, g * g * (1.0 - s2 / (g * g)));
    damped = damped || eps2 > 0.0;
    y[k] /= s2 + eps2;
  }
  report.min_singular[index] = min_sigma;
  report.rank[index] = rank;
  report.damped[index] = report.damped[index] || damped;
}

void HqpSolver::leastSquaresStep(int m, const LevelStack::Level* level, int level_index,
                                 SolveReport& report) noexcept {
  if (nv_ - basis_ < m) {
    leastSquaresStepInBasis(m, nv_ - basis_, level, level_index, report);
    return;
  }
  // A = rows (I − U Uᵀ); p = A⁺ (target − rows x), through the m x m Gram A Aᵀ = U Σ² Uᵀ with
  // the projection solver's variable damping below the threshold and the level's step damping.
  auto A = A_.topRows(m);
  A = rows_.topRows(m);
  if (basis_ > 0) {
    auto T = T_.topLeftCorner(m, basis_);
    T.noalias() = rows_.topRows(m) * U_.leftCols(basis_);
    A.noalias() -= T * U_.leftCols(basis_).transpose();
  }
  auto res = residual_.head(m);
  res = target_.head(m);
  res.noalias() -= rows_.topRows(m) * x_;
  Eigen::MatrixXd& G = gram_[static_cast<std::size_t>(m)];
  G.noalias() = A * A.transpose();
  Eigensystem& eig = eigen_[static_cast<std::size_t>(m)];
  eig.compute(G);
  auto y = y_.head(m);
  y.noalias() = eig.vectors.transpose() * res;
  dampedInverse(eig.values, y, level->goal_damping, static_cast<std::size_t>(level_index), report);
  auto u = residual_.head(m);  // res is no longer needed
  u.noalias() = eig.vectors * y;
  p_.noalias() = A.transpose() * u;
}

void HqpSolver::leastSquaresStepInBasis(int m, int k, const LevelStack::Level* level,
                                        int level_index, SolveReport& report) noexcept {
  // The null space left by the working set has k < m dimensions (JVRC-1's posture: 34 rows in
  // about 15): p = Z (M Z)⁺ res with Z an orthonormal basis of it, from the k x k Gram
  // (M Z)ᵀ(M Z) = V Σ² Vᵀ, whose nonzero σ are those of the m x m route, damped the same way.
  const int r = basis_;
  if (k == 0) {  // the working set fixes q̇: no step
    p_.setZero();
    return;
  }
  auto res = residual_.head(m);
  res = target_.head(m);
  res.noalias() -= rows_.topRows(m) * x_;
  auto Z = Z_.leftCols(k);
  if (z_valid_ && z_cols_ == k) {
    // kept up to date as rows entered and left the working set
  } else if (r == 0) {
    Z.setIdentity();
  } else {
    orthonormalComplement(U_.leftCols(r), H_, tau_, householder_, Z_);
  }
  z_valid_ = true;
  z_cols_ = k;
  auto B = A_.topLeftCorner(m, k);
  B.noalias() = rows_.topRows(m) * Z;
  Eigen::MatrixXd& G = gram_[static_cast<std::size_t>(k)];
  G.noalias() = B.transpose() * B;
  Eigensystem& eig = eigen_[static_cast<std::size_t>(k)];
  eig.compute(G);
  auto z = zk_.head(k);
  z.noalias() = B.transpose() * res;
  auto y = y_.head(k);
  y.noalias() = eig.vectors.transpose() * z;
  // y = Vᵀ Bᵀ res is σ times the m-route's Uᵀ res, so the same 1/(σ² + ε²) gives σ f.
  dampedInverse(eig.values, y, level->goal_damping, static_cast<std::size_t>(level_index), report);
  z.noalias() = eig.vectors * y;
  p_.noalias() = Z * z;
}

void HqpSolver::fixLevel(const LevelStack::Level& level, int level_index) noexcept {
  const double tol = settings_.feasibility_tolerance;
  warm_rows_[static_cast<std::size_t>(level_index)] = level.rows;
  for (int k = 0; k < level.rows; ++k) {
    const auto ks = static_cast<std::size_t>(k);
    if (!(level.J.row(k).squaredNorm() > 0)) continue;  // a row of zeros constrains nothing
    const int h = hard_count_++;
    const auto hs = static_cast<std::size_t>(h);
    hard_level_[hs] = level_index;
    hard_row_[hs] = k;
    hard_.row(h) = level.J.row(k);
    hard_from_inequality_[hs] = level.inequality[ks];
    const double s = hard_.row(h).dot(x_);
    if (!level.inequality[ks] || (level_state_[ks] != kFree && std::abs(slack_[k]) > tol)) {
      // An equality, or an inequality the level could not satisfy: it keeps what it reached.
      hard_lo_[h] = hard_hi_[h] = s;
      hard_state_[hs] = kFixed;
    } else {
      hard_lo_[h] = level.lower[k];
      hard_hi_[h] = level.upper[k];
      hard_state_[hs] = level_state_[ks];
    }
    if (hard_state_[hs] != kFree) addWorking(h);
  }
}

const Eigen::MatrixXd& HqpSolver::nullSpaceProjector() const {
  P_.setIdentity();
  if (basis_ > 0) P_.noalias() -= U_.leftCols(basis_) * U_.leftCols(basis_).transpose();
  return P_;
}

}  // namespace clearance::control
