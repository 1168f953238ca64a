#include "clearance/proximity/proximity_setup.hpp"

#include "clearance/proximity/error.hpp"

namespace clearance::proximity {

ProximitySetup buildProximitySetup(const DeploymentConfig& config) {
  ProximitySetup setup;
  setup.config = config;
  model::LoadOptions options;
  for (const auto& [name, dir] : config.robot.package_paths)
    options.package_paths.add(name, dir);
  options.floating_base = config.robot.floating_base;
  setup.robot = model::loadUrdf(config.robot.urdf, options);
  const model::Model& m = setup.robot.model;
  for (const auto& [joint, value] : config.robot.reference_posture) {
    const int j = m.jointIndex(joint);
    if (j < 0 || m.joints[j].q_index < 0 || m.joints[j].type == model::JointType::Floating)
      throw ConfigError(config.path + ": robot.reference_posture." + joint +
                        ": no actuated joint of that name");
    // The robot starts there in `sim`, and the posture task pulls toward it: a value outside
    // the limits would drive the joint into its stop.
    const model::Joint& jj = m.joints[static_cast<std::size_t>(j)];
    if (value < jj.lower || value > jj.upper)
      throw ConfigError(config.path + ": robot.reference_posture." + joint + ": " +
                        std::to_string(value) + " is outside the joint's limits [" +
                        std::to_string(jj.lower) + ", " + std::to_string(jj.upper) + "]");
  }

  const ProximityConfig& pc = config.proximity;
  std::vector<CollisionBody> bodies;
  try {
    bodies = buildCollisionBodies(setup.robot, pc, &setup.build_stats);
  } catch (const ConfigError& e) {
    throw ConfigError(config.path + ": " + e.what());
  }
  PairSet pairs;
  try {
    pairs = buildPairSet(m, bodies, pc);
  } catch (const ConfigError& e) {
    throw ConfigError(config.path + ": " + e.what());
  }
  ProximitySettings settings;
  settings.monitoring_distance = pc.monitoring_distance;
  setup.proximity = std::make_unique<ProximityModel>(std::move(bodies), std::move(pairs), m.nv,
                                                     pc.max_obstacles, settings);
  setup.obstacles = std::make_unique<ObstacleSet>(pc.max_obstacles);
  for (const auto& o : pc.obstacles)
    setup.obstacles->add(makeObstacle(o, m, 0.1));
  return setup;
}

Eigen::VectorXd ProximitySetup::referenceConfiguration() const {
  const model::Model& m = robot.model;
  Eigen::VectorXd q = m.neutralConfiguration();
  for (const auto& [joint, value] : config.robot.reference_posture)
    q[m.joints[m.jointIndex(joint)].q_index] = value;
  return q;
}

}  // namespace clearance::proximity
