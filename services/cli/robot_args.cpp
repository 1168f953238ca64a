#include "robot_args.hpp"

#include <cmath>
#include <iostream>

namespace clearance::cli {

model::RobotDescription loadRobotFromArgs(const Args& args, bool load_geometry) {
  model::LoadOptions options;
  for (const auto& spec : args.all("package-path"))
    options.package_paths.addSpec(spec);
  options.floating_base = args.flag("floating-base");
  options.load_geometry = load_geometry;
  model::RobotDescription robot = model::loadUrdf(args.require("urdf"), options);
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
