#pragma once
// The hierarchical solver behind an interface, so that a second solver (the inequality HQP of a
// later issue) can replace the projection scheme without touching tasks or the controller.
//
// A LevelStack holds, for each priority level (index 0 = highest), the stacked Jacobian rows and
// references of its tasks, in buffers sized once for max_levels x max_rows x nv.

#include <Eigen/Core>
#include <Eigen/Householder>
#include <limits>
#include <vector>

#include "clearance/control/eigensystem.hpp"

namespace clearance::control {

struct LevelStack {
  LevelStack(int max_levels, int max_rows, int nv);

  struct Level {
    Eigen::MatrixXd J;  ///< max_rows x nv; the first `rows` rows are used
    Eigen::VectorXd r;  ///< max_rows; the reference task velocities of those rows
    int rows = 0;
    /// Inequality rows (the hierarchical QP's): where `inequality[k]`, row k asks
    /// lower[k] ≤ J_k q̇ ≤ upper[k] (either may be infinite) instead of J_k q̇ = r[k]. The
    /// projection solver has no inequalities: it solves every row as the equality on r, so a
    /// task meant for both gives r a meaning too (see VelocityDamperTask).
    Eigen::VectorXd lower, upper;
    std::vector<unsigned char> inequality;
    /// Largest ‖Δq̇_i‖₂ this level may add (rad/s). A level whose exact step is longer gets the
    /// extra damping ε² that brings its step to this length (the trust-region step of
    /// Levenberg-Marquardt, Moré 1978); its projector stays undamped, so the levels below stay
    /// out of its directions. A goal pressed against a constraint above it meets an algorithmic
    /// singularity (σ of J_i P_{i-1} of 1e-3 while its residual is 0.3 m/s, measured on JVRC-1's
    /// reach into the ball), where the exact step asks hundreds of rad/s. Infinite: off.
    double trust_radius = std::numeric_limits<double>::infinity();
    /// Damping of this level's step (not of its projector) below σ = goal_damping, in the
    /// variable form of DampingSettings with threshold = damping = goal_damping: a direction of
    /// J_i P_{i-1} with σ ≪ goal_damping moves the task by σ per rad/s of the joints and is left
    /// alone, instead of being driven at up to the trust radius (the ball: the reach's σ swung
    /// 0.001-0.02 between steps, its capped 1 rad/s step flipped sign each time). A cubic share
    /// (σ³/(σ⁴ + (g² − σ²)²), exact from g on) steps less where σ swings, but a blocked goal
    /// then stops pressing on its constraint, whose row releases and re-engages at times no
    /// two runs agree on (README, Control notes). 0: off.
    double goal_damping = 0.0;
    /// Damping of this level's step toward its step of the previous solve, ε₁ (m/rad, like σ):
    /// each direction of J_i P_{i-1} takes (σ y + ε₁² vᵀ Δq̇_prev) / (σ² + ε² + ε₁²) instead of
    /// σ y / (σ² + ε²), the minimiser of ‖J P x − res‖² + ε²‖x‖² + ε₁²‖x − Δq̇_prev‖² in the
    /// level's range. Its fixed point is the step without it, so it changes no settled
    /// solution; it bounds how fast the step follows a change of its residual, by at most
    /// 1/(2ε₁) per m/s in any direction, where the goal damping alone passes up to 1/goal_damping
    /// (a collision row braking at the ball changed the reach's residual by 0.08 m/s in a cycle,
    /// and the reach answered with a 0.63 rad/s step). Directions with σ ≫ ε₁ are unaffected.
    /// 0: off.
    double step_memory = 0.0;
  };
  std::vector<Level> levels;  ///< max_levels; the first `count` are used
  int count = 0;
  int nv = 0;
  int max_rows = 0;
};

/// What one solve saw, per level (for status, figures and tests).
struct SolveReport {
  explicit SolveReport(int max_levels = 0)
      : min_singular(max_levels, 0.0),
        damped(max_levels, false),
        rank(max_levels, 0),
        trimmed(max_levels, false),
        step(max_levels, 0.0) {}
  std::vector<double> min_singular;  ///< smallest nonzero singular value of J_i P_{i-1}
  std::vector<bool> damped;          ///< a singular value fell below the damping threshold
  std::vector<int> rank;             ///< singular values above the rank tolerance
  std::vector<bool> trimmed;         ///< the level's step was brought to the trust radius
  std::vector<double> step;          ///< ‖Δq̇_i‖₂, the level's share of q̇ (rad/s)
  // The active-set solver's (0 for the projection solver).
  int iterations = 0;        ///< active-set iterations of the solve, all levels
  int active = 0;            ///< inequality rows active (at a bound) at the end
  bool cap_reached = false;  ///< a level stopped at its iteration cap
};

class StackSolver {
 public:
  virtual ~StackSolver() = default;
  /// q̇ from the stack. Allocates nothing, throws nothing; qdot has size nv.
  virtual void solve(const LevelStack& stack, Eigen::Ref<Eigen::VectorXd> qdot,
                     SolveReport& report) noexcept = 0;
  /// P^A_n, the projector onto the null space of the whole stack after the last solve (eq. 5).
  virtual const Eigen::MatrixXd& nullSpaceProjector() const = 0;
  /// The stack's levels changed: a solver that remembers per-level state drops it.
  virtual void forgetPreviousSteps() noexcept {}
};

struct DampingSettings {
  /// Singular values below `threshold` are damped: σ/(σ² + ε²) with ε² = damping² (1 − (σ/t)²),
  /// which equals 1/σ at σ = t, so the pseudo-inverse is continuous and exact above t
  /// (Nakamura & Hanafusa's variable damping). The damping acts only near singularities.
  double threshold = 1e-3;
  double damping = 1e-3;
  /// Singular values below this (relative to the level's largest, at least 1) are structural
  /// zeros: the Gram matrix squares σ, so values of a few 1e-9 are rounding noise of the
  /// projector (measured in over-constrained stacks); 1e-6 made real σ = 1e-6 jump to zero.
  double rank_tolerance = 1e-7;
};

/// Eq. 4-5: q̇_i = q̇_{i-1} + (J_i P_{i-1})⁺ (r_i − J_i q̇_{i-1}),  P_i = P_{i-1} − (J_i P_{i-1})⁺ J_i
/// P_{i-1}. Each (J_i P_{i-1})⁺ comes from the eigen-decomposition of the m_i x m_i Gram matrix
/// (J_i P)(J_i P)ᵀ = U Σ² Uᵀ: (J_i P)⁺ = (J_i P)ᵀ U f(Σ) Uᵀ with f(σ) = 1/σ² (damped near zero).
class ProjectionSolver final : public StackSolver {
 public:
  /// `max_levels`: the levels that can remember their step (Level::step_memory); deeper ones
  /// solve without it.
  ProjectionSolver(int max_rows, int nv, DampingSettings damping, int max_levels = 16);

  void solve(const LevelStack& stack, Eigen::Ref<Eigen::VectorXd> qdot,
             SolveReport& report) noexcept override;
  /// Finishes P_n on first request: the cycle itself never needs the last level's update.
  const Eigen::MatrixXd& nullSpaceProjector() const override;
  const DampingSettings& damping() const { return damping_; }
  /// Whether the last level may take the null-space-basis route (on by default; off runs every
  /// level through its m x m Gram matrix, for comparison).
  void setNullSpaceBasis(bool on) { use_basis_ = on; }
  /// Forgets the levels' previous steps (Level::step_memory): the stack's levels changed.
  void forgetPreviousSteps() noexcept override {
    previous_valid_.assign(previous_valid_.size(), 0);
  }

 private:
  DampingSettings damping_;
  /// nv x nv: P_{n-1} after solve() (when explicit), P_n once requested.
  mutable Eigen::MatrixXd P_;
  mutable int pending_rows_ = 0;  ///< rows of the last level whose update P_ still lacks
  Eigen::MatrixXd A_;             ///< max_rows x nv: J_i P_{i-1}
  Eigen::MatrixXd B_;             ///< max_rows x nv: f(Σ) Uᵀ A
  Eigen::MatrixXd C_;             ///< max_rows x nv: Uᵀ A
  Eigen::VectorXd residual_, y_, sigma2_, base_eps2_, step_eps2_;
  double trust_eps2_ = 0.0;
  bool use_basis_ = true;
  Eigen::MatrixXd R_;  ///< nv x nv: the unit directions the levels above took
  Eigen::MatrixXd H_;  ///< nv x nv: R's Householder QR (the basis route)
  Eigen::MatrixXd T_;  ///< max_rows x nv: J R
  int removed_ = 0;    ///< R_'s used columns
  /// P_ is I − R Rᵀ, held by R_ alone (nothing damped so far); false once P_ is explicit.
  mutable bool implicit_ = true;
  void makeProjectorExplicit() const noexcept;
  Eigen::MatrixXd Z_;  ///< nv x nv: the null-space basis of the last level (first k columns)
  Eigen::VectorXd tau_, householder_, basis_z_, basis_w_;
  std::vector<Eigen::VectorXd> previous_step_;  ///< by level: its Δq̇ of the last solve
  std::vector<unsigned char> previous_valid_;   ///< by level: previous_step_ holds one
  Eigen::VectorXd before_;                      ///< q̇ before the current level's step
  /// By direction k of the current level: v_kᵀ Δq̇_prev, its previous step along its unit
  /// right singular vector (Level::step_memory), when memory_on_.
  Eigen::VectorXd memory_p_;
  bool memory_on_ = false;
  /// Keeps the level's step (q̇ now minus before_) for the next solve.
  void rememberStep(bool remembers, std::size_t index,
                    const Eigen::Ref<const Eigen::VectorXd>& qdot) noexcept;
  mutable int pending_basis_ = 0;  ///< k when the last level went through the basis route
  /// The extra damping that brings a level's step to the trust radius, or 0 when it is shorter.
  double trustDamping(int m, double radius) const noexcept;
  /// From the ascending σ² of a level's Gram matrix and y (= Uᵀ res), fills sigma2_, base_eps2_
  /// (−1: structural zero), step_eps2_, trust_eps2_ and the level's report; with memory_on_,
  /// adds the step memory (Level::step_memory) to step_eps2_ and y_ first.
  void classifySpectrum(int m, const Eigen::VectorXd& s2, const LevelStack::Level& level,
                        SolveReport& report, std::size_t index) noexcept;
  /// The last level's step through an orthonormal basis Z of the null space left by the levels
  /// above (valid when nothing above was damped, so that P_{n-1} = Z Zᵀ exactly).
  void solveInNullSpaceBasis(const LevelStack::Level& level, SolveReport& report, std::size_t index,
                             Eigen::Ref<Eigen::VectorXd> qdot) noexcept;
  static constexpr int kTrustIterations = 60;
  std::vector<Eigen::MatrixXd> gram_;  ///< by size m: m x m
  std::vector<Eigensystem> eigen_;     ///< by size m
};

}  // namespace clearance::control
