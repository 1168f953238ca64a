// The proximity cycle allocates nothing (real-time path), with obstacles in the world and
// attached to a link.

#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "clearance/model/kinematics.hpp"
#include "proximity_fixture.hpp"
#include "robots.hpp"

namespace clearance {
namespace {

TEST(ProximityAllocations, NoneInTheCycle) {
  const std::string yaml =
      "robot:\n  urdf: " + testing::defaultHumanoid().urdf +
      "\n  floating_base: true\nproximity:\n  cache: none\n  pairs:\n    mode: all\n"
      "  obstacles:\n    - {name: ball, shape: sphere, radius: 0.125, pose: [0.3, -0.3, 0.2]}\n"
      "    - {name: tray, shape: box, size: [0.2, 0.2, 0.02], frame: r_gripper_link, pose: [0, 0, "
      "0.1]}\n";
  auto setup = proximity::buildProximitySetup(
      clearance::config::loadDeploymentConfig(testing::writeDeployment(yaml, "alloc")));
  const auto& m = setup.robot.model;
  proximity::ProximityData data(*setup.proximity);
  model::Data kin(m);
  std::vector<Eigen::VectorXd> qs;
  for (int k = 0; k < 20; ++k)
    qs.push_back(model::randomConfiguration(m, 40 + k));
  int exact = 0;
  testing::AllocationScope scope;
  for (const auto& q : qs) {
    model::forwardKinematics(m, kin, q);
    proximity::computeProximity(*setup.proximity, m, kin, *setup.obstacles, data);
    exact += data.exact_queries;
  }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_GT(exact, 0);
  EXPECT_GT(data.obstacle_pair_count, 0);
}

}  // namespace
}  // namespace clearance
