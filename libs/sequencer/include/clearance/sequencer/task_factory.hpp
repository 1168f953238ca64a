#pragma once
// Builds a control task from its scenario spec at the moment it is pushed ("current" targets are
// taken from the robot's state then). Runs off the control cycle: it allocates.

#include <memory>

#include "clearance/control/tasks.hpp"
#include "clearance/sequencer/scenario.hpp"

namespace clearance::sequencer {

struct TaskBuildContext {
  const System* system = nullptr;
  const model::Data* kinematics = nullptr;  ///< forward kinematics at q
  const Eigen::VectorXd* q = nullptr;
  Eigen::VectorXd reference;  ///< the deployment's reference posture
  /// The hierarchical QP runs the stack: collision tasks become velocity dampers.
  bool hqp = false;
};

std::unique_ptr<control::Task> buildTask(const TaskSpec& spec, const TaskBuildContext& context);

/// Applies a target spec to an existing task (move_target / update). Throws
/// std::invalid_argument when the task type has no such target.
void applyTarget(control::Task& task, const TargetSpec& target, const TaskBuildContext& context);

/// The world position a target names (obstacle, frame, absolute, or `current` + offset).
Eigen::Vector3d targetPoint(const TargetSpec& target, const Eigen::Vector3d& current,
                            const TaskBuildContext& context);

}  // namespace clearance::sequencer
