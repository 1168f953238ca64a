#include "clearance/sequencer/system.hpp"

#include <cmath>

#include "clearance/config/error.hpp"

namespace clearance::sequencer {

control::ControllerSettings controllerSettings(const config::ControlConfig& c) {
  control::ControllerSettings s;
  s.dt = 1.0 / c.rate_hz;
  s.mu = c.mu;
  s.max_acceleration = c.max_acceleration;
  s.staleness_states = c.staleness_states;
  s.stop_ramp = c.stop_ramp;
  s.max_levels = c.max_levels;
  s.max_rows = c.max_rows;
  s.velocity_limit_scale = c.velocity_limit_scale;
  s.transition = c.transition == "plain"   ? control::Transition::Plain
                 : c.transition == "joint" ? control::Transition::Joint
                                           : control::Transition::Task;
  s.damping.threshold = c.damping_threshold;
  s.damping.damping = c.damping;
  s.trust_radius = c.trust_radius;
  s.goal_damping = c.goal_damping;
  s.goal_step_memory = c.goal_step_memory;
  s.solver = c.solver == "hqp" ? control::SolverKind::Hqp : control::SolverKind::Projection;
  s.hqp_max_iterations = c.hqp_max_iterations;
  s.acceleration_bounds = c.acceleration_bounds;
  s.position_bound_gain = c.position_bound_gain;
  s.joint_clamping = c.joint_clamping;
  s.clamp_deceleration = c.clamp_deceleration;
  return s;
}

SampleBuffer::SampleBuffer(const PairLayout& layout)
    : layout_(layout), samples_(static_cast<std::size_t>(layout.capacity())) {}

control::ProximityInput SampleBuffer::fill(const proximity::ProximityData& data,
                                           std::uint64_t state_seq,
                                           std::int64_t stamp_ns) noexcept {
  int n = 0;
  const auto add = [&](control::PairKey key, const proximity::PairResult& r) {
    control::DistanceSample& s = samples_[static_cast<std::size_t>(n++)];
    s.pair = key;
    s.distance = r.distance;
    s.activation = r.activation_distance;
    s.exact = r.exact;
    s.gradient = r.gradient.size() > 0 ? r.gradient.data() : nullptr;
  };
  for (std::size_t k = 0; k < data.self_pairs.size(); ++k)
    add(layout_.selfKey(static_cast<int>(k)), data.self_pairs[k]);
  for (int i = 0; i < data.obstacle_pair_count; ++i) {
    const proximity::PairResult& r = data.obstacle_pairs[static_cast<std::size_t>(i)];
    add(layout_.obstacleKey(r.obstacle, r.body_a), r);
  }
  control::ProximityInput input;
  input.state_seq = state_seq;
  input.stamp_ns = stamp_ns;
  input.samples = samples_.data();
  input.count = n;
  input.valid = true;
  return input;
}

System::System(const config::DeploymentConfig& deployment)
    : setup(proximity::buildProximitySetup(deployment)),
      controller_settings(controllerSettings(deployment.control)) {
  layout.self_pairs = static_cast<int>(setup.proximity->pairs().pairs.size());
  layout.bodies = static_cast<int>(setup.proximity->bodies().size());
  layout.max_obstacles = setup.proximity->maxObstacles();
  const model::Model& m = model();
  for (const auto& [role, link] : deployment.robot.frames)
    if (m.linkIndex(link) < 0)
      throw config::ConfigError(deployment.path + ": robot.frames." + role + ": no link '" + link +
                                "' in " + setup.robot.urdf_path);
  if (deployment.control.damper_influence > deployment.proximity.monitoring_distance)
    throw config::ConfigError(
        deployment.path + ": control.damper_influence " +
        std::to_string(deployment.control.damper_influence) +
        " m: expected at most proximity.monitoring_distance = " +
        std::to_string(deployment.proximity.monitoring_distance) +
        " m (pairs farther than that are culled, and a damper needs them exact)");
  double vmax = 0.0;
  for (const model::Joint& j : m.joints)
    if (j.v_index >= 0 && j.type != model::JointType::Floating && std::isfinite(j.velocity_limit))
      vmax = std::max(vmax, j.velocity_limit * controller_settings.velocity_limit_scale);
  if (vmax / controller_settings.max_acceleration > controller_settings.stop_ramp)
    notes.push_back("control.stop_ramp " + std::to_string(controller_settings.stop_ramp) +
                    " s cannot shed the largest joint velocity " + std::to_string(vmax) +
                    " rad/s at max_acceleration; the ramp lengthens to " +
                    std::to_string(vmax / controller_settings.max_acceleration) + " s");
}

int System::resolveFrame(const std::string& name) const {
  const auto it = deployment().robot.frames.find(name);
  return model().linkIndex(it != deployment().robot.frames.end() ? it->second : name);
}

int System::resolveBody(const std::string& name) const {
  const int link = resolveFrame(name);
  if (link < 0) return -1;
  return setup.proximity->bodyIndex(model().links[static_cast<std::size_t>(link)].name);
}

int System::selfPair(int a, int b) const {
  const auto& pairs = setup.proximity->pairs().pairs;
  for (std::size_t k = 0; k < pairs.size(); ++k)
    if ((pairs[k].a == a && pairs[k].b == b) || (pairs[k].a == b && pairs[k].b == a))
      return static_cast<int>(k);
  return -1;
}

std::pair<std::string, std::string> System::pairNames(control::PairKey key) const {
  const auto& bodies = setup.proximity->bodies();
  if (!layout.isObstacleKey(key)) {
    const auto& p = setup.proximity->pairs().pairs[key];
    return {bodies[static_cast<std::size_t>(p.a)].link, bodies[static_cast<std::size_t>(p.b)].link};
  }
  const int rest = static_cast<int>(key) - layout.self_pairs;
  const int slot = rest / layout.bodies, body = rest % layout.bodies;
  const proximity::Obstacle* o = setup.obstacles->slot(slot);
  return {bodies[static_cast<std::size_t>(body)].link,
          o ? o->name : "obstacle" + std::to_string(slot)};
}

std::string System::pairName(control::PairKey key) const {
  const auto names = pairNames(key);
  return names.first + " / " + names.second;
}

std::string System::roleList() const {
  std::string list;
  for (const auto& [role, link] : deployment().robot.frames)
    list += (list.empty() ? "" : ", ") + role;
  return list.empty() ? "(none: robot.frames is empty)" : list;
}

}  // namespace clearance::sequencer
