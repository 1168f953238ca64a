// The projection solver (eq. 4-5) against an independent dense-SVD reference on seeded random
// stacks over JVRC-1's velocity space (fixed and floating base): strict priorities, the optimum
// of each level over the higher levels' null space, damping near singularities and its
// continuity.

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "clearance/control/solver.hpp"
#include "clearance/model/urdf_loader.hpp"
#include "robots.hpp"

namespace clearance {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

/// JVRC-1's model (no geometry), or nullopt when ../shared is absent.
std::optional<model::Model> loadJvrc(bool floating_base) {
  const auto robot = testing::sharedRobot("jvrc1");
  if (!robot) return std::nullopt;
  model::LoadOptions options;
  options.package_paths.add(robot->package_name, robot->package_dir);
  options.floating_base = floating_base;
  options.load_geometry = false;
  return model::loadUrdf(robot->urdf, options).model;
}

MatrixXd randomMatrix(std::mt19937& rng, int rows, int cols) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return MatrixXd::NullaryExpr(rows, cols, [&]() { return u(rng); });
}

VectorXd randomVector(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return VectorXd::NullaryExpr(n, [&]() { return u(rng); });
}

/// An orthonormal basis of the null space of A (nv columns), by a full SVD.
MatrixXd nullSpaceBasis(const MatrixXd& A, int nv) {
  if (A.rows() == 0) return MatrixXd::Identity(nv, nv);
  Eigen::JacobiSVD<MatrixXd> svd(A, Eigen::ComputeFullV);
  const VectorXd& s = svd.singularValues();
  const double tol = 1e-10 * std::max(1.0, s.size() > 0 ? s[0] : 0.0);
  int rank = 0;
  for (Eigen::Index k = 0; k < s.size(); ++k)
    rank += s[k] > tol ? 1 : 0;
  return svd.matrixV().rightCols(nv - rank);
}

/// Smallest singular value above the rank tolerance (0 when there is none) and the rank.
std::pair<double, int> smallestNonzeroSingular(const MatrixXd& A) {
  if (A.rows() == 0 || A.cols() == 0) return {0.0, 0};
  Eigen::JacobiSVD<MatrixXd> svd(A);
  const VectorXd& s = svd.singularValues();
  const double tol = 1e-10 * std::max(1.0, s[0]);
  double smallest = 0.0;
  int rank = 0;
  for (Eigen::Index k = 0; k < s.size(); ++k)
    if (s[k] > tol) {
      smallest = s[k];
      ++rank;
    }
  return {smallest, rank};
}

/// The dense reference: level by level, the minimum-norm least-squares optimum of level i over
/// the null space Z of the stacked higher levels, q̇_i = q̇_{i-1} + Z y,
/// y = argmin ‖J_i Z y − (r_i − J_i q̇_{i-1})‖ of least norm (complete orthogonal decomposition).
std::vector<VectorXd> referenceSolve(const std::vector<MatrixXd>& J, const std::vector<VectorXd>& r,
                                     int nv) {
  std::vector<VectorXd> after;
  VectorXd qdot = VectorXd::Zero(nv);
  MatrixXd stacked(0, nv);
  for (std::size_t i = 0; i < J.size(); ++i) {
    const MatrixXd Z = nullSpaceBasis(stacked, nv);
    if (Z.cols() > 0) {
      const MatrixXd JZ = J[i] * Z;
      Eigen::CompleteOrthogonalDecomposition<MatrixXd> cod(JZ);
      cod.setThreshold(1e-10 * std::max(1.0, JZ.norm()) / std::max(1.0, double(JZ.cols())));
      cod.compute(JZ);
      const VectorXd y = cod.solve(r[i] - J[i] * qdot);
      qdot += Z * y;
    }
    after.push_back(qdot);
    MatrixXd next(stacked.rows() + J[i].rows(), nv);
    next << stacked, J[i];
    stacked = next;
  }
  return after;
}

/// Splits `total` rows into `levels` positive parts of at most `max_rows` each.
std::vector<int> splitRows(std::mt19937& rng, int total, int levels, int max_rows) {
  std::vector<int> rows(static_cast<std::size_t>(levels), 1);
  int left = total - levels;
  std::uniform_int_distribution<int> pick(0, levels - 1);
  while (left > 0) {
    int& r = rows[static_cast<std::size_t>(pick(rng))];
    if (r < max_rows) {
      ++r;
      --left;
    }
  }
  return rows;
}

struct RandomStack {
  std::vector<MatrixXd> J;
  std::vector<VectorXd> r;
  std::vector<double> sigma;  ///< reference σ_min of J_i Z_{i-1} (0: no nonzero one)
  std::vector<int> rank;
};

/// Random levels whose projected Jacobians J_i Z_{i-1} have every nonzero singular value above
/// 1e-2 (so that the solver, damping below 1e-3, solves exactly): a level is drawn again when not.
RandomStack makeStack(std::mt19937& rng, const std::vector<int>& rows, int nv) {
  RandomStack s;
  MatrixXd stacked(0, nv);
  for (int m : rows) {
    const MatrixXd Z = nullSpaceBasis(stacked, nv);
    MatrixXd Ji;
    std::pair<double, int> sv{0.0, 0};
    for (int attempt = 0;; ++attempt) {
      Ji = randomMatrix(rng, m, nv);
      // Vary the scale of the rows a little, as real tasks do.
      for (int k = 0; k < m; ++k)
        Ji.row(k) *= std::pow(10.0, std::uniform_real_distribution<double>(-0.5, 0.5)(rng));
      sv = smallestNonzeroSingular(Ji * Z);
      if (Z.cols() == 0 || sv.first >= 1e-2) break;
      if (attempt > 1000) {
        ADD_FAILURE() << "could not draw a well-conditioned level";
        break;
      }
    }
    s.J.push_back(Ji);
    s.r.push_back(randomVector(rng, m) * 2.0);
    s.sigma.push_back(Z.cols() == 0 ? 0.0 : sv.first);
    s.rank.push_back(Z.cols() == 0 ? 0 : sv.second);
    MatrixXd next(stacked.rows() + m, nv);
    next << stacked, Ji;
    stacked = next;
  }
  return s;
}

void fill(control::LevelStack& stack, const RandomStack& s, int count) {
  stack.count = count;
  for (int i = 0; i < count; ++i) {
    auto& L = stack.levels[static_cast<std::size_t>(i)];
    const auto& J = s.J[static_cast<std::size_t>(i)];
    L.rows = static_cast<int>(J.rows());
    L.J.topRows(L.rows) = J;
    L.r.head(L.rows) = s.r[static_cast<std::size_t>(i)];
  }
}

struct Worst {
  double higher_change = 0.0;  // (a)
  double qdot_error = 0.0;     // (b) q̇ after each level
  double task_error = 0.0;     // (b) final J_i q̇ of each level
  double sigma_error = 0.0;    // reported σ_min, relative
  double ghost_sigma = 0.0;    // largest σ_min the solver reported on a level with none above 1e-2
  int levels = 0, deficient = 0, damped = 0;
};

struct StackCase {
  bool floating;
  bool over;  ///< total rows above nv: some levels are rank deficient in the null space above
  /// 0: the default DampingSettings; else this rank tolerance (the diagnostic instances).
  double rank_tolerance = 0.0;
};

class PriorityTest : public ::testing::TestWithParam<StackCase> {};

TEST_P(PriorityTest, RandomStacksMatchTheDenseReference) {
  const StackCase tc = GetParam();
  const auto m = loadJvrc(tc.floating);
  if (!m) GTEST_SKIP() << "jvrc1 not found: set CLEARANCE_SHARED to the shared/ folder";
  const int nv = m->nv;
  const int max_levels = 5, max_rows = nv;
  std::mt19937 rng((tc.floating ? 2024u : 1337u) + (tc.over ? 1u : 0u));
  control::DampingSettings damping;
  if (tc.rank_tolerance > 0) damping.rank_tolerance = tc.rank_tolerance;
  control::ProjectionSolver solver(max_rows, nv, damping);
  control::LevelStack stack(max_levels, max_rows, nv);
  control::SolveReport report(max_levels);
  Worst worst;
  VectorXd qdot(nv), previous(nv);
  const int stacks = 30;

  for (int trial = 0; trial < stacks; ++trial) {
    const int levels = std::uniform_int_distribution<int>(2, max_levels)(rng);
    const int total = tc.over ? std::uniform_int_distribution<int>(
                                    nv + 1, std::min(levels * max_rows, 2 * nv))(rng)
                              : std::uniform_int_distribution<int>(levels, nv - 1)(rng);
    const auto rows = splitRows(rng, total, levels, max_rows);
    const RandomStack s = makeStack(rng, rows, nv);
    const auto ref = referenceSolve(s.J, s.r, nv);

    for (int count = 1; count <= levels; ++count) {
      fill(stack, s, count);
      solver.solve(stack, qdot, report);
      ASSERT_TRUE(qdot.allFinite());
      const int i = count - 1;
      const auto ui = static_cast<std::size_t>(i);
      ++worst.levels;
      if (s.rank[ui] < rows[ui]) ++worst.deficient;
      if (report.damped[ui]) ++worst.damped;
      // (b) q̇ after `count` levels is the reference optimum over the higher null spaces.
      const double err = (qdot - ref[ui]).lpNorm<Eigen::Infinity>();
      worst.qdot_error = std::max(worst.qdot_error, err);
      EXPECT_LE(err, 1e-9) << "trial " << trial << " level " << i;
      // Every nonzero singular value of J_i P_{i-1} is above 1e-2: nothing may be damped, and
      // the rank and σ_min are the reference's.
      EXPECT_FALSE(report.damped[ui]) << "trial " << trial << " level " << i << " (" << rows[ui]
                                      << " rows, rank " << s.rank[ui] << " in the null space "
                                      << "above): σ_min " << report.min_singular[ui];
      EXPECT_EQ(report.rank[ui], s.rank[ui]) << "trial " << trial << " level " << i;
      const double sref = s.sigma[ui];
      if (sref > 0) {
        const double e = std::abs(report.min_singular[ui] - sref) / sref;
        worst.sigma_error = std::max(worst.sigma_error, e);
        EXPECT_LE(e, 1e-6) << "trial " << trial << " level " << i;
      }
      if (report.min_singular[ui] < 1e-2)
        worst.ghost_sigma = std::max(worst.ghost_sigma, report.min_singular[ui]);
      // (a) Adding level i changes no higher level's task velocity.
      for (int h = 0; h < i; ++h) {
        const auto& J = s.J[static_cast<std::size_t>(h)];
        const double change = (J * (qdot - previous)).lpNorm<Eigen::Infinity>();
        worst.higher_change = std::max(worst.higher_change, change);
        EXPECT_LE(change, 1e-9) << "trial " << trial << ": level " << i << " changed level " << h;
      }
      previous = qdot;
    }
    // (b) The final task velocity of every level.
    for (int i = 0; i < levels; ++i) {
      const auto& J = s.J[static_cast<std::size_t>(i)];
      const double e = (J * qdot - J * ref.back()).lpNorm<Eigen::Infinity>();
      worst.task_error = std::max(worst.task_error, e);
      EXPECT_LE(e, 1e-9) << "trial " << trial << " level " << i;
    }
    // The null-space projector of the whole stack is the reference's.
    MatrixXd all(total, nv);
    int row = 0;
    for (const auto& J : s.J) {
      all.middleRows(row, J.rows()) = J;
      row += static_cast<int>(J.rows());
    }
    const MatrixXd Z = nullSpaceBasis(all, nv);
    EXPECT_LE((solver.nullSpaceProjector() - Z * Z.transpose()).lpNorm<Eigen::Infinity>(), 1e-9)
        << "trial " << trial;
  }
  std::cout << (tc.floating ? "floating" : "fixed") << " base (nv " << nv << "), " << stacks
            << " stacks with total rows " << (tc.over ? "above" : "below") << " nv, rank tolerance "
            << damping.rank_tolerance << ", " << worst.levels << " levels (" << worst.deficient
            << " rank deficient in the null space above, " << worst.damped
            << " reported damped): worst |ΔJ_h q̇| on adding a lower level " << worst.higher_change
            << ", worst |q̇ − q̇_ref| " << worst.qdot_error << ", worst |J_i q̇ − J_i q̇_ref| "
            << worst.task_error << ", worst relative σ_min error " << worst.sigma_error
            << ", largest σ_min reported below 1e-2 " << worst.ghost_sigma << "\n";
}

INSTANTIATE_TEST_SUITE_P(
    Jvrc1, PriorityTest,
    ::testing::Values(StackCase{false, false}, StackCase{false, true}, StackCase{true, false},
                      StackCase{true, true},
                      // Diagnostic: the same over-constrained stacks with a rank tolerance above
                      // the Gram matrix's resolution (σ² to ~1e-16 λ_max, so σ to ~1e-8 σ_max).
                      StackCase{false, true, 1e-7}, StackCase{true, true, 1e-7}),
    [](const ::testing::TestParamInfo<StackCase>& p) {
      return std::string(p.param.floating ? "Floating" : "Fixed") +
             (p.param.over ? "RowsAboveNv" : "RowsBelowNv") +
             (p.param.rank_tolerance > 0 ? "RankTolerance1e7" : "");
    });

/// A stack on JVRC-1 (floating base): level 0 three rows, level 1 rows of which one is nearly a
/// combination of level 0's (its projection has σ = `tiny`), level 2 a few free rows.
class DampingTest : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = loadJvrc(true);
    if (!model_) GTEST_SKIP() << "jvrc1 not found: set CLEARANCE_SHARED to the shared/ folder";
    nv_ = model_->nv;
  }
  std::optional<model::Model> model_;
  int nv_ = 0;
};

TEST_F(DampingTest, NearSingularLevelIsDampedFiniteAndKeepsHigherLevels) {
  std::mt19937 rng(77);
  control::ProjectionSolver solver(8, nv_, control::DampingSettings{});
  control::LevelStack stack(3, 8, nv_);
  control::SolveReport report(3);
  VectorXd qdot(nv_);
  const MatrixXd J0 = randomMatrix(rng, 3, nv_);
  const VectorXd r0 = randomVector(rng, 3);
  const MatrixXd Z0 = nullSpaceBasis(J0, nv_);
  // The Gram matrix resolves σ down to ~1e-8 σ_max (σ² to ~1e-16 λ_max): 1e-6 is a true, if
  // tiny, singular value, to be damped, not dropped as a structural zero.
  for (double tiny : {5e-4, 1e-4, 1e-5, 1e-6}) {
    MatrixXd J1 = randomMatrix(rng, 2, nv_);
    // Row 1 of level 1: a combination of level 0's rows plus `tiny` along a unit null direction.
    const VectorXd dir = Z0 * randomVector(rng, static_cast<int>(Z0.cols())).normalized();
    J1.row(1) = (J0.transpose() * randomVector(rng, 3) + tiny * dir).transpose();
    const VectorXd r1 = randomVector(rng, 2);
    const MatrixXd J2 = randomMatrix(rng, 4, nv_);
    const VectorXd r2 = randomVector(rng, 4);
    stack.count = 3;
    stack.levels[0].rows = 3;
    stack.levels[0].J.topRows(3) = J0;
    stack.levels[0].r.head(3) = r0;
    stack.levels[1].rows = 2;
    stack.levels[1].J.topRows(2) = J1;
    stack.levels[1].r.head(2) = r1;
    stack.levels[2].rows = 4;
    stack.levels[2].J.topRows(4) = J2;
    stack.levels[2].r.head(4) = r2;
    solver.solve(stack, qdot, report);
    EXPECT_TRUE(qdot.allFinite()) << "tiny " << tiny;
    EXPECT_FALSE(report.damped[0]);
    EXPECT_TRUE(report.damped[1]) << "tiny " << tiny << ": σ_min " << report.min_singular[1];
    EXPECT_LT(report.min_singular[1], 1e-3);
    // The Gram matrix squares σ: below ~1e-6 its eigenvalues no longer resolve σ accurately.
    const double sref = smallestNonzeroSingular(J1 * Z0).first;
    EXPECT_LT(sref, 1e-3);
    if (tiny >= 1e-4) {
      EXPECT_NEAR(report.min_singular[1], sref, 1e-3 * sref) << "tiny " << tiny;
    }
    if (tiny >= 1e-6) {
      EXPECT_EQ(report.rank[1], 2) << "tiny " << tiny;
    }
    // The damped gain is at most 1/threshold: |q̇| stays bounded by the references.
    EXPECT_LT(qdot.norm(), 1e4) << "tiny " << tiny;
    // The damped level still leaves level 0 exact (to rounding relative to |q̇|).
    EXPECT_LE((J0 * qdot - r0).lpNorm<Eigen::Infinity>(),
              1e-9 * std::max(1.0, qdot.lpNorm<Eigen::Infinity>()))
        << "tiny " << tiny;
    std::cout << "damping: σ " << tiny << " -> reported σ_min " << report.min_singular[1]
              << ", |q̇| " << qdot.norm() << ", |J0 q̇ − r0| " << (J0 * qdot - r0).norm() << "\n";
  }
}

TEST_F(DampingTest, ExactRedundancyIsAStructuralZeroNotDamping) {
  std::mt19937 rng(78);
  control::ProjectionSolver solver(8, nv_, control::DampingSettings{});
  control::LevelStack stack(2, 8, nv_);
  control::SolveReport report(2);
  VectorXd qdot(nv_);
  const MatrixXd J0 = randomMatrix(rng, 3, nv_);
  MatrixXd J1 = randomMatrix(rng, 2, nv_);
  J1.row(0) = J0.row(1);  // the same row twice: its projection is exactly zero
  stack.count = 2;
  stack.levels[0].rows = 3;
  stack.levels[0].J.topRows(3) = J0;
  stack.levels[0].r.head(3) = randomVector(rng, 3);
  stack.levels[1].rows = 2;
  stack.levels[1].J.topRows(2) = J1;
  stack.levels[1].r.head(2) = randomVector(rng, 2);
  solver.solve(stack, qdot, report);
  EXPECT_FALSE(report.damped[1]) << "σ_min " << report.min_singular[1];
  EXPECT_EQ(report.rank[1], 1);
  const std::vector<MatrixXd> J = {J0, J1};
  const std::vector<VectorXd> r = {stack.levels[0].r.head(3), stack.levels[1].r.head(2)};
  EXPECT_LE((qdot - referenceSolve(J, r, nv_).back()).lpNorm<Eigen::Infinity>(), 1e-9);
}

/// Level 0: two rows and a third row s·j (j unit, orthogonal to the other two, so that its
/// singular value is s); level 1: three free rows. q̇(s) over s from 2e-3 down to 1e-6.
struct ScaledRowSweep {
  int nv;
  MatrixXd J0, J1;
  VectorXd r0, r1;
  ScaledRowSweep(int nv_, unsigned seed) : nv(nv_) {
    std::mt19937 rng(seed);
    J0 = randomMatrix(rng, 3, nv);
    const MatrixXd Z = nullSpaceBasis(J0.topRows(2), nv);
    J0.row(2) = (Z * randomVector(rng, static_cast<int>(Z.cols()))).normalized().transpose();
    J1 = randomMatrix(rng, 3, nv);
    r0 = randomVector(rng, 3);
    r1 = randomVector(rng, 3);
  }
  VectorXd solve(control::ProjectionSolver& solver, double s, control::SolveReport& report) const {
    control::LevelStack stack(2, 3, nv);
    stack.count = 2;
    stack.levels[0].rows = 3;
    stack.levels[0].J.topRows(3) = J0;
    stack.levels[0].J.row(2) *= s;
    stack.levels[0].r.head(3) = r0;
    stack.levels[1].rows = 3;
    stack.levels[1].J.topRows(3) = J1;
    stack.levels[1].r.head(3) = r1;
    VectorXd qdot(nv);
    solver.solve(stack, qdot, report);
    return qdot;
  }
};

TEST_F(DampingTest, DampedSolutionIsContinuousAtTheThreshold) {
  const control::DampingSettings damping;
  control::ProjectionSolver solver(3, nv_, damping);
  control::SolveReport report(2);
  const ScaledRowSweep sweep(nv_, 91);
  const double t = damping.threshold;
  // One-sided limits at σ = t.
  const VectorXd above = sweep.solve(solver, t * (1 + 1e-9), report);
  EXPECT_FALSE(report.damped[0]);
  const VectorXd below = sweep.solve(solver, t * (1 - 1e-9), report);
  EXPECT_TRUE(report.damped[0]);
  const double peak = above.lpNorm<Eigen::Infinity>();
  const double gap = (above - below).lpNorm<Eigen::Infinity>();
  std::cout << "continuity at σ = t: |q̇(t+) − q̇(t−)| " << gap << " (|q̇| " << peak << ")\n";
  EXPECT_LE(gap, 1e-4 * peak);
  // A very fine grid across t: steps shrink with the grid, no jump.
  double worst = 0.0;
  VectorXd prev = sweep.solve(solver, t * (1 + 1e-3), report);
  for (int k = 1; k <= 10000; ++k) {
    const double s = t * (1 + 1e-3 - 2e-3 * k / 10000.0);
    const VectorXd q = sweep.solve(solver, s, report);
    ASSERT_TRUE(q.allFinite());
    worst = std::max(worst, (q - prev).lpNorm<Eigen::Infinity>());
    prev = q;
  }
  std::cout << "grid t(1 ± 1e-3), 10001 points: worst step " << worst << " (" << worst / peak
            << " of |q̇|)\n";
  EXPECT_LE(worst, 1e-2 * peak);
}

/// The sweep of the brief: s from 2e-3 down to 1e-6 on a fine log grid (ratio 1.00038 between
/// neighbours), with the default DampingSettings and, as the control that the bounds are
/// reasonable, with controlDamping() below.
class ContinuitySweep : public DampingTest,
                        public ::testing::WithParamInterface<control::DampingSettings> {};

TEST_P(ContinuitySweep, NoJumpOnAFineLogGrid) {
  const control::DampingSettings damping = GetParam();
  control::ProjectionSolver solver(3, nv_, damping);
  control::SolveReport report(2);
  const ScaledRowSweep sweep(nv_, 91);
  const int n = 20001;
  const double s_hi = 2e-3, s_lo = 1e-6;
  double peak = 0.0, worst = 0.0, worst_s = 0.0;
  int damped_from = -1;
  VectorXd prev;
  for (int k = 0; k < n; ++k) {
    const double s = s_hi * std::pow(s_lo / s_hi, k / double(n - 1));
    const VectorXd q = sweep.solve(solver, s, report);
    ASSERT_TRUE(q.allFinite()) << "s " << s;
    if (std::abs(s - damping.threshold) > 1e-9 * damping.threshold) {
      EXPECT_EQ(report.damped[0], s < damping.threshold) << "s " << s;
    }
    if (report.damped[0] && damped_from < 0) damped_from = k;
    EXPECT_NEAR(report.min_singular[0], s, 1e-6 * s) << "s " << s;
    peak = std::max(peak, q.lpNorm<Eigen::Infinity>());
    if (k > 0) {
      const double step = (q - prev).lpNorm<Eigen::Infinity>();
      if (step > worst) {
        worst = step;
        worst_s = s;
      }
    }
    prev = q;
  }
  EXPECT_GE(damped_from, 0);
  // A jump does not shrink when the grid is refined: split the worst interval 1000 times.
  const double ratio = std::pow(s_lo / s_hi, 1.0 / (n - 1));
  double refined = 0.0;
  prev = sweep.solve(solver, worst_s / ratio, report);
  for (int k = 1; k <= 1000; ++k) {
    const VectorXd q = sweep.solve(solver, worst_s / ratio * std::pow(ratio, k / 1000.0), report);
    refined = std::max(refined, (q - prev).lpNorm<Eigen::Infinity>());
    prev = q;
  }
  std::cout << "log sweep (damping " << damping.damping << ", threshold " << damping.threshold
            << ", rank tolerance " << damping.rank_tolerance << "), " << n << " points: max |q̇| "
            << peak << ", worst step " << worst << " (" << worst / peak
            << " of max |q̇|) at s = " << worst_s << "; that interval split 1000 times: worst step "
            << refined << "\n";
  EXPECT_LE(worst, 0.05 * peak) << "q̇ jumps between neighbouring s on the grid near s = "
                                << worst_s;
  EXPECT_LE(refined, 0.01 * worst + 1e-12 * peak)
      << "a discontinuity of q̇ near s = " << worst_s << ": " << refined;
}

/// The control instance, fully specified: damping = threshold, and a rank tolerance at the Gram
/// matrix's noise floor (1e-8), below the sweep's range.
control::DampingSettings controlDamping() {
  control::DampingSettings d;
  d.threshold = 1e-3;
  d.damping = 1e-3;
  d.rank_tolerance = 1e-8;
  return d;
}

INSTANTIATE_TEST_SUITE_P(Settings, ContinuitySweep,
                         ::testing::Values(control::DampingSettings{}, controlDamping()),
                         [](const ::testing::TestParamInfo<control::DampingSettings>& p) {
                           return p.index == 0 ? std::string("Default")
                                               : std::string("Damping1e3RankTolerance1e8");
                         });

}  // namespace
}  // namespace clearance

namespace clearance {
namespace {

/// One level of one row s·e_0 on nv = 6, with the goal damping g and residual 1.
double goalStep(double s, double g) {
  control::ProjectionSolver solver(1, 6, control::DampingSettings{});
  control::LevelStack stack(1, 1, 6);
  stack.count = 1;
  stack.levels[0].rows = 1;
  stack.levels[0].J.setZero();
  stack.levels[0].J(0, 0) = s;
  stack.levels[0].r[0] = 1.0;
  stack.levels[0].goal_damping = g;
  control::SolveReport report(1);
  VectorXd qdot(6);
  solver.solve(stack, qdot, report);
  return qdot[0];
}

TEST(GoalDamping, TakesAShareLinearInSigmaBelowItsThresholdAndIsExactAbove) {
  const double g = 0.1;
  for (const double s : {1e-4, 1e-3, 0.01, 0.05, 0.09, 0.0999})
    EXPECT_NEAR(goalStep(s, g), s / (g * g), 1e-12 / (g * g)) << "σ " << s;
  for (const double s : {0.1, 0.2, 1.0})
    EXPECT_NEAR(goalStep(s, g), 1.0 / s, 1e-12) << "σ " << s;
  EXPECT_NEAR(goalStep(g * (1 - 1e-7), g), goalStep(g * (1 + 1e-7), g), 1e-5);  // continuous
}

/// Level 0: three random rows; level 1 (a goal): two random rows and one whose share in level 0's
/// null space is 0.12 (in the goal damping's band), with the goal damping and the step memory.
struct GoalStack {
  int nv = 12;
  MatrixXd J0, J1;
  VectorXd r0, r1;
  explicit GoalStack(unsigned seed) {
    std::mt19937 rng(seed);
    J0 = randomMatrix(rng, 3, nv);
    J1 = randomMatrix(rng, 3, nv);
    const MatrixXd Z = nullSpaceBasis(J0, nv);
    const VectorXd z = (Z * randomVector(rng, static_cast<int>(Z.cols()))).normalized();
    J1.row(2) = J0.transpose().col(0).transpose() * 0.7 + 0.12 * z.transpose();
    r0 = randomVector(rng, 3);
    r1 = randomVector(rng, 3);
  }
  VectorXd solve(control::ProjectionSolver& solver, double memory, const VectorXd& r) const {
    control::LevelStack stack(2, 3, nv);
    stack.count = 2;
    stack.levels[0].rows = 3;
    stack.levels[0].J.topRows(3) = J0;
    stack.levels[0].r.head(3) = r0;
    stack.levels[1].rows = 3;
    stack.levels[1].J.topRows(3) = J1;
    stack.levels[1].r.head(3) = r;
    stack.levels[1].goal_damping = 0.1;
    stack.levels[1].step_memory = memory;
    control::SolveReport report(2);
    VectorXd qdot(nv);
    solver.solve(stack, qdot, report);
    return qdot;
  }
};

TEST(GoalStepMemory, KeepsTheSettledSolutionAndBoundsTheResponseToAResidualJump) {
  const double memory = 0.3;
  const GoalStack g(7);
  control::ProjectionSolver plain(3, g.nv, control::DampingSettings{});
  control::ProjectionSolver remembering(3, g.nv, control::DampingSettings{});
  const VectorXd settled = g.solve(plain, 0.0, g.r1);
  VectorXd q;
  for (int k = 0; k < 400; ++k)
    q = g.solve(remembering, memory, g.r1);
  // Its fixed point is the step without it.
  EXPECT_LE((q - settled).norm(), 1e-9 * settled.norm()) << (q - settled).norm();
  // A jump of the goal's residual: the first answer moves q̇ by at most |Δr|/(2ε₁) (2-norm);
  // without the memory the same jump moves it by more.
  const VectorXd jumped = g.r1 + 0.1 * VectorXd::Unit(3, 2);
  const double with = (g.solve(remembering, memory, jumped) - q).norm();
  const double without = (g.solve(plain, 0.0, jumped) - settled).norm();
  std::cout << "residual jump 0.1: q̇ moves " << with << " with the memory, " << without
            << " without (bound " << 0.1 / (2 * memory) << ")\n";
  EXPECT_LE(with, 0.1 / (2 * memory) + 1e-12);
  EXPECT_GT(without, 0.1 / (2 * memory));
  // The levels above keep their task velocity exactly, with or without it.
  EXPECT_LE((g.J0 * g.solve(remembering, memory, jumped) - g.r0).norm(), 1e-10);
  // Forgotten (the stack changed), the next solve is the memory-free one.
  remembering.forgetPreviousSteps();
  EXPECT_LE((g.solve(remembering, memory, jumped) - g.solve(plain, 0.0, jumped)).norm(), 1e-12);
}

}  // namespace
}  // namespace clearance
