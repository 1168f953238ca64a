#pragma once
// The hierarchical QP with inequalities at any level (Escande, Mansard & Wieber 2014, as soth
// does it), beside the projection scheme of eq. 4-5 and behind the same StackSolver interface.
//
// Level i asks its equality rows J q̇ = r and its inequality rows lower ≤ J q̇ ≤ upper. The
// solver finds the lexicographic optimum: level i minimises the squared violation of its rows,
//     min ½‖E q̇ − f‖² + ½‖v‖²   s.t.  lower ≤ C q̇ − v ≤ upper,
// over the q̇ that keep every level above at its own optimum; then, among all of those, the q̇ of
// least norm (so that an equality-only stack gives the projection solver's q̇). The slack v of a
// level is unique (½‖v‖² is strictly convex), so once a level is solved its rows become hard
// constraints of the levels below: an equality, or a violated inequality, is fixed at the value
// it reached; a satisfied inequality stays an inequality on its own bounds.
//
// Each level runs a primal active-set method from the previous level's solution, which is
// feasible for everything above. The slack of a row at a bound is eliminated (v = J q̇ − bound,
// which adds ½(J q̇ − bound)² to the objective), so the equality-constrained step of every
// iteration is a damped least-squares problem in the null space of the working set, solved
// through the Gram matrix of its rows as the projection solver does (same variable damping).
// A row of the level enters the working set when it leaves its bounds along the step, leaves it
// when its multiplier (−v at a lower bound) has the wrong sign; a hard row of a level above
// enters when the step would cross its bound, leaves on a negative multiplier.
//
// Warm start: the search starts from the previous solve's q̇, and the level's inequality rows that
// were at a bound at the end of the previous cycle start there again (any row can start at a bound:
// its slack absorbs the difference), so a steady stack needs one iteration per level. Cap:
// `max_iterations` per level; a level that reaches it keeps its last iterate, which is feasible for
// every level above (the price is the level's own optimality), and the solve reports cap_reached.
//
// Allocates nothing in solve() and throws nothing; every buffer is sized at construction for
// max_levels x max_rows x nv.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "clearance/control/eigensystem.hpp"
#include "clearance/control/solver.hpp"

namespace clearance::control {

struct HqpSettings {
  DampingSettings damping;
  /// Active-set iterations per level; at the cap the level keeps its (feasible) iterate.
  int max_iterations = 50;
  /// A bound counts as violated beyond this (task-velocity units: m/s, rad/s).
  double feasibility_tolerance = 1e-10;
  /// A multiplier of the wrong sign beyond this drops its row from the working set.
  double dual_tolerance = 1e-10;
};

class HqpSolver final : public StackSolver {
 public:
  HqpSolver(int max_levels, int max_rows, int nv, HqpSettings settings = {});

  void solve(const LevelStack& stack, Eigen::Ref<Eigen::VectorXd> qdot,
             SolveReport& report) noexcept override;
  /// The projector onto the null space of the final working set (every equality, every fixed
  /// and every active inequality row); computed on request.
  const Eigen::MatrixXd& nullSpaceProjector() const override;
  const HqpSettings& settings() const { return settings_; }

 private:
  enum State : unsigned char { kFree = 0, kLower = 1, kUpper = 2, kFixed = 3 };

  /// One level's active-set loop. `level` null: the final least-norm level. Returns iterations.
  int solveLevel(const LevelStack::Level* level, int level_index, SolveReport& report) noexcept;
  /// The working set (hard rows not free), in the order rows entered it, and an orthonormal
  /// basis of its rows kept up to date as rows enter (one Gram-Schmidt step) and leave (the rows
  /// after the leaving one are taken again). Dependent rows add no direction.
  void addWorking(int h) noexcept;
  void removeWorking(int h) noexcept;
  void appendToBasis(int h) noexcept;
  /// Whether the working set after the last dual check is independent and holds each of its
  /// inequalities with a multiplier clearly of the right sign.
  bool boundsAreStrict() const noexcept;
  /// y = A⁺ res (damped) for A = rows_ (m x nv) projected onto the working set's null space:
  /// the step of the equality-constrained problem. Fills min σ and rank.
  void leastSquaresStep(int m, const LevelStack::Level* level, int level_index,
                        SolveReport& report) noexcept;
  /// The same step through an orthonormal basis Z of the working set's null space, when its
  /// k dimensions are fewer than the m objective rows (the k x k Gram replaces the m x m one).
  void leastSquaresStepInBasis(int m, int k, const LevelStack::Level* level, int level_index,
                               SolveReport& report) noexcept;
  /// The damped inverse of a level's Gram spectrum applied to y (y_k /= σ_k² + ε_k²); fills
  /// the level's min σ, rank and damped flag.
  void dampedInverse(const Eigen::VectorXd& values, Eigen::Ref<Eigen::VectorXd> y,
                     double goal_damping, std::size_t index, SolveReport& report) const noexcept;
  /// Lagrange multipliers of the working set's independent rows for the gradient `grad_`.
  void multipliers() noexcept;
  /// Appends level rows to the hard constraints once the level is solved.
  void fixLevel(const LevelStack::Level& level, int level_index) noexcept;

  HqpSettings settings_;
  int nv_, max_rows_;
  Eigen::VectorXd x_, p_, start_, last_, grad_;  ///< last_: the previous solve's q̇ (the start)

  // Hard constraints (rows of solved levels), in x-space.
  Eigen::MatrixXd hard_;  ///< max_levels·max_rows x nv
  Eigen::VectorXd hard_lo_, hard_hi_;
  std::vector<unsigned char> hard_state_;
  std::vector<unsigned char> hard_from_inequality_;
  std::vector<int> hard_level_, hard_row_;  ///< the level and row each hard row came from
  Eigen::VectorXd hard_x_, hard_p_, level_x_, level_p_;  ///< row values and rates of a step
  int hard_count_ = 0;

  // The working set and its orthonormal basis.
  Eigen::MatrixXd U_;  ///< nv x nv, first `basis_` columns used
  Eigen::MatrixXd L_;  ///< nv x nv lower triangular: basis row b's hard row = Σ_j L(b, j) u_j
  std::vector<int> basis_of_;  ///< hard row of each basis column
  Eigen::VectorXd coeff_, pass_, lambda_;
  int basis_ = 0;
  std::vector<int> work_;  ///< hard rows in the working set, in order of entry
  int work_count_ = 0;
  int unique_level_ = -1, unique_rows_ = 0;  ///< the level that fixed q̇ (-1: none) and its rows

  // The level's objective rows (equalities and inequality rows at a bound) and targets.
  Eigen::MatrixXd rows_;  ///< max_rows x nv
  Eigen::VectorXd target_, residual_;
  Eigen::MatrixXd A_, T_;    ///< max_rows x nv: rows_ projected; rows_ U
  std::vector<int> row_of_;  ///< level row of each objective row
  Eigen::MatrixXd Z_, H_;    ///< nv x nv: null-space basis (first k columns); Householder QR
  Eigen::VectorXd tau_, householder_, zk_, zc_;
  Eigen::MatrixXd old_;  ///< nv x nv: the basis before a row left the working set
  /// Z_'s first z_cols_ columns span the working set's null space while z_valid_ (kept by
  /// rotations as rows enter, by one new column as one leaves; rebuilt by QR otherwise).
  int z_cols_ = 0;
  bool z_valid_ = false;
  bool track_z_ = false;  ///< inside a level that steps through Z
  void removeFromNullSpace(int column) noexcept;
  Eigen::VectorXd y_;
  std::vector<Eigen::MatrixXd> gram_;  ///< by size m
  std::vector<Eigensystem> eigen_;     ///< by size m

  // The level's inequality rows: state and slack; the previous cycle's states (warm start).
  std::vector<unsigned char> level_state_;
  Eigen::VectorXd slack_;
  std::vector<std::vector<unsigned char>> warm_;  ///< per level, per row
  std::vector<int> warm_rows_;

  mutable Eigen::MatrixXd P_;
};

}  // namespace clearance::control
