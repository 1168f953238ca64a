#include "clearance/sequencer/stack_editor.hpp"

#include <stdexcept>

namespace clearance::sequencer {

StackEditor::StackEditor(const System& system, control::Controller& controller, bool no_avoidance)
    : system_(system), controller_(controller), no_avoidance_(no_avoidance) {}

bool StackEditor::editsStack(const Action& a) {
  switch (a.kind) {
    case Action::Kind::Push:
    case Action::Kind::Remove:
    case Action::Kind::Update:
    case Action::Kind::MoveTarget:
    case Action::Kind::SetLevel:
    case Action::Kind::Walk:
      return true;
    default:
      return false;
  }
}

std::string StackEditor::apply(const Action& a, double t, const Eigen::VectorXd& q,
                               const model::Data& kinematics) {
  TaskBuildContext build;
  build.system = &system_;
  build.kinematics = &kinematics;
  build.q = &q;
  build.reference = system_.setup.referenceConfiguration();
  const int max_levels = controller_.settings().max_levels;
  const bool hqp = controller_.settings().solver == control::SolverKind::Hqp;
  build.hqp = hqp;
  const auto checkLevel = [&](int level) {
    if (level < 0 || level >= max_levels)
      throw std::invalid_argument(
          "level " + std::to_string(level) + " is beyond the maximum: " +
          "expected 0 <= level < control.max_levels = " + std::to_string(max_levels));
  };
  const auto checkGain = [](const std::optional<double>& gain) {
    if (gain && !(*gain > 0))
      throw std::invalid_argument("gain " + std::to_string(*gain) + ": expected > 0");
  };
  switch (a.kind) {
    case Action::Kind::Push: {
      if (no_avoidance_ && a.task.type == "collision") return {};
      // The hierarchical QP bounds the joints at its top level instead of gradient projection.
      if (hqp && a.task.type == "joint_limits") return {};
      checkLevel(a.task.level);
      checkGain(a.task.gain);
      if (controller_.find(a.task.name))
        throw std::invalid_argument("a task named '" + a.task.name + "' is in the stack");
      // Built before the stack is touched: a spec that cannot be built changes nothing.
      auto task = buildTask(a.task, build);
      controller_.push(std::move(task), a.task.level);
      return "push " + a.task.name;
    }
    case Action::Kind::Remove:
      if (!controller_.find(a.name)) {
        if (no_avoidance_ || hqp) return {};
        throw std::invalid_argument("no task '" + a.name + "' in the stack");
      }
      if (walk_ && (a.name == walk_->leftTask() || a.name == walk_->rightTask() ||
                    a.name == walk_->comTask()))
        walk_.reset();  // the walk drives that task's targets
      controller_.remove(a.name);
      return "remove " + a.name;
    case Action::Kind::Update:
    case Action::Kind::MoveTarget: {
      control::Task* task = controller_.find(a.name);
      if (!task) throw std::invalid_argument("no task '" + a.name + "' in the stack");
      checkGain(a.gain);
      if (a.target) applyTarget(*task, *a.target, build);  // throws before any change
      if (a.gain) task->setGain(*a.gain);
      controller_.notifyUpdate(a.name);
      return (a.kind == Action::Kind::Update ? "update " : "move target ") + a.name;
    }
    case Action::Kind::SetLevel:
      checkLevel(a.level);
      if (!controller_.setLevel(a.name, a.level))
        throw std::invalid_argument("no task '" + a.name + "' in the stack");
      return "reorder " + a.name;
    case Action::Kind::Walk: {
      auto* left = dynamic_cast<control::FrameTask*>(controller_.find(a.walk.left_foot));
      auto* right = dynamic_cast<control::FrameTask*>(controller_.find(a.walk.right_foot));
      auto* com = dynamic_cast<control::CenterOfMassTask*>(controller_.find(a.walk.com));
      if (!left || !right || !com)
        throw std::invalid_argument("walk: needs frame tasks '" + a.walk.left_foot + "', '" +
                                    a.walk.right_foot + "' and a com task '" + a.walk.com +
                                    "' in the stack");
      walk_ = std::make_unique<WalkPattern>(a.walk, t, *left, *right, *com);
      return {};
    }
    default:
      throw std::invalid_argument("not a stack action");
  }
}

void StackEditor::update(double t) noexcept {
  // The share of its stack's motion that the controller sent in its last step: its uniform
  // velocity scaling, none while it ramps to rest or holds (a fault). The pattern waits for the
  // robot rather than running on and resuming ahead of it.
  if (walk_) walk_->update(t, controller_.report().motion_share);
}

std::vector<control::PairKey> StackEditor::exactPairs() const {
  std::vector<control::PairKey> keys;
  for (int i = 0; i < controller_.taskCount(); ++i)
    if (const auto* d = dynamic_cast<const control::DistanceTask*>(&controller_.task(i)))
      keys.push_back(d->pair());
  return keys;
}

}  // namespace clearance::sequencer
