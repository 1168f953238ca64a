#pragma once
// The rows of an equality task over keyed constraints that switch on and off at run time: pairs
// below their activation distance (eq. 18) and joints past their thresholds (eq. 12-13). The task
// has a fixed number of rows (so no level changes size); a row keeps its key until that key is
// released; keys that are active but get no row are counted.
//
// Continuity at activation. A row's normalised form (a unit-scale Jacobian j, reference
// −k·e) has full strength from its first cycle, so it is pushed like a task under eq. 7: at
// activation the row asks the task velocity the constraint already has, j·q̇(τ⁻), which leaves
// q̇ unchanged, and the difference to the regulation reference shrinks linearly at the largest
// rate q̈_max allows a minimum-norm solution along j, projected by the levels above (see
// brakingRate; half of the budget is left to the levels below). The constraint brakes as hard as
// the robot may, not over 1/μ.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace clearance::control {

class ConstraintRows {
 public:
  /// `leave_confirm` (s): how long `leave` must hold without a break before a release (0: the
  /// first cycle it holds, once the dwell is over).
  ConstraintRows(int rows, int keys, double leave_confirm = 0.0);

  /// Hysteresis per key: an inactive key activates when `enter`, an active one releases when
  /// `leave` has held for the leave confirmation without a break and the key has been active for
  /// its dwell time. Returns whether the key is active now.
  /// Releasing frees the key's row. `time` is the controller clock (s).
  ///
  /// The dwell is the equality task's way out (METHOD.md §5: it holds a constraint at its
  /// threshold and can block lower tasks): a released key that lower tasks push straight back
  /// would chatter, so each re-activation within kChatterWindow of a release doubles the key's
  /// dwell (from kMinDwell up to kMaxDwell); a key left alone for longer starts again at kMinDwell.
  /// A leave confirmation makes the release a property of the motion, not of one sample (the
  /// scalar form's row uses it: see CollisionTask).
  /// `lost`: the key has no usable data this cycle (a pair without an exact sample): it is
  /// released at once, whatever its dwell, since its row has nothing left to hold.
  bool update(std::uint32_t key, bool enter, bool leave, double time, bool lost = false) noexcept;
  static constexpr double kMinDwell = 0.2, kMaxDwell = 5.0, kChatterWindow = 1.0;
  bool active(std::uint32_t key) const { return state_[key] != kInactive; }
  /// The key's row, or -1.
  int rowOf(std::uint32_t key) const { return row_of_[key]; }
  /// Gives the key a free row, starting its reference from the task velocity `velocity` the
  /// constraint has now (j·q̇(τ⁻)) instead of `regulation`. Returns the row, or -1 when all rows
  /// are taken (counted as overflow).
  int assign(std::uint32_t key, double velocity, double regulation) noexcept;
  /// Whether a row is free for assign().
  bool hasFreeRow() const noexcept;
  /// Hands the row of `victim` (an active key that holds one) to `key`, which starts from its
  /// task velocity as in assign(); the victim stays active without a row, so it takes a row
  /// back when one frees or when it becomes the more urgent. Counts as a release and an
  /// assignment (the release is blended, the assignment keeps q̇). Returns the row.
  int handOver(std::uint32_t victim, std::uint32_t key, double velocity,
               double regulation) noexcept;
  /// This cycle's reference of a row: regulation + the activation offset, which then relaxes
  /// toward zero by `braking_rate · dt`.
  ///
  /// A row's first relaxation is made at its assignment call with a rate measured on the level
  /// before the row joined it (`level_singular` is the previous solve's σ), and a row that joins
  /// a level can be what makes its σ small: the humanoid's elbow joining two collision rows took
  /// the level's σ from 0.48 to 0.048, and at the old rate its first step relaxed 0.0104 of its
  /// 0.0126 m/s offset in one cycle and stepped the wrist roll by 0.21 rad/s. So the next call
  /// caps that first relaxation by its own rate, measured on the level that holds the row, but
  /// never below `kept_rate · dt` of the assignment call: the share of its rate that must stand,
  /// which is what stopping the constraint in time demands (capped, JVRC-1's wrist closing on
  /// the hip at 0.65 m/s went 1.5 mm into it), or the whole rate when the level was empty and
  /// the lone row's ‖j‖₂ stood in for σ (see brakingRate; capped there, a joint-limit row that
  /// joined its level a cycle after a collision row braked for longer beside it, 0.114 rad/s on
  /// JVRC-1's head-gripper approach against 0.0999).
  double reference(int row, double regulation, double braking_rate, double dt,
                   double kept_rate = 0.0) noexcept;
  /// The kept rate of reference(): `stopping_rate` (the share of `braking_rate` that stopping
  /// in time demands, 0 for none) on a level that had a σ, the whole `braking_rate` on one that
  /// was empty (`level_singular` = 0).
  static double keptRate(double level_singular, double braking_rate, double stopping_rate) {
    return level_singular > 0 ? stopping_rate : braking_rate;
  }
  /// Moves the row's braking back by one cycle: takes back the relaxation that this cycle's
  /// reference includes (the one the previous call applied), so that the row asks this cycle
  /// the task velocity it asked the last one. Returns the change to add to this cycle's
  /// reference. The controller calls it at a stack change, whose cycle outputs q̇(τ⁻): without
  /// it the row's step of that cycle came out at the next one on top of that cycle's own.
  double holdOneCycle(int row) noexcept;
  /// holdOneCycle for every used row, applied to the task's references (one per row).
  void holdUsedRows(Eigen::Ref<Eigen::VectorXd> references) noexcept;
  /// The activation offset a row still carries (task velocity units).
  double offset(int row) const { return offset_[static_cast<std::size_t>(row)]; }
  /// Adds `change` to the offset a row carries: a row whose direction turned (the joint-limit
  /// row, as joints enter and leave its gradient) re-bases it on the task velocity the joints
  /// have along the new direction, which its braking then relaxes as before.
  void rebase(int row, double change) noexcept { offset_[static_cast<std::size_t>(row)] += change; }
  /// The task velocity the row's pair had when it took the row (assign, handOver).
  double assignedVelocity(int row) const {
    return assigned_velocity_[static_cast<std::size_t>(row)];
  }
  /// Rows used, and the key each holds (meaningful when used).
  bool used(int row) const { return key_of_[static_cast<std::size_t>(row)] != kNone; }
  std::uint32_t key(int row) const { return key_of_[static_cast<std::size_t>(row)]; }
  int rows() const { return static_cast<int>(key_of_.size()); }

  /// Rows assigned and freed since the last call: each changes the stack's structure.
  struct Changes {
    int assigned = 0, released = 0;
  };
  Changes takeChanges() {
    const Changes c = changes_;
    changes_ = Changes{};
    return c;
  }

  /// Active keys without a row since the last resetOverflow().
  void resetOverflow() { overflow_ = 0; }
  void countOverflow() { ++overflow_, ++overflow_total_; }
  int overflow() const { return overflow_; }
  long long overflowTotal() const { return overflow_total_; }

  /// The braking rate of a row with Jacobian j: kBrakingShare · q̈_max · ‖j‖₂² / ‖j‖∞, the
  /// rate at which a minimum-norm solution along j changes no joint faster than that share of
  /// q̈_max; and at most kBrakingShare · q̈_max · σ when the row's level had smallest singular
  /// value σ in the previous cycle (`level_singular` > 0): in the null space of the levels above,
  /// the same change of ṡ asks up to 1/σ of q̇ (a joint-limit row with σ = 0.22 under the
  /// distance task stepped 0.16 rad/s at the unprojected rate). A level that was empty in the
  /// previous cycle (`level_singular` = 0) has no σ yet: a lone row's, ‖j‖₂, stands in for it.
  /// 0 for a zero row.
  static double brakingRate(const Eigen::Ref<const Eigen::VectorXd>& j, double max_acceleration,
                            double level_singular = 0.0);
  /// The share of q̈_max a braking row takes; the rest is left to the levels below, which
  /// respond to the braking.
  static constexpr double kBrakingShare = 0.5;

 private:
  static constexpr char kInactive = 0, kActive = 1;
  static constexpr std::uint32_t kNone = 0xffffffffu;
  /// Gives row `row` to `key`, its reference starting from the task velocity `velocity`.
  void startRow(std::size_t row, std::uint32_t key, double velocity, double regulation) noexcept;
  std::vector<char> state_;                          ///< by key
  std::vector<double> since_, released_at_, dwell_;  ///< by key (s)
  std::vector<double> leaving_since_;                ///< by key (s); < 0: not leaving
  double leave_confirm_;                             ///< s
  std::vector<int> row_of_;                          ///< by key
  std::vector<std::uint32_t> key_of_;                ///< by row
  std::vector<double> offset_;                       ///< by row
  std::vector<double> assigned_velocity_;            ///< by row
  /// By row: the change reference() made to the offset at its last call, and at the one before.
  std::vector<double> last_change_, previous_change_;
  /// By row: where its first relaxation stands (reference()): the assignment call is next,
  /// that call made it (to be capped at the next one), or it has been checked.
  static constexpr unsigned char kFirstRelaxationChecked = 0, kFirstRelaxationMade = 1,
                                 kAssignmentCall = 2;
  std::vector<unsigned char> first_relaxation_;
  /// By row: the share of its first relaxation that stands (reference(): kept_rate · dt).
  std::vector<double> first_kept_step_;
  int overflow_ = 0;
  long long overflow_total_ = 0;
  Changes changes_;
};

}  // namespace clearance::control
