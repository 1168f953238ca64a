#pragma once
// The tasks of METHOD.md §2-4. Each fills e, J (over nv, free-flyer columns included: the paper
// ignored them, METHOD.md §5) and ė* = ṙ − λe.

#include <Eigen/Geometry>
#include <array>
#include <limits>
#include <vector>

#include "clearance/control/constraint_rows.hpp"
#include "clearance/control/task.hpp"

namespace clearance::control {

/// Which of the 6 components (x, y, z, rx, ry, rz; world-aligned) a frame task controls.
using AxisMask = std::array<bool, 6>;
inline constexpr AxisMask kAllAxes = {true, true, true, true, true, true};
inline constexpr AxisMask kPositionAxes = {true, true, true, false, false, false};
inline constexpr AxisMask kOrientationAxes = {false, false, false, true, true, true};

/// A point of a link (its frame origin moved by `offset`, link frame) driven to a world target
/// pose, or, with a reference link, relative to that link's frame (e.g. a foot w.r.t. the other).
/// Position error p − p*, orientation error log(R R*ᵀ) (world-aligned), so that ė = J v.
class FrameTask final : public Task {
 public:
  FrameTask(std::string name, const model::Model& model, int link, AxisMask axes, double gain,
            Eigen::Vector3d offset = Eigen::Vector3d::Zero(), int reference_link = -1);
  const char* type() const override { return "frame"; }
  void update(const TaskContext& context) noexcept override;

  /// Target pose (world, or in the reference link's frame) and its twist [linear; angular]
  /// (world-aligned), the feed-forward ṙ.
  void setTarget(const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation,
                 const Eigen::Matrix<double, 6, 1>& velocity = Eigen::Matrix<double, 6, 1>::Zero());
  const Eigen::Vector3d& targetPosition() const { return target_position_; }
  const Eigen::Matrix3d& targetRotation() const { return target_rotation_; }
  /// The point's current world position and the link's rotation (after update()).
  const Eigen::Vector3d& position() const { return position_; }
  const Eigen::Matrix3d& rotation() const { return rotation_; }
  int link() const { return link_; }

 private:
  int link_, reference_link_;
  AxisMask axes_;
  Eigen::Vector3d offset_;
  Eigen::Vector3d target_position_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d target_rotation_ = Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 6, 1> target_velocity_ = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Vector3d position_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation_ = Eigen::Matrix3d::Identity();
  Eigen::MatrixXd full_, reference_full_;  ///< 6 x nv
};

/// The centre of mass to a world target (selectable x, y, z).
class CenterOfMassTask final : public Task {
 public:
  CenterOfMassTask(std::string name, const model::Model& model, std::array<bool, 3> axes,
                   double gain);
  const char* type() const override { return "com"; }
  void update(const TaskContext& context) noexcept override;
  void setTarget(const Eigen::Vector3d& position,
                 const Eigen::Vector3d& velocity = Eigen::Vector3d::Zero());
  const Eigen::Vector3d& targetPosition() const { return target_; }
  const Eigen::Vector3d& position() const { return com_; }

 private:
  std::array<bool, 3> axes_;
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero(), velocity_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d com_ = Eigen::Vector3d::Zero();
  Eigen::MatrixXd full_;
};

/// Actuated joints (all, or the ones listed) to a reference configuration; error by
/// model::difference.
class PostureTask final : public Task {
 public:
  /// `joints`: v indices of the controlled joints (empty: every actuated joint).
  PostureTask(std::string name, const model::Model& model, std::vector<int> joints, double gain,
              Eigen::VectorXd target);
  const char* type() const override { return "posture"; }
  void update(const TaskContext& context) noexcept override;
  void setTarget(const Eigen::VectorXd& q_target) { target_ = q_target; }

 private:
  std::vector<int> columns_;
  Eigen::VectorXd target_, tangent_;
};

/// Gaze (the paper's image centring): the unit axis `axis` of a link (link frame) points at a
/// world target point. e = (θ / sin θ) Bᵀ(a × u_L), with u_L the unit vector from the link origin
/// to the target in the link frame and B two unit vectors normal to the axis: 2 rows, |e| = θ,
/// the angle between the axis and the target (rad).
class GazeTask final : public Task {
 public:
  GazeTask(std::string name, const model::Model& model, int link, Eigen::Vector3d axis,
           double gain);
  const char* type() const override { return "gaze"; }
  void update(const TaskContext& context) noexcept override;
  void setTarget(const Eigen::Vector3d& point) { target_ = point; }
  const Eigen::Vector3d& target() const { return target_; }

 private:
  int link_;
  Eigen::Vector3d axis_, target_ = Eigen::Vector3d::UnitX();
  Eigen::Matrix<double, 3, 2> basis_;  ///< link frame, normal to the axis
  Eigen::MatrixXd full_, direction_jacobian_;
};

/// Joint-limit avoidance by gradient projection (eq. 8, 12-13): V = ½ Σ α_i² / Δq_i with α_i the
/// excursion past thresholds placed `margin`·Δq inside the limits. As one row along
/// n = ∇V/‖∇V‖ with reference −κ‖∇V‖ it gives q̇ = −κ∇V in the null space of the levels above
/// and locks that direction for the levels below, so a full-rank posture task placed below cannot
/// undo it.
///
/// The row ∇Vᵀ itself (reference −κ‖∇V‖²) is scale-free: the first cycle a joint crosses its
/// threshold by a nanoradian, it already stops the joint's motion along n (0.6-1.4 rad/s jumps on
/// JVRC-1, then chatter as the joint left and re-entered). The normalised row is a constraint
/// row like a collision pair's: it starts from the velocity the joints have along n and brakes at
/// the rate q̈_max allows (ConstraintRows), and its release is blended like a removal.
///
/// Near ∇V = 0, n is a ratio of vanishing excursions, as the scalar collision row's direction is
/// near V = 0: a joint 2e-4 rad past its threshold beside one 1.4e-3 rad past turned n by 0.1 per
/// cycle while it moved by 4e-4 rad, and the posture below, projected along a row that turned
/// every cycle, rang at period two (the humanoid's right gripper turned while held at 1 cm from
/// the head: the left elbow's step grew 1.3× a cycle to 0.24 rad/s). Below kDirectionBlendGradient
/// of ‖∇V‖ the row moves toward the fresh direction by ‖∇V‖/kDirectionBlendGradient of the way
/// per cycle; above it, and at each activation (one joint entering: n = ±e_i, exact), n is the
/// fresh direction. When n turns, the row's offset is re-based by (n − n_prev)·q̇(τ⁻), so that
/// its reference continues the velocity the joints have along the new n (ConstraintRows::rebase).
class JointLimitTask final : public Task {
 public:
  static constexpr double kDirectionBlendGradient = 0.005;  ///< ‖∇V‖ (rad/rad: 0.7° on 2.5 rad)
  JointLimitTask(std::string name, const model::Model& model, double kappa, double margin,
                 double max_acceleration = 20.0);
  const char* type() const override { return "joint_limits"; }
  void update(const TaskContext& context) noexcept override;
  double errorNorm() const override { return potential_; }
  int activeJoints() const { return active_; }
  bool keepsOwnContinuity() const override { return true; }
  ConstraintRows::Changes changedRows() override { return row_.takeChanges(); }
  void holdConstraintRows() noexcept override { row_.holdUsedRows(reference_); }

 private:
  struct Bound {
    int q = -1, v = -1;
    double lower = 0, upper = 0, range = 1;
  };
  std::vector<Bound> bounds_;
  double max_acceleration_;
  ConstraintRows row_;
  Eigen::VectorXd gradient_;   ///< ∇V over nv
  Eigen::VectorXd direction_;  ///< n, the last nonzero ∇V/‖∇V‖
  double potential_ = 0.0;     ///< V
  int active_ = 0;
  bool had_row_ = false;  ///< the row was on in the previous cycle (its direction is current)
};

/// Self-collision (and obstacle) avoidance, eq. 14-18, as one scalar row (eq. 14-16) or N_c rows
/// (eq. 18). See the .cpp for the regularisation.
class CollisionTask final : public Task {
 public:
  /// How much closer to its activation (m) a pair without a row must be than the farthest pair
  /// holding one to take its row (multi form): the hysteresis that keeps two pairs from trading
  /// a row every cycle.
  static constexpr double kHandOverMargin = 1e-3;
  enum class Form { Scalar, Multi };

  struct Settings {
    Form form = Form::Multi;
    int rows = 5;  ///< N_c (Multi)
    double gain = 10.0;
    /// A pair activates below α; its row drives it toward α + release (m) and lets it go past
    /// α + release/2, so that lower tasks pulling away free it (METHOD.md §5 names the equality
    /// task's sticking; inequalities are a later solver's job).
    double release = 0.5e-3;
    double max_acceleration = 20.0;  ///< q̈_max: the braking rate of a row is derived from it
    /// Eq. 17's weights by pair key (empty: all 1): the scalar task sums w_i(δ_i − α_i)².
    std::vector<double> weights;
  };
  CollisionTask(std::string name, int nv, int pair_capacity, Settings settings);
  const char* type() const override { return "collision"; }
  bool keepsOwnContinuity() const override { return true; }
  void holdConstraintRows() noexcept override;
  ConstraintRows::Changes changedRows() override {
    const auto a = pairs_.takeChanges(), b = scalar_.takeChanges();
    return {a.assigned + b.assigned, a.released + b.released};
  }
  bool isConstraint() const override { return true; }
  void update(const TaskContext& context) noexcept override;
  /// V of eq. 14 over the pairs below their activation distance.
  double errorNorm() const override { return cost_; }

  /// Pairs that were active but got no row this cycle (Multi).
  int overflow() const { return pairs_.overflow(); }
  long long overflowTotal() const { return pairs_.overflowTotal(); }
  int activePairs() const { return active_count_; }
  const ConstraintRows& constraintRows() const { return pairs_; }
  /// Restricts the task to pairs for which `use[key]` is true (default: every pair).
  void setPairFilter(std::vector<char> use) { filter_ = std::move(use); }

 private:
  double weight(PairKey key) const {
    return settings_.weights.empty() ? 1.0 : settings_.weights[key];
  }
  Settings settings_;
  int nv_;
  ConstraintRows pairs_;              ///< Multi: N_c rows keyed by pair; Scalar: activity per pair
  ConstraintRows scalar_;             ///< Scalar: the one row, keyed 0
  Eigen::VectorXd scalar_direction_;  ///< Scalar: the last nonzero row, held while V = 0
  Eigen::VectorXd scalar_fresh_;      ///< Scalar: this cycle's ∇V / (2√V)
  std::vector<char> filter_;
  std::vector<int> candidates_;  ///< scratch: sample indices
  int active_count_ = 0;
  double cost_ = 0.0;
};

class Controller;
/// Pairs active beyond their task's rows so far (eq. 18's N_c), over every collision task of the
/// controller's stack. Allocates nothing.
long long collisionOverflow(const Controller& controller) noexcept;

/// Velocity dampers (Kanoun/Faverjon-Tournassoud, as mc_rtc's collision constraints): for each
/// pair closer than its activation (influence) distance δ_i, the inequality row
///     ∇δ · q̇ ≥ −ξ (δ − δ_s) / (δ_i − δ_s),
/// with δ_s the security distance and ξ the damping (m/s); the bound relaxes over a time
/// constant (δ_i − δ_s)/ξ, so ξ²/(δ_i − δ_s) is the deceleration it asks of a pair entering at
/// ξ, which must stay well inside what q̈_max allows. For the hierarchical QP only
/// (`control.solver: hqp`). Continuity at activation: a pair enters at δ = δ_i with the bound −ξ,
/// slack while it approaches slower than ξ, and the bound tightens continuously to 0 at δ_s (and
/// asks the pair to separate below it). The closest active pairs get the rows (closest first);
/// active pairs beyond the capacity are counted as overflow.
class VelocityDamperTask final : public Task {
 public:
  struct Settings {
    int rows = 16;
    double damping = 0.2;     ///< ξ (m/s): the approach speed allowed at δ_i
    double security = 0.005;  ///< δ_s (m)
    /// δ_i (m): a pair's dampers act below the larger of this and its own activation distance
    /// (the paper's α of 1 cm leaves no room to brake at q̈_max; mc_rtc uses about 5 cm). The
    /// pairs must be computed exactly that far (proximity.monitoring_distance).
    double influence = 0.05;
    /// Per pair key (empty: the values above for every pair): ξ, δ_s and δ_i of each pair.
    std::vector<double> damping_by_key, security_by_key, influence_by_key;
  };
  VelocityDamperTask(std::string name, int nv, int pair_capacity, Settings settings);
  /// How much closer (m) a pair without a row must be than the farthest pair holding one to
  /// take its row when all rows are held.
  static constexpr double kHandOverMargin = 1e-3;
  const char* type() const override { return "dampers"; }
  bool isConstraint() const override { return true; }
  bool keepsOwnContinuity() const override { return true; }
  void update(const TaskContext& context) noexcept override;
  /// The smallest distance minus activation over the active pairs (0 when none).
  double errorNorm() const override { return active_ > 0 ? -closest_margin_ : 0.0; }
  int activePairs() const { return active_; }
  int overflow() const { return overflow_; }
  long long overflowTotal() const { return overflow_total_; }
  void setPairFilter(std::vector<char> use) { filter_ = std::move(use); }

 private:
  double influence(const DistanceSample& s) const {
    return std::max(s.activation, settings_.influence_by_key.empty()
                                      ? settings_.influence
                                      : settings_.influence_by_key[s.pair]);
  }
  double damping(PairKey key) const {
    return settings_.damping_by_key.empty() ? settings_.damping : settings_.damping_by_key[key];
  }
  double security(PairKey key) const {
    return settings_.security_by_key.empty() ? settings_.security : settings_.security_by_key[key];
  }
  Settings settings_;
  int nv_;
  std::vector<char> filter_;
  std::vector<int> candidates_;
  std::vector<int> key_row_, row_key_, row_sample_;  ///< pair → row, row → pair, row → sample
  int active_ = 0, overflow_ = 0;
  long long overflow_total_ = 0;
  double closest_margin_ = 0.0;
};

/// Distance control between two bodies (eq. 19): V = (δ − α0)², no threshold test, as its
/// normalised row (see the .cpp); the pair is computed exactly every cycle (never culled).
class DistanceTask final : public Task {
 public:
  DistanceTask(std::string name, int nv, PairKey pair, double target, double gain);
  const char* type() const override { return "distance"; }
  void update(const TaskContext& context) noexcept override;
  /// |δ − α0|; NaN until the pair's first exact sample (unknown, not |α0|), then the last one's.
  double errorNorm() const override {
    return seen_sample_ ? std::abs(distance_ - target_) : std::numeric_limits<double>::quiet_NaN();
  }
  int takeDataChange() noexcept override {
    const int c = data_change_;
    data_change_ = 0;
    return c;
  }
  PairKey pair() const { return pair_; }
  double distance() const { return distance_; }
  void setTarget(double alpha0) { target_ = alpha0; }

 private:
  PairKey pair_;
  double target_;
  double distance_ = 0.0;
  bool had_sample_ = false;   ///< the last update found the pair's exact sample
  bool seen_sample_ = false;  ///< some update has
  int data_change_ = 0;       ///< takeDataChange()
};

}  // namespace clearance::control
