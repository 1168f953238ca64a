#pragma once
// The options every robot-loading verb shares: --urdf FILE [--package-path NAME=DIR]...
// [--floating-base], and JSON helpers for Eigen values.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "clearance/model/urdf_loader.hpp"
#include "cli.hpp"

namespace clearance::cli {

/// Option names to pass to Args for the robot-loading options.
inline const std::vector<std::string> kRobotFlags = {"floating-base"};
inline const std::vector<std::string> kRobotValued = {"urdf", "package-path", "config"};

/// Loads the robot named by --urdf with the package paths and floating-base flag given, or the
/// `robot:` section of the deployment file --config (its URDF, package paths, floating base).
/// Prints the loader's warnings on stderr.
model::RobotDescription loadRobotFromArgs(const Args& args, bool load_geometry);

nlohmann::json toJson(const Eigen::Vector3d& v);
/// A finite number, or null for an infinite bound.
nlohmann::json boundToJson(double value);

}  // namespace clearance::cli
