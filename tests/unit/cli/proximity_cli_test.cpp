// The command-line contract of `clearance pairs` and `clearance proximity`, through the real
// binary ($CLEARANCE_CLI), checked against the library on the same deployment.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "clearance/model/kinematics.hpp"
#include "clearance/proximity/proximity_setup.hpp"
#include "shared_data.hpp"

namespace clearance {
namespace {

using nlohmann::json;

std::string humanoidDeployment() {
  return testing::sourceDir() + "/config/deployments/humanoid.yaml";
}

json runJson(const std::string& args) {
  const auto r = testing::runCommand(testing::cliPath() + " " + args);
  EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.output;
  return json::parse(r.output);
}

TEST(PairsCli, ListsCheckedAndExcludedPairsWithReasons) {
  const json out = runJson("pairs --config " + humanoidDeployment() + " --json");
  const auto setup =
      proximity::buildProximitySetup(clearance::config::loadDeploymentConfig(humanoidDeployment()));
  const auto& pm = *setup.proximity;
  ASSERT_EQ(out.at("pairs").size(), pm.pairs().pairs.size());
  EXPECT_EQ(out.at("count").get<size_t>(), pm.pairs().pairs.size());
  ASSERT_EQ(out.at("excluded").size(), pm.pairs().excluded.size());
  for (const auto& e : out.at("excluded")) {
    EXPECT_FALSE(e.at("reason").get<std::string>().empty());
    EXPECT_GE(pm.bodyIndex(e.at("a").get<std::string>()), 0);
  }
  const size_t n = pm.bodies().size();
  EXPECT_EQ(out.at("pairs").size() + out.at("excluded").size(), n * (n - 1) / 2);
  EXPECT_TRUE(out.at("in_contact_at_reference").is_array());
  EXPECT_EQ(out.at("bodies").size(), n);
}

TEST(ProximityCli, EveryPairHasTheContractKeysAndMatchesTheLibrary) {
  const auto setup =
      proximity::buildProximitySetup(clearance::config::loadDeploymentConfig(humanoidDeployment()));
  const auto& m = setup.robot.model;
  const Eigen::VectorXd q = model::randomConfiguration(m, 5);
  std::string q_text;
  for (int i = 0; i < q.size(); ++i)
    q_text += (i ? "," : "") + std::to_string(q[i]);
  const json out =
      runJson("proximity --config " + humanoidDeployment() + " --q \"" + q_text + "\" --json");
  EXPECT_EQ(out.at("nv").get<int>(), m.nv);
  const size_t obstacle_pairs =
      static_cast<size_t>(setup.obstacles->size()) * setup.proximity->bodies().size();
  ASSERT_EQ(out.at("pairs").size(), setup.proximity->pairs().pairs.size() + obstacle_pairs);
  int exact = 0, far = 0;
  for (const auto& p : out.at("pairs")) {
    for (const char* key :
         {"a", "b", "distance", "point_a", "point_b", "normal", "gradient", "exact"})
      ASSERT_TRUE(p.contains(key)) << key;
    ASSERT_EQ(p.at("gradient").size(), static_cast<size_t>(m.nv));
    if (p.at("exact").get<bool>()) {
      ++exact;
      const Eigen::Vector3d a(p["point_a"][0], p["point_a"][1], p["point_a"][2]);
      const Eigen::Vector3d b(p["point_b"][0], p["point_b"][1], p["point_b"][2]);
      const Eigen::Vector3d n(p["normal"][0], p["normal"][1], p["normal"][2]);
      EXPECT_NEAR(n.norm(), 1.0, 1e-9);
      EXPECT_LT((a - b - p["distance"].get<double>() * n).norm(), 1e-6);
    } else {
      ++far;
      EXPECT_TRUE(p.at("point_a").is_null());
      EXPECT_EQ(p.at("status").get<std::string>(), "far");
      EXPECT_GT(p.at("distance").get<double>(), setup.config.proximity.monitoring_distance - 1e-9);
    }
  }
  EXPECT_GT(exact, 0);
  EXPECT_GT(far, 0);
  EXPECT_EQ(out.at("exact_queries").get<int>(), exact);
}

TEST(ProximityCli, BadInputExitsWithTwoAndSaysWhat) {
  const auto bad_q = testing::runCommand(
      testing::cliPath() + " proximity --config " + humanoidDeployment() + " --q \"1,2,3\" --json",
      /*merge_stderr=*/true);
  EXPECT_EQ(bad_q.exit_code, 2);
  EXPECT_NE(bad_q.output.find("expected nq"), std::string::npos) << bad_q.output;
  const std::string dir = testing::makeTempDir("bad-pairs");
  const auto missing = testing::runCommand(
      testing::cliPath() + " pairs --config " + dir + "/none.yaml --json", true);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("none.yaml"), std::string::npos) << missing.output;
}

}  // namespace
}  // namespace clearance
