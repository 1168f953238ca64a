#pragma once
// Everything a proximity service or tool builds at start from a deployment file: the robot, its
// collision bodies (cached), the pair set, the obstacles, and the engine's model.

#include <memory>

#include "clearance/proximity/config_types.hpp"
#include "clearance/proximity/proximity_engine.hpp"

namespace clearance::proximity {

/// Activation distance (m) of an obstacle whose description gives none: the paper's value for
/// its 25 cm ball.
inline constexpr double kDefaultObstacleActivation = 0.1;

struct ProximitySetup {
  DeploymentConfig config;
  model::RobotDescription robot;
  std::unique_ptr<ProximityModel> proximity;
  std::unique_ptr<ObstacleSet> obstacles;
  BodyBuildStats build_stats;

  /// The reference posture of config.robot.reference_posture (neutral elsewhere).
  Eigen::VectorXd referenceConfiguration() const;
};

/// Loads the robot, builds the bodies and the pair set, and adds the configured obstacles.
/// Throws ConfigError / ModelError naming what is wrong.
ProximitySetup buildProximitySetup(const DeploymentConfig& config);

}  // namespace clearance::proximity
