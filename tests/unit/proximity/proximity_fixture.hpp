#pragma once
// Builds proximity setups for tests from deployment YAML written to a temporary folder.

#include <fstream>
#include <string>

#include "clearance/proximity/proximity_setup.hpp"
#include "shared_data.hpp"

namespace clearance::testing {

/// Writes `yaml` as deploy.yaml in a fresh temporary folder and returns its path.
inline std::string writeDeployment(const std::string& yaml, const std::string& tag) {
  const std::string dir = makeTempDir(tag);
  const std::string path = dir + "/deploy.yaml";
  std::ofstream(path) << yaml;
  return path;
}

/// The JVRC-1 robot section (floating or fixed base); empty when ../shared is absent.
inline std::string jvrcRobotSection(bool floating) {
  const auto dir = sharedFile("models/jvrc1");
  if (!dir) return "";
  return "robot:\n  urdf: " + *dir +
         "/urdf/jvrc1.urdf\n  package_paths:\n    jvrc_description: " + *dir +
         "\n  floating_base: " + (floating ? "true" : "false") + "\n";
}

}  // namespace clearance::testing
