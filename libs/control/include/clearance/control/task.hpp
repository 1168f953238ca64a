#pragma once
// A task of the stack (METHOD.md §2): an error e (m rows), its Jacobian J over the velocity vector
// (m x nv, floating base included) and a reference task velocity ė* = ṙ − λe, where ṙ is a
// feed-forward (a moving target's velocity, e.g. the walking feet) and λ the task's gain.
//
// Tasks are built (and allocate) off the control cycle; update() runs in it and allocates
// nothing, throws nothing.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "clearance/control/constraint_rows.hpp"
#include "clearance/control/proximity_input.hpp"
#include "clearance/model/data.hpp"
#include "clearance/model/model.hpp"

namespace clearance::control {

/// Everything a task may read in one cycle.
struct TaskContext {
  const model::Model* model = nullptr;
  const model::Data* kinematics = nullptr;  ///< after forwardKinematics at q
  const Eigen::VectorXd* q = nullptr;
  /// Distances corrected to q (first order, δ + ∇δ·Δq) and their gradients.
  const DistanceSample* samples = nullptr;
  int sample_count = 0;
  double dt = 0.0;
  double time = 0.0;  ///< controller clock (s)
  /// The stack's q̇ of the previous cycle (q̇(τ⁻)) before the uniform velocity scaling, for tasks
  /// that keep their own continuity: the scaling is applied again to what they ask.
  const Eigen::VectorXd* previous_command = nullptr;
  /// The smallest singular value of J_i P_{i-1} of this task's level in the previous cycle (0:
  /// unknown). A row's task velocity ṡ changes q̇ by up to |Δṡ| / σ: the braking rate of
  /// constraint rows is bounded by it (ConstraintRows::brakingRate).
  double level_singular = 0.0;
};

class Task {
 public:
  Task(std::string name, int rows, int nv, double gain);
  virtual ~Task() = default;
  Task(const Task&) = delete;
  Task& operator=(const Task&) = delete;

  const std::string& name() const { return name_; }
  /// A short type name for status and summaries ("frame", "com", "collision", ...).
  virtual const char* type() const = 0;
  int rows() const { return static_cast<int>(error_.size()); }

  /// Fills error(), jacobian() and reference() for this cycle.
  virtual void update(const TaskContext& context) noexcept = 0;

  const Eigen::VectorXd& error() const { return error_; }
  const Eigen::MatrixXd& jacobian() const { return jacobian_; }
  /// ė*, the task velocity this task asks for.
  const Eigen::VectorXd& reference() const { return reference_; }
  /// True for tasks that keep q̇ continuous at their own row activations (the collision rows):
  /// the controller gives them no eq. 7 term at stack changes.
  virtual bool keepsOwnContinuity() const { return false; }
  /// Constraint rows this cycle's update() assigned and released. A release is blended like a
  /// removal (joint space: the released row's share of q̇ has no task left to carry it); an
  /// assignment like a push (eq. 7), so that a joint-space blend in progress is re-based into
  /// task references and cannot push the new constraint's pair on (a joint-space blend there
  /// overrode the braking row and let JVRC-1 collide).
  virtual ConstraintRows::Changes changedRows() { return {}; }
  /// +1 when this cycle's update() gave the task its rows' data after a cycle without (a
  /// distance task's pair, which a distributed proximity server computes exactly only from the
  /// frame after it learns of the task), −1 when it lost them; 0 otherwise. Each is a stack change:
  /// an arrival is blended like a push (eq. 7), a loss like a removal. Reading clears it.
  virtual int takeDataChange() noexcept { return 0; }
  /// At a stack change: each constraint row asks this cycle what it asked the last one, and its
  /// braking resumes a cycle later (ConstraintRows::holdOneCycle).
  virtual void holdConstraintRows() noexcept {}
  /// True for the constraints of the stack (collision avoidance): the levels below the first
  /// one holding a constraint are goals, whose steps the trust radius bounds.
  virtual bool isConstraint() const { return false; }
  /// The norm reported for the task (|e|, or what the task deems meaningful).
  virtual double errorNorm() const { return error_.norm(); }
  /// Inequality rows, for the hierarchical QP (HqpSolver): where inequality()[k], row k asks
  /// lower()[k] ≤ J_k q̇ ≤ upper()[k] instead of J_k q̇ = reference()[k]. Empty for equality
  /// tasks. The projection solver reads reference() for every row.
  const std::vector<unsigned char>& inequality() const { return inequality_; }
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }

  double gain() const { return gain_; }
  void setGain(double gain) { gain_ = gain; }

 protected:
  std::string name_;
  double gain_;
  Eigen::VectorXd error_;
  Eigen::MatrixXd jacobian_;
  Eigen::VectorXd reference_;
  std::vector<unsigned char> inequality_;
  Eigen::VectorXd lower_, upper_;
  /// Makes every row an inequality (bounds ±∞ until update() sets them).
  void makeInequalities();
};

}  // namespace clearance::control
