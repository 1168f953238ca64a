// The dds: and services: sections of the deployment file, and which domain a service joins.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "clearance/config/deployment.hpp"
#include "clearance/config/error.hpp"
#include "robots.hpp"
#include "shared_data.hpp"

namespace clearance {
namespace {

using config::ConfigError;

std::string robotSection() {
  return "robot:\n  urdf: " + testing::defaultHumanoid().urdf + "\n";
}

/// Writes deploy.yaml (and an empty qos.xml beside it) in a fresh folder; returns the yaml's path.
std::string writeDeployment(const std::string& yaml) {
  const std::string dir = testing::makeTempDir("dds");
  std::ofstream(dir + "/qos.xml") << "<dds/>\n";
  std::ofstream(dir + "/deploy.yaml") << yaml;
  return dir + "/deploy.yaml";
}

void expectRefused(const std::string& yaml, const std::vector<std::string>& fragments) {
  try {
    config::loadDeploymentConfig(writeDeployment(yaml));
    ADD_FAILURE() << "expected an error for:\n" << yaml;
  } catch (const ConfigError& e) {
    for (const auto& f : fragments)
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what() << " lacks " << f;
  }
}

/// Sets (or, with nullptr, unsets) CLEARANCE_DOMAIN_ID for the scope.
class DomainEnv {
 public:
  explicit DomainEnv(const char* value) {
    if (value)
      setenv("CLEARANCE_DOMAIN_ID", value, 1);
    else
      unsetenv("CLEARANCE_DOMAIN_ID");
  }
  ~DomainEnv() { unsetenv("CLEARANCE_DOMAIN_ID"); }
  DomainEnv(const DomainEnv&) = delete;
  DomainEnv& operator=(const DomainEnv&) = delete;
};

TEST(DdsSection, DefaultsWhenAbsent) {
  const auto config = config::loadDeploymentConfig(writeDeployment(robotSection()));
  EXPECT_EQ(config.dds.domain, 0);
  EXPECT_EQ(config.dds.qos_profiles, config::defaultQosProfilesPath());
  EXPECT_TRUE(std::filesystem::is_regular_file(config.dds.qos_profiles)) << config.dds.qos_profiles;
}

TEST(DdsSection, DomainAndProfilesRelativeToTheFile) {
  const std::string path =
      writeDeployment(robotSection() + "dds:\n  domain: 42\n  qos_profiles: qos.xml\n");
  const auto config = config::loadDeploymentConfig(path);
  EXPECT_EQ(config.dds.domain, 42);
  EXPECT_EQ(config.dds.qos_profiles, path.substr(0, path.rfind('/')) + "/qos.xml");
}

TEST(DdsSection, BadValuesAreRefusedByName) {
  const std::string robot = robotSection();
  expectRefused(robot + "dds:\n  domain: 233\n", {"deploy.yaml:4", "dds.domain", "[0, 232]"});
  expectRefused(robot + "dds:\n  domain: -1\n", {"dds.domain", "[0, 232]"});
  expectRefused(robot + "dds:\n  domain: 1.5\n", {"dds.domain", "expected an integer", "1.5"});
  expectRefused(robot + "dds:\n  qos_profiles: nowhere.xml\n",
                {"dds.qos_profiles", "nowhere.xml", "no such file"});
  expectRefused(robot + "dds:\n  domian: 3\n", {"dds.domian", "unknown key", "domain"});
  expectRefused(robot + "dds: 3\n", {"dds", "expected a mapping"});
  expectRefused(robot + "ddss:\n  domain: 3\n", {"ddss", "unknown key"});
}

TEST(EffectiveDomain, CommandLineThenEnvironmentThenFile) {
  config::DdsConfig dds;
  dds.domain = 7;
  {
    const DomainEnv env(nullptr);
    EXPECT_EQ(config::effectiveDomain(dds, std::nullopt), 7);
    EXPECT_EQ(config::effectiveDomain(dds, 9), 9);
  }
  {
    const DomainEnv env("12");
    EXPECT_EQ(config::effectiveDomain(dds, std::nullopt), 12);
    EXPECT_EQ(config::effectiveDomain(dds, 0), 0);
  }
  {
    // An empty variable counts as unset (`CLEARANCE_DOMAIN_ID= clearance ...`).
    const DomainEnv env("");
    EXPECT_EQ(config::effectiveDomain(dds, std::nullopt), 7);
  }
}

TEST(EffectiveDomain, OutOfRangeIsAConfigErrorNamingTheSource) {
  const config::DdsConfig dds;
  const auto message = [&](std::optional<int> cli) {
    try {
      config::effectiveDomain(dds, cli);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  {
    const DomainEnv env(nullptr);
    EXPECT_NE(message(233).find("--domain 233"), std::string::npos) << message(233);
    EXPECT_NE(message(-1).find("[0, 232]"), std::string::npos) << message(-1);
  }
  for (const char* bad : {"233", "-1", "abc", "12x", " 1", "1000"}) {
    const DomainEnv env(bad);
    EXPECT_NE(message(std::nullopt).find(std::string("CLEARANCE_DOMAIN_ID='") + bad + "'"),
              std::string::npos)
        << message(std::nullopt);
    // The command line still wins over a bad variable.
    EXPECT_EQ(config::effectiveDomain(dds, 5), 5);
  }
  config::DdsConfig built_in_code;
  built_in_code.domain = 300;
  const DomainEnv env(nullptr);
  EXPECT_THROW(config::effectiveDomain(built_in_code, std::nullopt), ConfigError);
}

TEST(ServicesSection, DefaultsAndValues) {
  auto config = config::loadDeploymentConfig(writeDeployment(robotSection()));
  for (const auto* s : {&config.services.robot_state, &config.services.proximity,
                        &config.services.controller, &config.services.sequencer}) {
    EXPECT_EQ(s->cpu, -1);
    EXPECT_EQ(s->priority, 0);
  }
  config = config::loadDeploymentConfig(
      writeDeployment(robotSection() +
                      "services:\n  robot_state: {cpu: 1, priority: 80}\n  proximity: {cpu: 2}\n"
                      "  controller: {cpu: 3, priority: 90}\n  sequencer: {priority: 10}\n"));
  EXPECT_EQ(config.services.robot_state.cpu, 1);
  EXPECT_EQ(config.services.robot_state.priority, 80);
  EXPECT_EQ(config.services.proximity.cpu, 2);
  EXPECT_EQ(config.services.proximity.priority, 0);
  EXPECT_EQ(config.services.controller.cpu, 3);
  EXPECT_EQ(config.services.controller.priority, 90);
  EXPECT_EQ(config.services.sequencer.cpu, -1);
  EXPECT_EQ(config.services.sequencer.priority, 10);
}

TEST(ServicesSection, BadValuesAreRefusedByName) {
  const std::string robot = robotSection();
  expectRefused(robot + "services:\n  controler: {cpu: 1}\n",
                {"deploy.yaml:4", "services.controler", "unknown key", "controller"});
  expectRefused(robot + "services:\n  controller: {core: 1}\n",
                {"services.controller.core", "unknown key", "cpu, priority"});
  expectRefused(robot + "services:\n  proximity: {cpu: -2}\n",
                {"services.proximity.cpu", "[-1, 1023]", "-2"});
  expectRefused(robot + "services:\n  proximity: {priority: 100}\n",
                {"services.proximity.priority", "[0, 99]"});
  expectRefused(robot + "services:\n  sequencer: {priority: high}\n",
                {"services.sequencer.priority", "expected an integer", "high"});
  expectRefused(robot + "services:\n  sequencer: 3\n",
                {"services.sequencer", "expected a mapping"});
}

// The shipped deployments keep loading with the new sections around.
TEST(DdsSection, ShippedDeploymentsLoad) {
  for (const char* name : {"humanoid.yaml", "jvrc1.yaml", "jvrc1-all.yaml"})
    EXPECT_NO_THROW(
        config::loadDeploymentConfig(testing::sourceDir() + "/config/deployments/" + name))
        << name;
}

}  // namespace
}  // namespace clearance
