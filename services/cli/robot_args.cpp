#include "robot_args.hpp"

#include "clearance/proximity/config_types.hpp"

#include <cmath>
#include <iostream>

namespace clearance::cli {

model::RobotDescription loadRobotFromArgs(const Args& args, bool load_geometry) {
  model::LoadOptions options;
  std::string urdf;
  if (const auto config = args.get("config")) {
    if (args.get("urdf")) throw UsageError("give --urdf or --config, not both");
    const proximity::DeploymentConfig deployment = clearance::config::loadDeploymentConfig(*config);
    urdf = deployment.robot.urdf;
    for (const auto& [name, dir] : deployment.robot.package_paths)
      options.package_paths.add(name, dir);
    options.floating_base = deployment.robot.floating_base;
  } else {
    urdf = args.require("urdf");
  }
  for (const auto& spec : args.all("package-path"))
    options.package_paths.addSpec(spec);
  options.floating_base = options.floating_base || args.flag("floating-base");
  options.load_geometry = load_geometry;
  model::RobotDescription robot = model::loadUrdf(urdf, options);
  for (const auto& w : robot.warnings)
    std::cerr << "warning: " << w << "\n";
  return robot;
}

nlohmann::json toJson(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

nlohmann::json boundToJson(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

}  // namespace clearance::cli
