// The hierarchical QP with inequalities against a brute-force reference: on seeded random stacks
// of 2-4 levels mixing equalities and inequalities (feasible and infeasible levels), each level's
// optimum is found by enumerating every active set, and the solver's q̇ must be the same
// lexicographic optimum (its least-norm point) within 1e-8.

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <vector>

#include "clearance/control/hqp_solver.hpp"
#include "clearance/control/tasks.hpp"

namespace clearance {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Row {
  VectorXd a;
  bool inequality = false;
  double r = 0.0, lo = -kInf, hi = kInf;
};
using Level = std::vector<Row>;

double violation(const Row& row, double s) {
  if (!row.inequality) return s - row.r;
  if (s < row.lo) return s - row.lo;
  if (s > row.hi) return s - row.hi;
  return 0.0;
}

MatrixXd pinv(const MatrixXd& A) {
  if (A.rows() == 0 || A.cols() == 0) return MatrixXd::Zero(A.cols(), A.rows());
  Eigen::JacobiSVD<MatrixXd> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const VectorXd& s = svd.singularValues();
  const double tol = 1e-10 * std::max(1.0, s[0]);
  MatrixXd inv = MatrixXd::Zero(A.cols(), A.rows());
  for (Eigen::Index k = 0; k < s.size(); ++k)
    if (s[k] > tol) inv += svd.matrixV().col(k) * (1.0 / s[k]) * svd.matrixU().col(k).transpose();
  return inv;
}

MatrixXd nullBasis(const MatrixXd& K, int n) {
  if (K.rows() == 0) return MatrixXd::Identity(n, n);
  Eigen::JacobiSVD<MatrixXd> svd(K, Eigen::ComputeFullV);
  const VectorXd& s = svd.singularValues();
  int rank = 0;
  for (Eigen::Index k = 0; k < s.size(); ++k)
    rank += s[k] > 1e-10 * std::max(1.0, s[0]) ? 1 : 0;
  return svd.matrixV().rightCols(n - rank);
}

/// The hard constraints a solved level leaves: rows with bounds (lo = hi: an equality).
struct Hard {
  VectorXd a;
  double lo, hi;
};

/// The least-norm point minimising the level (or ‖x‖² when `level` is null) over the hard
/// constraints, by enumerating, for every inequality (hard or of the level), whether it sits at
/// its lower bound, its upper bound or neither, and keeping the best feasible candidate.
VectorXd bruteForceLevel(const std::vector<Hard>& hard, const Level* level, int n) {
  std::vector<int> choices;  // per hard inequality, then per level inequality: options
  std::vector<const Hard*> hard_ineq;
  std::vector<const Row*> level_ineq;
  for (const Hard& h : hard)
    if (h.lo != h.hi) hard_ineq.push_back(&h);
  if (level)
    for (const Row& row : *level)
      if (row.inequality) level_ineq.push_back(&row);
  const int total = static_cast<int>(hard_ineq.size() + level_ineq.size());
  long combos = 1;
  for (int i = 0; i < total; ++i)
    combos *= 3;
  double best = kInf, best_norm = kInf;
  VectorXd best_x = VectorXd::Zero(n);
  for (long c = 0; c < combos; ++c) {
    std::vector<int> pick(static_cast<std::size_t>(total));
    long code = c;
    bool valid = true;
    for (int i = 0; i < total; ++i) {
      pick[static_cast<std::size_t>(i)] = static_cast<int>(code % 3);
      code /= 3;
      const int p = pick[static_cast<std::size_t>(i)];
      const double lo = i < static_cast<int>(hard_ineq.size())
                            ? hard_ineq[static_cast<std::size_t>(i)]->lo
                            : level_ineq[i - hard_ineq.size()]->lo;
      const double hi = i < static_cast<int>(hard_ineq.size())
                            ? hard_ineq[static_cast<std::size_t>(i)]->hi
                            : level_ineq[i - hard_ineq.size()]->hi;
      if ((p == 1 && !std::isfinite(lo)) || (p == 2 && !std::isfinite(hi))) valid = false;
    }
    if (!valid) continue;
    std::vector<VectorXd> krows, mrows;
    std::vector<double> kval, mval;
    for (const Hard& h : hard)
      if (h.lo == h.hi) krows.push_back(h.a), kval.push_back(h.lo);
    for (std::size_t i = 0; i < hard_ineq.size(); ++i) {
      if (pick[i] == 0) continue;
      krows.push_back(hard_ineq[i]->a);
      kval.push_back(pick[i] == 1 ? hard_ineq[i]->lo : hard_ineq[i]->hi);
    }
    if (level) {
      for (const Row& row : *level)
        if (!row.inequality) mrows.push_back(row.a), mval.push_back(row.r);
      for (std::size_t i = 0; i < level_ineq.size(); ++i) {
        const int p = pick[hard_ineq.size() + i];
        if (p == 0) continue;
        mrows.push_back(level_ineq[i]->a);
        mval.push_back(p == 1 ? level_ineq[i]->lo : level_ineq[i]->hi);
      }
    }
    MatrixXd K(static_cast<Eigen::Index>(krows.size()), n);
    VectorXd k(static_cast<Eigen::Index>(krows.size()));
    for (std::size_t i = 0; i < krows.size(); ++i)
      K.row(i) = krows[i], k[i] = kval[i];
    MatrixXd M(level ? static_cast<Eigen::Index>(mrows.size()) : n, n);
    VectorXd g(M.rows());
    if (level) {
      for (std::size_t i = 0; i < mrows.size(); ++i)
        M.row(i) = mrows[i], g[i] = mval[i];
    } else {
      M.setIdentity();
      g.setZero();
    }
    const VectorXd x0 = pinv(K) * k;
    if (K.rows() > 0 && (K * x0 - k).norm() > 1e-9) continue;  // inconsistent
    const MatrixXd Z = nullBasis(K, n);
    const VectorXd x = x0 + Z * (pinv(M * Z) * (g - M * x0));
    bool feasible = true;
    for (const Hard& h : hard) {
      const double s = h.a.dot(x);
      if (s < h.lo - 1e-9 || s > h.hi + 1e-9) feasible = false;
    }
    if (!feasible) continue;
    double cost = 0.0;
    if (level)
      for (const Row& row : *level)
        cost += std::pow(violation(row, row.a.dot(x)), 2);
    else
      cost = x.squaredNorm();
    // Ties (equal cost within rounding) go to the least-norm candidate: the optimum of a level
    // is a set, and the lexicographic answer is its least-norm point.
    if (cost < best - 1e-11 || (cost < best + 1e-11 && x.norm() < best_norm)) {
      best = std::min(best, cost);
      best_norm = x.norm();
      best_x = x;
    }
  }
  return best_x;
}

/// The lexicographic least-norm optimum, level by level.
VectorXd bruteForce(const std::vector<Level>& levels, int n, std::vector<bool>& feasible) {
  std::vector<Hard> hard;
  feasible.clear();
  VectorXd x = VectorXd::Zero(n);
  for (const Level& level : levels) {
    x = bruteForceLevel(hard, &level, n);
    bool ok = true;
    for (const Row& row : level) {
      const double s = row.a.dot(x), v = violation(row, s);
      ok = ok && std::abs(v) < 1e-9;
      if (!row.inequality || std::abs(v) > 1e-9)
        hard.push_back({row.a, s, s});
      else
        hard.push_back({row.a, row.lo, row.hi});
    }
    feasible.push_back(ok);
  }
  return bruteForceLevel(hard, nullptr, n);
}

std::vector<Level> randomStack(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> levels_of(2, 4), rows_of(1, 3), kind_of(0, 4);
  std::vector<Level> stack(static_cast<std::size_t>(levels_of(rng)));
  int inequalities = 0;
  for (Level& level : stack) {
    const int rows = rows_of(rng);
    for (int k = 0; k < rows; ++k) {
      Row row;
      row.a = VectorXd::NullaryExpr(n, [&]() { return u(rng); });
      const int kind = kind_of(rng);
      if (kind >= 2 && inequalities < 6) {  // at most 6 inequalities: 3^6 active sets a level
        ++inequalities;
        row.inequality = true;
        const double a = 2.0 * u(rng), b = a + 0.1 + std::abs(u(rng));
        if (kind == 2) row.lo = a;
        if (kind == 3) row.hi = a;
        if (kind == 4) row.lo = a, row.hi = b;
      } else {
        row.r = 2.0 * u(rng);
      }
      level.push_back(row);
    }
  }
  return stack;
}

TEST(HqpSolver, MatchesTheBruteForceLexicographicOptimum) {
  constexpr int kProblems = 1000;
  std::mt19937 rng(20261217);
  std::uniform_int_distribution<int> n_of(3, 6);
  int above_1e10 = 0, infeasible_levels = 0, feasible_levels = 0, active_total = 0,
      max_iterations = 0;
  double worst = 0.0;
  for (int p = 0; p < kProblems; ++p) {
    const int n = n_of(rng);
    const std::vector<Level> stack = randomStack(rng, n);
    std::vector<bool> feasible;
    const VectorXd expected = bruteForce(stack, n, feasible);
    for (bool f : feasible)
      (f ? feasible_levels : infeasible_levels) += 1;

    control::HqpSettings settings;
    settings.damping.threshold = 0.0;  // exact: the reference has no damping
    control::HqpSolver solver(4, 3, n, settings);
    control::LevelStack levels(4, 3, n);
    levels.count = static_cast<int>(stack.size());
    for (std::size_t i = 0; i < stack.size(); ++i) {
      auto& L = levels.levels[i];
      L.rows = static_cast<int>(stack[i].size());
      for (int k = 0; k < L.rows; ++k) {
        const Row& row = stack[i][static_cast<std::size_t>(k)];
        L.J.row(k) = row.a.transpose();
        L.r[k] = row.r;
        L.lower[k] = row.lo;
        L.upper[k] = row.hi;
        L.inequality[static_cast<std::size_t>(k)] = row.inequality ? 1 : 0;
      }
    }
    control::SolveReport report(4);
    VectorXd qdot(n);
    solver.solve(levels, qdot, report);
    EXPECT_FALSE(report.cap_reached) << "problem " << p;
    const double error = (qdot - expected).lpNorm<Eigen::Infinity>();
    worst = std::max(worst, error);
    above_1e10 += error > 1e-10 ? 1 : 0;
    EXPECT_LT(error, 1e-8) << "problem " << p << ": " << qdot.transpose() << " vs "
                           << expected.transpose();
    active_total += report.active;
    max_iterations = std::max(max_iterations, report.iterations);
    // Warm start: the same problem again from the last active sets gives the same answer.
    VectorXd again(n);
    solver.solve(levels, again, report);
    EXPECT_LT((again - qdot).lpNorm<Eigen::Infinity>(), 1e-8) << "problem " << p;
  }
  std::cout << "[hqp] " << kProblems << " problems, " << feasible_levels << " feasible and "
            << infeasible_levels << " infeasible levels, " << active_total
            << " active inequalities; worst |q̇ − reference|∞ " << worst << " (" << above_1e10
            << " above 1e-10), most iterations " << max_iterations << "\n";
  EXPECT_GT(infeasible_levels, 100);
  EXPECT_GT(feasible_levels, 100);
  EXPECT_GT(active_total, 100);
}

TEST(HqpSolver, AnEqualityStackGivesTheProjectionSolversAnswer) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int nv = 12;
  control::LevelStack stack(3, 6, nv);
  stack.count = 3;
  const int rows[3] = {3, 4, 6};
  for (int i = 0; i < 3; ++i) {
    auto& L = stack.levels[static_cast<std::size_t>(i)];
    L.rows = rows[i];
    L.J.topRows(rows[i]) = MatrixXd::NullaryExpr(rows[i], nv, [&]() { return u(rng); });
    L.r.head(rows[i]) = VectorXd::NullaryExpr(rows[i], [&]() { return u(rng); });
  }
  control::HqpSolver hqp(3, 6, nv);
  control::ProjectionSolver projection(6, nv, {});
  control::SolveReport a(3), b(3);
  VectorXd x(nv), y(nv);
  hqp.solve(stack, x, a);
  projection.solve(stack, y, b);
  EXPECT_LT((x - y).lpNorm<Eigen::Infinity>(), 1e-9) << x.transpose() << "\n" << y.transpose();
}

TEST(HqpSolver, AnInequalityAtTheTopBoundsTheLevelsBelow) {
  // q̇ ≤ 0.5 on joint 0 at level 0; level 1 asks q̇_0 = 2 and q̇_1 = 1: the bound holds, the
  // rest of level 1 is met, and nothing is asked of joint 2 (least norm).
  control::LevelStack stack(2, 2, 3);
  stack.count = 2;
  auto& top = stack.levels[0];
  top.rows = 1;
  top.J.row(0) << 1, 0, 0;
  top.inequality[0] = 1;
  top.lower[0] = -kInf;
  top.upper[0] = 0.5;
  auto& goal = stack.levels[1];
  goal.rows = 2;
  goal.J.row(0) << 1, 0, 0;
  goal.J.row(1) << 0, 1, 0;
  goal.r.head(2) << 2.0, 1.0;
  control::HqpSolver solver(2, 2, 3);
  control::SolveReport report(2);
  VectorXd x(3);
  solver.solve(stack, x, report);
  EXPECT_NEAR(x[0], 0.5, 1e-12);
  EXPECT_NEAR(x[1], 1.0, 1e-12);
  EXPECT_NEAR(x[2], 0.0, 1e-12);
  EXPECT_EQ(report.active, 1);
}

// A velocity damper appears at δ = δ_i with its bound −ξ already slack for a pair approaching
// slower than ξ: the cycle it activates, q̇ is what it was without it (no jump); it then binds
// as the pair closes, and stops the approach before δ_s.
TEST(VelocityDampers, ActivateSlackAndBindAsThePairCloses) {
  const int nv = 4;
  const VectorXd gradient = (VectorXd(nv) << 0.6, -0.3, 0.2, 0.1).finished();  // ∇δ (m/rad)
  control::VelocityDamperTask::Settings ds;
  ds.rows = 2;
  ds.damping = 0.2;
  ds.security = 0.005;
  ds.influence = 0.05;
  control::VelocityDamperTask dampers("dampers", nv, 1, ds);
  control::DistanceSample sample;
  sample.pair = 0;
  sample.activation = 0.01;  // the pair's own α: the influence distance is the larger
  sample.exact = true;
  sample.gradient = gradient.data();
  // A goal that drives the pair closed at 0.1 m/s (< ξ): ∇δ·q̇ = −0.1.
  control::LevelStack with(2, 4, nv), without(1, 4, nv);
  with.count = 2;  // the dampers, then the goal
  without.count = 1;
  for (control::LevelStack* stack : {&with, &without}) {
    auto& goal = stack->levels[static_cast<std::size_t>(stack->count - 1)];
    goal.rows = 1;
    goal.J.row(0) = gradient.transpose();
    goal.r[0] = -0.1;
  }
  control::HqpSolver solver(2, 4, nv), reference(1, 4, nv);
  control::SolveReport report(2), reference_report(1);
  VectorXd q_dot(nv), free_q_dot(nv);
  const auto solveAt = [&](double distance) {
    sample.distance = distance;
    control::TaskContext context;
    context.samples = &sample;
    context.sample_count = 1;
    dampers.update(context);
    auto& top = with.levels[0];
    top.rows = dampers.rows();
    top.J.topRows(top.rows) = dampers.jacobian();
    top.lower.head(top.rows) = dampers.lower();
    top.upper.head(top.rows) = dampers.upper();
    for (int k = 0; k < top.rows; ++k)
      top.inequality[static_cast<std::size_t>(k)] = 1;
    solver.solve(with, q_dot, report);
    reference.solve(without, free_q_dot, reference_report);
  };
  solveAt(0.0501);  // outside: no row
  EXPECT_EQ(dampers.activePairs(), 0);
  const VectorXd before = q_dot;
  solveAt(0.0499);  // just inside δ_i: the bound is −ξ·(δ − δ_s)/(δ_i − δ_s) ≈ −0.1998
  EXPECT_EQ(dampers.activePairs(), 1);
  EXPECT_NEAR(dampers.lower()[0], -0.2 * (0.0499 - 0.005) / 0.045, 1e-12);
  EXPECT_EQ(report.active, 0);
  EXPECT_LT((q_dot - before).lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_LT((q_dot - free_q_dot).lpNorm<Eigen::Infinity>(), 1e-12);
  // Closer, the bound binds: the approach is limited to ξ (δ − δ_s)/(δ_i − δ_s) < 0.1 m/s.
  solveAt(0.02);
  EXPECT_EQ(report.active, 1);
  EXPECT_NEAR(gradient.dot(q_dot), -0.2 * 0.015 / 0.045, 1e-10);
  // Below δ_s the bound asks the pair to separate.
  solveAt(0.004);
  EXPECT_GT(gradient.dot(q_dot), 0.0);
}

}  // namespace
}  // namespace clearance
