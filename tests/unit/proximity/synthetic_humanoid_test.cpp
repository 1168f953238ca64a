// A whole robot of the kind users bring (issue 8): the synthetic 30-link humanoid, every link a
// float32 STL tessellation of 2-5k triangles. Every body builds through the ordinary loaders,
// contains every mesh vertex, the automatic pair mode keeps a pair set, and one proximity cycle
// over it returns a converged, finite result for every exact pair.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "clearance/config/deployment.hpp"
#include "clearance/model/kinematics.hpp"
#include "clearance/proximity/proximity_setup.hpp"
#include "shared_data.hpp"
#include "synthetic_humanoid.hpp"

namespace {

using namespace clearance;

TEST(SyntheticHumanoid, EveryBodyBuildsAndOneCycleConverges) {
  const std::string dir = clearance::testing::makeTempDir("synthetic_humanoid");
  const clearance::testing::SyntheticHumanoid robot =
      clearance::testing::writeSyntheticHumanoid(dir);
  ASSERT_EQ(robot.links.size(), 30u);
  for (std::size_t i = 0; i < robot.links.size(); ++i) {
    EXPECT_GE(robot.triangles[i], 2000) << robot.links[i];
    EXPECT_LE(robot.triangles[i], 5000) << robot.links[i];
  }
  const auto start = std::chrono::steady_clock::now();
  const auto setup = proximity::buildProximitySetup(config::loadDeploymentConfig(
      clearance::testing::writeSyntheticHumanoidDeployment(dir, robot)));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto& bodies = setup.proximity->bodies();
  ASSERT_EQ(bodies.size(), 30u);
  EXPECT_EQ(setup.build_stats.built, 30);
  std::printf("synthetic humanoid: 30 bodies and the automatic pair set in %.1f s, %zu pairs\n",
              seconds, setup.proximity->pairs().pairs.size());

  // Containment: every mesh vertex is inside its body's STP-BV (its support in 500 directions
  // is at least every vertex's height, to rounding).
  std::vector<Eigen::Vector3d> directions;
  for (int i = 0; i < 500; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / 500, a = 2.399963229728653 * i;
    directions.emplace_back(std::sqrt(1 - z * z) * std::cos(a), std::sqrt(1 - z * z) * std::sin(a),
                            z);
  }
  for (const auto& body : bodies) {
    const model::BodyGeometry* geometry = nullptr;
    for (const auto& g : setup.robot.bodies)
      if (g.link == body.link) geometry = &g;
    ASSERT_NE(geometry, nullptr) << body.link;
    double worst = -1.0;
    geometry::SupportHint hint;
    for (const auto& n : directions) {
      const double h = n.dot(body.volume->support(n, hint));
      for (const auto& p : geometry->points)
        worst = std::max(worst, n.dot(p) - h);
    }
    EXPECT_LE(worst, 1e-9) << body.link << " has a vertex outside its STP-BV";
  }

  // The automatic mode dropped the always-touching and never-close pairs, and kept the rest.
  const std::size_t candidates = 30 * 29 / 2;
  EXPECT_GT(setup.proximity->pairs().pairs.size(), 50u);
  EXPECT_LT(setup.proximity->pairs().pairs.size(), candidates);

  // One cycle at the reference posture and one slightly off it: every exact pair converged.
  const auto& m = setup.robot.model;
  model::Data kinematics(m);
  proximity::ProximityData data(*setup.proximity);
  Eigen::VectorXd q = setup.referenceConfiguration();
  for (int cycle = 0; cycle < 2; ++cycle) {
    if (cycle == 1)
      for (const auto& j : m.joints)
        if (j.q_index >= 0 && j.type != model::JointType::Floating)
          q[j.q_index] = std::clamp(q[j.q_index] + 0.05, j.lower, j.upper);
    model::forwardKinematics(m, kinematics, q);
    proximity::computeProximity(*setup.proximity, m, kinematics, *setup.obstacles, data);
    EXPECT_GT(data.exact_queries, 0);
    for (const auto& r : data.self_pairs) {
      if (!r.exact) continue;
      EXPECT_TRUE(std::isfinite(r.distance));
      EXPECT_TRUE(r.gradient.allFinite());
      EXPECT_TRUE(r.status == geometry::DistanceStatus::Separated ||
                  r.status == geometry::DistanceStatus::Overlapping ||
                  r.status == geometry::DistanceStatus::DeepPenetration)
          << bodies[static_cast<std::size_t>(r.body_a)].link << " / "
          << bodies[static_cast<std::size_t>(r.body_b)].link << ": "
          << geometry::toString(r.status);
    }
  }
}

}  // namespace
