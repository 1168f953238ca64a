#pragma once
// Applies task actions (a scenario's, or a task command's) to a controller: builds the task from
// its spec at the robot's current state, checks what the spec cannot check alone (the level
// against the stack's maximum, the name against the stack), and edits the stack. The same code
// runs in `clearance sim` and in the controller service. Off the control cycle: it allocates.

#include <memory>
#include <string>
#include <vector>

#include "clearance/control/controller.hpp"
#include "clearance/sequencer/scenario.hpp"
#include "clearance/sequencer/system.hpp"
#include "clearance/sequencer/task_factory.hpp"
#include "clearance/sequencer/walk.hpp"

namespace clearance::sequencer {

class StackEditor {
 public:
  /// `no_avoidance` drops collision tasks (the control run of `sim --no-avoidance`).
  StackEditor(const System& system, control::Controller& controller, bool no_avoidance = false);

  /// True for push, remove, update, move_target, set_level and walk.
  static bool editsStack(const Action& action);

  /// Applies a stack action at time t (controller clock) with the robot at q, `kinematics` its
  /// forward kinematics. Returns the stack event it names ("push reach"), empty when it changed
  /// nothing. Throws std::invalid_argument with the reason when the action is refused: then the
  /// stack is unchanged.
  std::string apply(const Action& action, double t, const Eigen::VectorXd& q,
                    const model::Data& kinematics);

  /// Per cycle, before the controller's step: the walk's targets at t.
  void update(double t) noexcept;
  const WalkPattern* walk() const { return walk_.get(); }

  /// Pair keys that distance tasks name: computed exactly every cycle, never culled.
  std::vector<control::PairKey> exactPairs() const;

 private:
  const System& system_;
  control::Controller& controller_;
  bool no_avoidance_;
  std::unique_ptr<WalkPattern> walk_;
};

}  // namespace clearance::sequencer
