#pragma once
// The real robots of ../shared/models (and the default humanoid shipped in config/), as tests
// load them.

#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "shared_data.hpp"

namespace clearance::testing {

struct TestRobot {
  std::string name;
  std::string urdf;          ///< absolute path
  std::string package_name;  ///< the package its mesh URIs name ("" when none)
  std::string package_dir;   ///< absolute path of that package
  /// "--package-path NAME=DIR" for the CLI (empty when no package).
  std::string cliPackageOption() const {
    return package_name.empty() ? "" : " --package-path " + package_name + "=" + package_dir;
  }
};

inline TestRobot defaultHumanoid() {
  return {"humanoid", sourceDir() + "/config/robots/humanoid/humanoid.urdf", "", ""};
}

/// A shared robot by name (jvrc1, talos, panda, ur5); nullopt when ../shared is absent.
inline std::optional<TestRobot> sharedRobot(const std::string& name) {
  struct Entry {
    const char *name, *urdf, *package, *package_dir;
  };
  static const Entry kEntries[] = {
      {"jvrc1", "models/jvrc1/urdf/jvrc1.urdf", "jvrc_description", "models/jvrc1"},
      {"talos", "models/talos/robots/talos_data/robots/talos_reduced.urdf", "example-robot-data",
       "models/talos"},
      {"panda", "models/panda/robots/panda_description/urdf/panda.urdf", "example-robot-data",
       "models/panda"},
      {"ur5", "models/ur5/robots/ur_description/urdf/ur5_robot.urdf", "example-robot-data",
       "models/ur5"},
  };
  for (const auto& e : kEntries) {
    if (name != e.name) continue;
    auto urdf = sharedFile(e.urdf);
    auto dir = sharedFile(e.package_dir);
    if (!urdf || !dir) return std::nullopt;
    return TestRobot{e.name, *urdf, e.package, *dir};
  }
  return std::nullopt;
}

/// "humanoid" (the default robot, always there) or a shared robot by name.
inline std::optional<TestRobot> testRobot(const std::string& name) {
  if (name == "humanoid") return defaultHumanoid();
  return sharedRobot(name);
}

/// A test parameterised by robot name; skips, saying why, when the robot is absent. Override
/// `lookup` for robots of the test's own.
class RobotParamTest : public ::testing::TestWithParam<std::string> {
 protected:
  virtual std::optional<TestRobot> lookup(const std::string& name) { return testRobot(name); }
  void SetUp() override {
    robot_ = lookup(GetParam());
    if (!robot_)
      GTEST_SKIP() << "model '" << GetParam()
                   << "' not found: set CLEARANCE_SHARED to the shared/ folder";
  }
  std::optional<TestRobot> robot_;
};

inline std::vector<std::string> sharedRobotNames() {
  return {"jvrc1", "talos", "panda", "ur5"};
}

}  // namespace clearance::testing
