#include "clearance/sequencer/task_factory.hpp"

#include <fnmatch.h>

#include <stdexcept>

#include "clearance/model/kinematics.hpp"

namespace clearance::sequencer {
namespace {

const config::ControlConfig& controlConfig(const TaskBuildContext& c) {
  return c.system->deployment().control;
}

}  // namespace

Eigen::Vector3d targetPoint(const TargetSpec& t, const Eigen::Vector3d& current,
                            const TaskBuildContext& c) {
  switch (t.kind) {
    case TargetSpec::Kind::Current:
    case TargetSpec::Kind::Reference:
      return current;
    case TargetSpec::Kind::Offset:
      return current + t.position;
    case TargetSpec::Kind::Absolute:
      return t.position;
    case TargetSpec::Kind::Frame:
      return c.kinematics->link_position[static_cast<std::size_t>(t.link)] + t.position;
    case TargetSpec::Kind::Obstacle: {
      const auto& set = *c.system->setup.obstacles;
      const int slot = set.find(t.name);
      if (slot < 0)
        throw std::invalid_argument("target: no obstacle '" + t.name + "' in the scene");
      const proximity::Obstacle& o = *set.slot(slot);
      Eigen::Isometry3d pose = o.pose;
      if (o.link >= 0) {
        Eigen::Isometry3d link = Eigen::Isometry3d::Identity();
        link.linear() = c.kinematics->link_rotation[static_cast<std::size_t>(o.link)];
        link.translation() = c.kinematics->link_position[static_cast<std::size_t>(o.link)];
        pose = link * pose;
      }
      return pose.translation() + t.position;
    }
  }
  return current;
}

void applyTarget(control::Task& task, const TargetSpec& target, const TaskBuildContext& c) {
  const bool point =
      target.kind != TargetSpec::Kind::Current && target.kind != TargetSpec::Kind::Reference;
  if ((target.rotation || target.turn) && !dynamic_cast<control::FrameTask*>(&task))
    throw std::invalid_argument(std::string("a ") + task.type() +
                                " target is a point: it has no rotation");
  if (auto* f = dynamic_cast<control::FrameTask*>(&task)) {
    const Eigen::Vector3d p = targetPoint(target, f->targetPosition(), c);
    Eigen::Matrix3d R = target.rotation ? *target.rotation : f->targetRotation();
    if (target.turn && target.turn->norm() > 0.0)
      R = Eigen::AngleAxisd(target.turn->norm(), target.turn->normalized()).toRotationMatrix() * R;
    f->setTarget(p, R);
  } else if (auto* m = dynamic_cast<control::CenterOfMassTask*>(&task)) {
    m->setTarget(targetPoint(target, m->targetPosition(), c));
  } else if (auto* g = dynamic_cast<control::GazeTask*>(&task)) {
    g->setTarget(targetPoint(target, g->target(), c));
  } else if (auto* p = dynamic_cast<control::PostureTask*>(&task)) {
    if (point) throw std::invalid_argument("a posture's target is current or reference");
    p->setTarget(target.kind == TargetSpec::Kind::Reference ? c.reference : *c.q);
  } else {
    throw std::invalid_argument(std::string("a ") + task.type() + " task has no target to move");
  }
}

namespace {

/// The pair keys a collision task covers: all, self or obstacles.
std::vector<char> pairFilter(const std::string& pairs, const PairLayout& layout) {
  std::vector<char> use(static_cast<std::size_t>(layout.capacity()), 0);
  for (int k = 0; k < layout.capacity(); ++k) {
    const bool obstacle = layout.isObstacleKey(static_cast<control::PairKey>(k));
    use[static_cast<std::size_t>(k)] =
        pairs == "all" || (pairs == "self" && !obstacle) || (pairs == "obstacles" && obstacle);
  }
  return use;
}

}  // namespace

std::unique_ptr<control::Task> buildTask(const TaskSpec& s, const TaskBuildContext& c) {
  const model::Model& m = c.system->model();
  const config::ControlConfig& cc = controlConfig(c);
  const double gain = s.gain.value_or(cc.lambda);
  if (s.type == "frame" || s.type == "position" || s.type == "orientation") {
    auto task = std::make_unique<control::FrameTask>(s.name, m, s.link, s.axes, gain, s.offset,
                                                     s.reference_link);
    control::TaskContext ctx;
    ctx.model = &m;
    ctx.kinematics = c.kinematics;
    ctx.q = c.q;
    task->update(ctx);  // current pose
    Eigen::Vector3d p = task->position();
    Eigen::Matrix3d R = task->rotation();
    if (s.reference_link >= 0) {
      // Current pose in the reference link's frame.
      const Eigen::Matrix3d& Rr =
          c.kinematics->link_rotation[static_cast<std::size_t>(s.reference_link)];
      const Eigen::Vector3d& pr =
          c.kinematics->link_position[static_cast<std::size_t>(s.reference_link)];
      p = Rr.transpose() * (p - pr);
      R = Rr.transpose() * R;
    }
    task->setTarget(p, R);
    // A target of rpy (or turn) alone keeps the current position (Kind::Current) but sets (or
    // turns) the rotation.
    if (s.target.kind != TargetSpec::Kind::Current || s.target.rotation || s.target.turn)
      applyTarget(*task, s.target, c);
    return task;
  }
  if (s.type == "com") {
    std::array<bool, 3> axes = {s.axes[0], s.axes[1], s.axes[2]};
    auto task = std::make_unique<control::CenterOfMassTask>(s.name, m, axes, gain);
    task->setTarget(model::centerOfMass(m, *c.kinematics));
    if (s.target.kind != TargetSpec::Kind::Current) applyTarget(*task, s.target, c);
    return task;
  }
  if (s.type == "posture") {
    return std::make_unique<control::PostureTask>(
        s.name, m, s.joints, gain,
        s.target.kind == TargetSpec::Kind::Current ? Eigen::VectorXd(*c.q) : c.reference);
  }
  if (s.type == "gaze") {
    auto task = std::make_unique<control::GazeTask>(s.name, m, s.link, s.axis, gain);
    task->setTarget(targetPoint(s.target, Eigen::Vector3d::Zero(), c));
    return task;
  }
  if (s.type == "joint_limits")
    return std::make_unique<control::JointLimitTask>(s.name, m, s.gain.value_or(cc.kappa),
                                                     s.margin.value_or(cc.joint_limit_margin),
                                                     cc.max_acceleration);
  if (s.type == "collision" && c.hqp) {
    control::VelocityDamperTask::Settings settings;
    settings.rows = std::min(cc.damper_rows, cc.max_rows);
    settings.damping = cc.damper_damping;
    settings.security = cc.damper_security;
    settings.influence = cc.damper_influence;
    const PairLayout& layout = c.system->layout;
    if (!cc.damper_overrides.empty()) {
      const auto n = static_cast<std::size_t>(layout.capacity());
      settings.damping_by_key.assign(n, settings.damping);
      settings.security_by_key.assign(n, settings.security);
      settings.influence_by_key.assign(n, settings.influence);
      // Obstacle pairs match the names of the obstacles present when the task is built.
      for (int k = 0; k < layout.capacity(); ++k) {
        const auto names = c.system->pairNames(static_cast<control::PairKey>(k));
        for (const auto& o : cc.damper_overrides) {
          const auto match = [](const std::string& glob, const std::string& name) {
            return fnmatch(glob.c_str(), name.c_str(), 0) == 0;
          };
          const bool hit =
              (match(o.pair.first, names.first) && match(o.pair.second, names.second)) ||
              (match(o.pair.first, names.second) && match(o.pair.second, names.first));
          if (!hit) continue;
          const auto key = static_cast<std::size_t>(k);
          if (o.damping) settings.damping_by_key[key] = *o.damping;
          if (o.security) settings.security_by_key[key] = *o.security;
          if (o.influence) settings.influence_by_key[key] = *o.influence;
        }
      }
    }
    auto task =
        std::make_unique<control::VelocityDamperTask>(s.name, m.nv, layout.capacity(), settings);
    task->setPairFilter(pairFilter(s.pairs, layout));
    return task;
  }
  if (s.type == "collision") {
    control::CollisionTask::Settings settings;
    settings.form = s.form;
    settings.rows = s.rows.value_or(cc.collision_rows);
    settings.gain = s.gain.value_or(cc.collision_gain);
    settings.max_acceleration = cc.max_acceleration;
    const PairLayout& layout = c.system->layout;
    if (!s.weights.empty()) {
      settings.weights.assign(static_cast<std::size_t>(layout.capacity()), 1.0);
      for (const auto& [pair, w] : s.weights) {
        const int k = c.system->selfPair(pair.body_a, pair.body_b);
        if (k >= 0) settings.weights[layout.selfKey(k)] = w;
      }
    }
    auto task = std::make_unique<control::CollisionTask>(s.name, m.nv, layout.capacity(), settings);
    task->setPairFilter(pairFilter(s.pairs, layout));
    return task;
  }
  if (s.type == "distance") {
    const PairRef& p = *s.pair;
    const int pair = c.system->selfPair(p.body_a, p.body_b);
    if (pair < 0)
      throw std::invalid_argument("distance task '" + s.name + "': pair " + p.label +
                                  " is not checked");
    return std::make_unique<control::DistanceTask>(s.name, m.nv, c.system->layout.selfKey(pair),
                                                   s.distance_target, gain);
  }
  throw std::invalid_argument("unknown task type '" + s.type + "'");
}

}  // namespace clearance::sequencer
