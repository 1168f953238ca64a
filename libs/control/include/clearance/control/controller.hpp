#pragma once
// The controller of one robot: the stack of tasks (METHOD.md §2), its transitions, velocity
// limits and the safety state machine. One control cycle is step(): it allocates nothing, throws
// nothing and takes no lock. Stack edits (push, remove, update) happen between cycles; the task
// objects are built off the cycle and moved in.
//
// Transitions (eq. 6-7, and the joint-space blend of METHOD.md §2), chosen by Transition:
// - Task (default): at a push or an update, every task's reference gets the eq. 7 term
//   e^{−μ(t−τ)}(ė(τ) − ė*(τ)) with ė(τ) = J q̇(τ⁻): task velocities stay continuous and the
//   priorities hold during the blend. At a removal or reorder (where eq. 7 cannot keep q̇, since
//   the removed task's share of q̇ has no task left to carry it), the joint-space blend
//   q̇ = q̇_n + e^{−μ(t−τ)}(q̇(τ⁻) − q̇_n(τ)). Whatever part of q̇(τ⁻) eq. 7 cannot represent at a
//   push (the null-space share of a changed projector) is carried by the same joint-space term,
//   measured as the step's priority violation.
//   The joint-space term keeps out of the rows of the levels above the change (they did not
//   change, so q̇(τ⁻) and q̇_n(τ) agree on them) and of the constraint rows, re-projected every
//   cycle at the current Jacobians: a blend frozen in joint space drifts into them as the robot
//   moves (a push at level 3 made JVRC-1's support foot slip 2.3 mm over the blend's second).
//   Each transition decays at μ = settings.mu, or slower when its plain jump is too large for μ
//   to shed within q̈_max (transitionDecay()).
// - Joint: the joint-space blend at every change.
// - Plain: eq. 4 as is (the comparison run: q̇ jumps at every change).

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "clearance/control/proximity_input.hpp"
#include "clearance/control/solver.hpp"
#include "clearance/control/task.hpp"
#include "clearance/model/data.hpp"
#include "clearance/model/model.hpp"

namespace clearance::control {

enum class Transition { Task, Joint, Plain };
enum class SolverKind { Projection, Hqp };
enum class SafetyState { Running, Stopping, Holding };
const char* safetyStateName(SafetyState state);

struct ControllerSettings {
  double dt = 0.005;               ///< s, 1 / rate_hz
  double mu = 10.0;                ///< transition decay (1/s)
  double max_acceleration = 20.0;  ///< q̈_max (rad/s²)
  int staleness_states = 3;        ///< inputs this many states old (or older) are stale
  double stop_ramp = 0.1;          ///< s
  int max_levels = 8;
  int max_rows = 64;
  int max_tasks = 32;
  double velocity_limit_scale = 1.0;  ///< of the model's velocity limits
  Transition transition = Transition::Task;
  DampingSettings damping;
  /// The trust radius (rad/s) of the levels below the first level holding a constraint task
  /// (collision avoidance): the goals that may be pressed against it. The levels above it (feet,
  /// CoM) and the constraint level itself are never shortened. See LevelStack::Level.
  double trust_radius = std::numeric_limits<double>::infinity();
  /// The step damping of the same levels (LevelStack::Level::goal_damping); 0: none.
  double goal_damping = 0.0;
  /// The step memory of the same levels (LevelStack::Level::step_memory); 0: none.
  double goal_step_memory = 0.0;
  /// projection: eq. 4-5 (ProjectionSolver); hqp: the hierarchical QP with inequalities
  /// (HqpSolver), under a top level of joint bounds that the controller adds itself: position
  /// limits (q̇ toward a limit at most position_bound_gain times the distance to it), velocity
  /// limits (scaled by velocity_limit_scale) and, with acceleration_bounds, |q̇ − q̇(τ⁻)| ≤
  /// q̈_max·dt on every velocity (floating base included). Uniform scaling is then not used.
  SolverKind solver = SolverKind::Projection;
  int hqp_max_iterations = 50;
  bool acceleration_bounds = true;
  double position_bound_gain = 10.0;  ///< 1/s
  /// projection: joints that the solved q̇ would drive faster toward a position limit than
  /// they can stop from, shedding clamp_deceleration·dt a step (and never past it in one
  /// step), are fixed at that speed and the stack is solved again without them (the clamping
  /// loop of Baerlocher & Boulic, 2004; at most 3 passes). The gradient projection of eq. 12-13
  /// only steers the null space of the levels above it; a robot stops a joint at its limit
  /// whatever the stack asks, and the tasks that leaned on that joint (the feet, a collision
  /// row) then fail unseen. A joint is fixed at the speed the stack already gave it, so the
  /// fixing itself changes q̇ by little; then it slows at clamp_deceleration. Off by default:
  /// the paper's law.
  bool joint_clamping = false;
  double clamp_deceleration = 10.0;  ///< rad/s², of a clamped joint (at most max_acceleration)
};

/// One robot state as the controller reads it.
struct StateInput {
  std::uint64_t seq = 0;
  const Eigen::VectorXd* q = nullptr;  ///< nq
};

/// Why the controller stopped (the first fault seen).
enum class Fault {
  None,
  StateStale,
  StateInvalid,
  ProximityStale,
  ProximityInvalid,
  OutputInvalid
};
const char* faultName(Fault fault);

/// What one step did.
struct StepReport {
  bool stack_changed = false;       ///< a transition started this step
  bool rows_changed = false;        ///< ...because a constraint row was assigned or released
  bool data_changed = false;        ///< ...because a task's data came or went (takeDataChange)
  double dq_jump = 0.0;             ///< ‖q̇ − q̇(τ⁻)‖∞ at this step's change
  double plain_jump = 0.0;          ///< what eq. 4 alone would have jumped
  double transition_decay = 0.0;    ///< the started transition's μ (1/s), transitionDecay()
  double priority_violation = 0.0;  ///< largest ‖J_i · joint-space blend term‖ over the levels
  bool saturated = false;           ///< q̇ was scaled to the velocity limits
  bool acceleration_bound = false;  ///< hqp: an acceleration bound held q̇'s step this cycle
  int clamped_joints = 0;           ///< projection, joint_clamping: joints fixed this cycle
  double scale = 1.0;
  /// The share of the stack's motion that this step's command carries: `scale` while running, 0
  /// while it ramps to rest or holds (the ramp extrapolates the last command in joint space, off
  /// any task's path). What a time-indexed reference (the scripted walk) advances by, so that
  /// it waits for the robot.
  double motion_share = 1.0;
  Fault fault = Fault::None;
  SafetyState safety = SafetyState::Running;
  double solver_time_us = 0.0;
};

/// The share of q̈_max·dt that a transition's first step may take; the rest is left to the
/// change of the new stack's own solution over the same step.
inline constexpr double kTransitionStepShare = 0.8;
/// The slowest decay a transition takes (1/s): below it a blend would outlast any scenario step.
inline constexpr double kMinTransitionDecay = 0.5;

/// A running blend whose joint-space term (∞-norm, rad/s) is below this no longer makes a new
/// change keep the levels it kept: a thousandth of the default q̈_max·dt, so that releasing them
/// moves their task velocities by no more.
inline constexpr double kNegligibleBlend = 1e-4;

/// The decay μ of the transition (eq. 7) that starts with a plain jump of `plain_jump` (rad/s,
/// ‖q̇_new(τ) − q̇(τ⁻)‖∞). Eq. 7's first step is (1 − e^{−μ dt})·plain_jump ≤ μ·dt·plain_jump, so
/// the configured μ keeps it within q̈_max·dt only while μ·plain_jump ≤ q̈_max. A larger jump (the
/// default humanoid standing on straight legs, whose first CoM step asks 15 rad/s of the knees)
/// decays at kTransitionStepShare·q̈_max / plain_jump instead, never below kMinTransitionDecay:
/// the transition takes longer rather than stepping harder. Nothing is clipped; eq. 7 holds
/// with this μ.
inline double transitionDecay(double mu, double plain_jump, double max_acceleration) {
  const double bound = kTransitionStepShare * max_acceleration;
  if (!(plain_jump * mu > bound)) return mu;
  return std::max(bound / plain_jump, std::min(mu, kMinTransitionDecay));
}

/// The stop ramp (s) a controller with these settings uses: settings.stop_ramp, lengthened to
/// the fastest joint's velocity limit over q̈_max when that is longer (the ramp sheds at most
/// q̈_max·dt a step).
double effectiveStopRamp(const model::Model& model, const ControllerSettings& settings);

class Controller {
 public:
  /// `pair_capacity`: the number of pair keys of the proximity frames (keys are below it).
  Controller(const model::Model& model, ControllerSettings settings, int pair_capacity,
             std::unique_ptr<StackSolver> solver = nullptr);

  // --- Stack edits, between cycles. ---
  /// Pushes a task at `level` (0 = highest; tasks of equal level share it, in push order).
  /// Throws std::invalid_argument when the name is taken, the stack is full, or the level would
  /// exceed max_rows.
  void push(std::unique_ptr<Task> task, int level);
  /// Removes a task; false when there is none of that name.
  bool remove(const std::string& name);
  /// Moves a task to another level (a reorder).
  bool setLevel(const std::string& name, int level);
  /// Declares that a task's target or gain changed (eq. 7 transition at the next step). Naming
  /// the task lets the transition leave the levels above it alone (see Transitions); without a
  /// name (or with an unknown one) every level may carry the blend.
  void notifyUpdate(const std::string& name = {});
  Task* find(const std::string& name) const;
  int level(const std::string& name) const;
  int taskCount() const { return static_cast<int>(entries_.size()); }
  const Task& task(int i) const { return *entries_[static_cast<std::size_t>(i)].task; }
  int taskLevel(int i) const { return entries_[static_cast<std::size_t>(i)].level; }

  // --- The cycle. ---
  /// Computes the joint velocity command from the latest state and proximity frame.
  const Eigen::VectorXd& step(const StateInput& state, const ProximityInput& proximity) noexcept;

  const Eigen::VectorXd& command() const { return command_; }
  const StepReport& report() const { return report_; }
  SafetyState safety() const { return safety_; }
  double time() const { return time_; }
  double stopRamp() const { return stop_ramp_; }  ///< effective, lengthened when needed
  long long saturations() const { return saturations_; }
  long long limitedSteps() const { return limited_steps_; }  ///< always 0: nothing clips q̇'s steps
  /// hqp: steps at which an acceleration bound of the top level was reached (a constraint of the
  /// optimisation, not a clip of its output: the levels below it were solved knowing it).
  long long accelerationBoundSteps() const { return acceleration_bound_steps_; }
  /// joint_clamping: steps at which some joint was fixed at its stopping speed (a constraint the
  /// stack was solved under again, not a clip of the output).
  long long clampedSteps() const { return clamped_steps_; }
  const model::Model& model() const { return model_; }
  const model::Data& kinematics() const { return kinematics_; }
  const SolveReport& solveReport() const { return solve_report_; }
  const ControllerSettings& settings() const { return settings_; }
  /// The distance samples corrected to the current state (first order), of the last step.
  const std::vector<DistanceSample>& correctedSamples() const { return corrected_; }
  int correctedCount() const { return corrected_count_; }
  /// Bad input of the last fault, for status messages.
  Fault lastFault() const { return last_fault_; }

 private:
  struct Entry {
    std::unique_ptr<Task> task;
    int level = 0;
  };
  enum class Change { None, Update, Remove };

  Fault checkInputs(const StateInput& state, const ProximityInput& proximity) noexcept;
  void correctSamples(const ProximityInput& proximity, const Eigen::VectorXd& q) noexcept;
  void assemble(double decay) noexcept;
  void rampDown() noexcept;
  /// `level`: the highest-priority (smallest) level the change touches.
  void markChange(Change change, int level);

  const model::Model& model_;
  ControllerSettings settings_;
  int pair_capacity_;
  std::unique_ptr<StackSolver> solver_;
  model::Data kinematics_;
  std::vector<Entry> entries_;
  LevelStack stack_;
  SolveReport solve_report_;
  Eigen::VectorXd velocity_limit_;

  // Transition state.
  Change pending_ = Change::None;
  /// The smallest level the pending changes touch, and the one the running blend started from:
  /// the levels above it did not change, and the joint-space blend keeps out of their rows.
  int pending_level_ = std::numeric_limits<int>::max();
  int blend_level_ = 0;
  double blend_start_ = 0.0;
  double blend_mu_ = 0.0;
  std::vector<Eigen::VectorXd> offsets_;  ///< eq. 7 term per entry (max rows each)
  Eigen::VectorXd joint_blend_;           ///< q̇(τ⁻) − q̇ at τ, joint-space part
  bool blending_ = false;
  /// Orthonormal rows spanning the held rows, up to max_rows of them, and the blend term with
  /// their component removed. Held: the constraint rows (tasks that keep their own continuity)
  /// and every row of the levels above blend_level_.
  Eigen::MatrixXd held_basis_;
  Eigen::VectorXd blend_term_;
  /// Removes from `v` its component along the held rows of this cycle's stack.
  void removeHeldComponent(Eigen::VectorXd& v) noexcept;

  // hqp: the top level of joint bounds, on q̇ − `carried` (the part of q̇ added after the solve).
  void setJointBounds(const Eigen::VectorXd& carried) noexcept;
  bool joint_bounds_ = false;
  struct VelocityBound {
    int v = -1, q = -1;
    double lower = 0, upper = 0, velocity = 0;  ///< position limits, velocity limit (inf: none)
  };
  std::vector<VelocityBound> velocity_bounds_;
  Eigen::VectorXd bound_lo_, bound_hi_;
  long long acceleration_bound_steps_ = 0;

  // projection, joint_clamping: the joints fixed this cycle and their velocities (of the solved
  // part of q̇, before the blend term is added).
  void clampAtPositionLimits() noexcept;
  std::vector<unsigned char> clamped_;
  Eigen::VectorXd clamp_value_;
  long long clamped_steps_ = 0;

  // History for the first-order correction of older proximity frames.
  std::vector<std::uint64_t> history_seq_;
  std::vector<Eigen::VectorXd> history_q_;
  std::vector<DistanceSample> corrected_;
  int corrected_count_ = 0;
  Eigen::VectorXd dq_, q_current_;

  // Safety.
  SafetyState safety_ = SafetyState::Running;
  Fault last_fault_ = Fault::None;
  Eigen::VectorXd ramp_from_;
  double ramp_start_ = 0.0;
  double stop_ramp_ = 0.1;
  std::uint64_t last_state_seq_ = 0;
  int state_unchanged_ = 0;
  bool have_state_ = false;

  Eigen::VectorXd command_, previous_, nominal_, scratch_;
  /// The previous cycle's q̇ before the uniform velocity scaling: the stack's own velocity, which
  /// transitions and constraint rows continue (the scaling is applied again to what they give).
  Eigen::VectorXd stack_previous_;
  StepReport report_;
  double time_ = 0.0;
  long long saturations_ = 0, limited_steps_ = 0;
};

}  // namespace clearance::control
