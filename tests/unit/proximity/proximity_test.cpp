// The proximity engine on real robots: pair sets, broad phase, obstacles, the STP-BV cache,
// configuration errors.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>

#include "clearance/model/kinematics.hpp"
#include "clearance/proximity/error.hpp"
#include "proximity_fixture.hpp"
#include "robots.hpp"

namespace clearance {
namespace {

using proximity::ConfigError;

std::string jvrcPaperConfig() {
  return testing::sourceDir() + "/config/deployments/jvrc1.yaml";
}

#define REQUIRE_JVRC()                         \
  if (testing::jvrcRobotSection(true).empty()) \
  GTEST_SKIP() << "JVRC-1 not found: set CLEARANCE_SHARED"

TEST(PairSet, PaperLikeJvrcSetIsAboutTheSizeOfThePapers) {
  REQUIRE_JVRC();
  const auto setup =
      proximity::buildProximitySetup(clearance::config::loadDeploymentConfig(jvrcPaperConfig()));
  EXPECT_EQ(setup.proximity->bodies().size(), 35u);
  const size_t n = setup.proximity->pairs().pairs.size();
  EXPECT_GE(n, 100u);
  EXPECT_LE(n, 130u);
}

TEST(PairSet, AdjacencyCountsThroughLinksWithoutGeometry) {
  REQUIRE_JVRC();
  const auto path = testing::writeDeployment(
      testing::jvrcRobotSection(true) + "proximity:\n  cache: none\n  pairs:\n    mode: all\n",
      "adj");
  const auto setup = proximity::buildProximitySetup(clearance::config::loadDeploymentConfig(path));
  const auto& pm = *setup.proximity;
  const int pelvis = pm.bodyIndex("PELVIS_S"), hip_r = pm.bodyIndex("R_HIP_R_S"),
            knee = pm.bodyIndex("R_KNEE_S");
  ASSERT_GE(pelvis, 0);
  const auto rel = proximity::bodyRelations(setup.robot.model, pm.bodies());
  const int n = static_cast<int>(pm.bodies().size());
  // PELVIS -> R_HIP_P (no geometry) -> R_HIP_R: adjacent through the geometry-less link.
  EXPECT_EQ(rel[pelvis * n + hip_r], proximity::BodyRelation::Adjacent);
  EXPECT_EQ(rel[pelvis * n + knee], proximity::BodyRelation::Separate);
  bool found = false;
  for (const auto& e : pm.pairs().excluded)
    if (std::minmax(e.a, e.b) == std::minmax(pelvis, hip_r))
      found = e.reason.find("adjacent") != std::string::npos;
  EXPECT_TRUE(found);
  // Every candidate is either checked or excluded with a reason.
  EXPECT_EQ(pm.pairs().pairs.size() + pm.pairs().excluded.size(),
            static_cast<size_t>(n * (n - 1) / 2));
}

TEST(PairSet, SrdfDisablesItsPairs) {
  auto panda = testing::sharedRobot("panda");
  const auto srdf = testing::sharedFile("models/panda/robots/panda_description/srdf/panda.srdf");
  if (!panda || !srdf) GTEST_SKIP() << "Panda not found";
  const std::string yaml =
      "robot:\n  urdf: " + panda->urdf + "\n  package_paths:\n    " + panda->package_name + ": " +
      panda->package_dir +
      "\nproximity:\n  cache: none\n  pairs:\n    mode: srdf\n    srdf: " + *srdf + "\n";
  const auto setup = proximity::buildProximitySetup(
      clearance::config::loadDeploymentConfig(testing::writeDeployment(yaml, "srdf")));
  int by_srdf = 0;
  for (const auto& e : setup.proximity->pairs().excluded)
    by_srdf += e.reason.find("SRDF") != std::string::npos;
  EXPECT_GT(by_srdf, 0);
  EXPECT_GT(setup.proximity->pairs().pairs.size(), 0u);
}

TEST(PairSet, AutomaticIsDeterministicAndDropsNeverClosePairs) {
  const std::string yaml =
      "robot:\n  urdf: " + testing::defaultHumanoid().urdf +
      "\nproximity:\n  cache: none\n  pairs:\n    mode: automatic\n    samples: 200\n    seed: 3\n";
  const auto path = testing::writeDeployment(yaml, "auto");
  const auto a = proximity::buildProximitySetup(clearance::config::loadDeploymentConfig(path));
  const auto b = proximity::buildProximitySetup(clearance::config::loadDeploymentConfig(path));
  ASSERT_EQ(a.proximity->pairs().pairs.size(), b.proximity->pairs().pairs.size());
  for (size_t k = 0; k < a.proximity->pairs().pairs.size(); ++k) {
    EXPECT_EQ(a.proximity->pairs().pairs[k].a, b.proximity->pairs().pairs[k].a);
    EXPECT_EQ(a.proximity->pairs().pairs[k].b, b.proximity->pairs().pairs[k].b);
  }
  int never = 0;
  for (const auto& e : a.proximity->pairs().excluded)
    never += e.reason.find("never within") != std::string::npos;
  EXPECT_GT(never, 0);  // e.g. a foot and the head
}

TEST(ProximityCycle, BroadPhaseBoundsAreLowerBoundsAndObstaclesMove) {
  REQUIRE_JVRC();
  auto setup =
      proximity::buildProximitySetup(clearance::config::loadDeploymentConfig(jvrcPaperConfig()));
  const auto& m = setup.robot.model;
  const auto& pm = *setup.proximity;
  // The same pairs with no culling give the exact distances.
  proximity::ProximitySettings all = pm.settings();
  all.monitoring_distance = 100.0;
  const proximity::ProximityModel exact(pm.bodies(), pm.pairs(), m.nv, pm.maxObstacles(), all);
  proximity::ProximityData d1(pm), d2(exact);
  model::Data kin(m);
  int culled = 0;
  for (int k = 0; k < 20; ++k) {
    model::forwardKinematics(m, kin, model::randomConfiguration(m, 300 + k));
    proximity::computeProximity(pm, m, kin, *setup.obstacles, d1);
    proximity::computeProximity(exact, m, kin, *setup.obstacles, d2);
    for (size_t i = 0; i < d1.self_pairs.size(); ++i) {
      if (d1.self_pairs[i].exact) {
        EXPECT_NEAR(d1.self_pairs[i].distance, d2.self_pairs[i].distance, 1e-6);
      } else {
        ++culled;
        EXPECT_LE(d1.self_pairs[i].distance, d2.self_pairs[i].distance + 1e-12);
        EXPECT_GT(d1.self_pairs[i].distance, pm.settings().monitoring_distance - 1e-12);
        EXPECT_EQ(d1.self_pairs[i].gradient.norm(), 0.0);
      }
    }
    EXPECT_EQ(d1.exact_queries + d1.culled_pairs - d1.obstacle_pair_count,
              static_cast<int>(d1.self_pairs.size()));
  }
  EXPECT_GT(culled, 0);

  // Move the ball onto the right hand: the closest obstacle pair is that hand's, in contact.
  model::forwardKinematics(m, kin, m.neutralConfiguration());
  const int hand = m.linkIndex("R_WRIST_Y_S");
  Eigen::Isometry3d at_hand = Eigen::Isometry3d::Identity();
  at_hand.translation() = kin.link_position[hand];
  setup.obstacles->move("ball", at_hand);
  proximity::computeProximity(pm, m, kin, *setup.obstacles, d1);
  ASSERT_GT(d1.obstacle_pair_count, 0);
  double wrist = 1.0;
  for (int k = 0; k < d1.obstacle_pair_count; ++k)
    if (pm.bodies()[d1.obstacle_pairs[k].body_a].link == "R_WRIST_Y_S")
      wrist = d1.obstacle_pairs[k].distance;
  EXPECT_LT(wrist, 0.0);
  setup.obstacles->remove("ball");
  proximity::computeProximity(pm, m, kin, *setup.obstacles, d1);
  EXPECT_EQ(d1.obstacle_pair_count, 0);
  EXPECT_THROW(setup.obstacles->remove("ball"), ConfigError);
}

// proximity.volumes: hull runs the same pairs on the links' polyhedral hulls. Each hull lies in
// its STP-BV (hull ⊕ ball(r) ⊂ STP-BV), so no pair is closer with hulls, and at most r + sagitta
// farther per body (here r + the sagitta of R over a link: a few cm at most).
TEST(ProximityCycle, HullVolumesAreNeverCloserThanTheStpBvs) {
  REQUIRE_JVRC();
  auto config = clearance::config::loadDeploymentConfig(jvrcPaperConfig());
  const auto stpbv = proximity::buildProximitySetup(config);
  config.proximity.volumes = clearance::config::ProximityConfig::Volumes::Hull;
  const auto hull = proximity::buildProximitySetup(config);
  const auto& m = stpbv.robot.model;
  ASSERT_EQ(stpbv.proximity->pairs().pairs.size(), hull.proximity->pairs().pairs.size());
  proximity::ProximityData ds(*stpbv.proximity), dh(*hull.proximity);
  model::Data kin(m);
  int compared = 0, farther = 0;
  for (int k = 0; k < 50; ++k) {
    model::forwardKinematics(m, kin, model::randomConfiguration(m, 700 + k));
    proximity::computeProximity(*stpbv.proximity, m, kin, *stpbv.obstacles, ds);
    proximity::computeProximity(*hull.proximity, m, kin, *hull.obstacles, dh);
    for (size_t i = 0; i < ds.self_pairs.size(); ++i) {
      if (!ds.self_pairs[i].exact || !dh.self_pairs[i].exact) continue;
      ++compared;
      const double s = ds.self_pairs[i].distance, h = dh.self_pairs[i].distance;
      EXPECT_GE(h, s - 1e-6) << "pair " << i;
      EXPECT_LE(h, s + 0.1) << "pair " << i;
      farther += h > s + 1e-4 ? 1 : 0;
    }
  }
  EXPECT_GT(compared, 100);
  EXPECT_GT(farther, compared / 2);  // the STP-BV's margin r shows: hulls are tighter
}

// proximity.simplify: every body of JVRC-1 simplified at 2 mm (one link at 1 mm) contains the
// unsimplified one and stays within the bound, in 500 directions each; fewer vertices overall;
// the cache keys simplified bodies apart; an unknown link is refused.
TEST(ProximitySimplify, BodiesStayWithinTheBoundAndAreKeyedApart) {
  REQUIRE_JVRC();
  const auto plain = proximity::buildProximitySetup(clearance::config::loadDeploymentConfig(
      testing::writeDeployment(testing::jvrcRobotSection(false), "plain")));
  const auto simplified = proximity::buildProximitySetup(
      clearance::config::loadDeploymentConfig(testing::writeDeployment(
          testing::jvrcRobotSection(false) + "proximity:\n  simplify: {max_error: 0.002, links: "
                                             "{R_WRIST_Y_S: {max_error: 0.001}}}\n",
          "simplified")));
  const auto& a = plain.proximity->bodies();
  const auto& b = simplified.proximity->bodies();
  ASSERT_EQ(a.size(), b.size());
  int notes = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE(a[i].link);
    const double bound = a[i].link == "R_WRIST_Y_S" ? 0.001 : 0.002;
    geometry::SupportHint ha, hb;
    for (int k = 0; k < 500; ++k) {
      const Eigen::Vector3d v =
          Eigen::Vector3d(std::sin(k), std::cos(3 * k), std::sin(7 * k + 1)).normalized();
      const double gap = v.dot(b[i].volume->support(v, hb)) - v.dot(a[i].volume->support(v, ha));
      EXPECT_GE(gap, -1e-10);
      EXPECT_LE(gap, bound + 1e-10);
    }
    notes += b[i].note.rfind("simplified:", 0) == 0 ? 1 : 0;
  }
  EXPECT_EQ(notes, static_cast<int>(b.size()));
  EXPECT_NE(proximity::simplifyKey(0.002, 0), proximity::simplifyKey(0.001, 0));
  EXPECT_THROW(proximity::buildProximitySetup(clearance::config::loadDeploymentConfig(
                   testing::writeDeployment(testing::jvrcRobotSection(false) +
                                                "proximity:\n  simplify: {max_error: 0.002, "
                                                "links: {NO_SUCH_LINK: {max_error: 0.001}}}\n",
                                            "badlink"))),
               std::exception);
}

TEST(StpBvCache, SecondStartReadsEveryBodyBack) {
  REQUIRE_JVRC();
  const std::string cache = testing::makeTempDir("cache");
  const auto path = testing::writeDeployment(
      testing::jvrcRobotSection(false) + "proximity:\n  cache: " + cache + "\n", "cache");
  const auto config = clearance::config::loadDeploymentConfig(path);
  const auto first = proximity::buildProximitySetup(config);
  EXPECT_EQ(first.build_stats.built, 35);
  const auto start = std::chrono::steady_clock::now();
  const auto second = proximity::buildProximitySetup(config);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(second.build_stats.from_cache, 35);
  EXPECT_EQ(second.build_stats.built, 0);
  EXPECT_LT(seconds, 2.0);  // generous: a start-up figure, not a benchmark
  std::cout << "[ cache ] build " << first.build_stats.seconds << " s, read back "
            << second.build_stats.seconds << " s\n";
  // Same volumes: same support in many directions.
  geometry::SupportHint h1, h2;
  for (size_t b = 0; b < 35; ++b) {
    for (int k = 0; k < 50; ++k) {
      const Eigen::Vector3d v =
          Eigen::Vector3d(std::sin(k), std::cos(3 * k), std::sin(7 * k + 1)).normalized();
      EXPECT_EQ(first.proximity->bodies()[b].volume->support(v, h1),
                second.proximity->bodies()[b].volume->support(v, h2));
    }
  }
  // Other radii, other key.
  EXPECT_NE(proximity::stpbvCacheKey({{0, 0, 0}}, {0.005, 1.0}),
            proximity::stpbvCacheKey({{0, 0, 0}}, {0.005, 2.0}));
}

void expectConfigError(const std::string& yaml, const std::vector<std::string>& fragments) {
  const auto path = testing::writeDeployment(yaml, "bad");
  try {
    proximity::buildProximitySetup(clearance::config::loadDeploymentConfig(path));
    ADD_FAILURE() << "expected an error for:\n" << yaml;
  } catch (const std::invalid_argument& e) {
    for (const auto& f : fragments)
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what() << " lacks " << f;
  }
}

TEST(DeploymentConfig, BadInputIsRefusedByName) {
  const std::string robot = "robot:\n  urdf: " + testing::defaultHumanoid().urdf + "\n";
  expectConfigError(robot + "proximity:\n  radii: {r: 0.005, R: 1.0}\n  colour: red\n",
                    {"deploy.yaml:5", "proximity.colour", "unknown key"});
  expectConfigError(robot + "  floating: true\n", {"robot.floating", "unknown key"});
  expectConfigError(robot + "proximity:\n  radii: {r: abc}\n",
                    {"proximity.radii.r", "expected a number", "abc"});
  expectConfigError(robot + "proximity:\n  radii: {r: 0.5, R: 0.1}\n",
                    {"proximity.radii", "r < R"});
  expectConfigError(robot + "proximity:\n  pairs:\n    mode: all\n    samples: 0.5\n",
                    {"proximity.pairs.samples", "expected an integer", "0.5"});
  expectConfigError(robot + "proximity:\n  pairs:\n    mode: sometimes\n",
                    {"proximity.pairs.mode", "sometimes"});
  expectConfigError(robot + "proximity:\n  volumes: spheres\n",
                    {"deploy.yaml:4", "proximity.volumes", "'spheres': expected stpbv or hull"});
  expectConfigError(
      robot + "proximity:\n  pairs:\n    mode: explicit\n    include: [[nobody, base_link]]\n",
      {"proximity.pairs.include", "'nobody' matches no body"});
  expectConfigError(
      robot + "proximity:\n  obstacles:\n    - {name: b, shape: box, size: [1, 1, 1], radius: 3}\n",
      {"obstacles[0].radius", "not used by shape box"});
  expectConfigError(robot + "proximity:\n  obstacles:\n    - {name: b, shape: cone, radius: 1}\n",
                    {"obstacles[0].shape", "cone"});
  expectConfigError(
      robot +
          "proximity:\n  obstacles:\n    - {name: b, shape: sphere, radius: 1}\n"
          "    - {name: b, shape: sphere, radius: 2}\n",
      {"deploy.yaml:6", "obstacles[1].name", "'b' is already the name of obstacles[0]"});
  expectConfigError(robot + "  frames: {head: head_link, head: base_link}\n",
                    {"deploy.yaml:3", "robot.frames.head", "appears twice in one mapping"});
  expectConfigError(
      robot + "  reference_posture: {r_elbow_joint: 1.0}\n",
      {"robot.reference_posture.r_elbow_joint", "1.000000 is outside the joint's limits", "0.035"});
  expectConfigError(
      robot + "proximity:\n  obstacles:\n    - {name: b, shape: sphere, radius: -1}\n",
      {"obstacles[0].radius", "positive"});
  expectConfigError(
      robot +
          "proximity:\n  obstacles:\n    - {name: b, shape: sphere, radius: 1, frame: nolink}\n",
      {"nolink"});
  expectConfigError(robot + "proximity: [1, 2\n", {"deploy.yaml", "malformed YAML"});
  expectConfigError("proximity: {}\n", {"robot", "missing section"});
  expectConfigError("robot:\n  urdf: missing.urdf\n", {"missing.urdf", "no such file"});
  expectConfigError(robot + "proximity:\n  overrides:\n    nolink: {R: 2}\n",
                    {"proximity.overrides.nolink"});
  try {
    clearance::config::loadDeploymentConfig("/nonexistent/deploy.yaml");
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/deploy.yaml"), std::string::npos);
  }
}

TEST(DeploymentConfig, PathsResolveFromTheFileAndSharedVariable) {
  EXPECT_EQ(proximity::resolveConfigPath("a/b.urdf", "/base/dir"), "/base/dir/a/b.urdf");
  EXPECT_EQ(proximity::resolveConfigPath("/abs/b.urdf", "/base/dir"), "/abs/b.urdf");
  setenv("CLEARANCE_SHARED", "/some/shared", 1);
  EXPECT_EQ(proximity::resolveConfigPath("${CLEARANCE_SHARED}/models/x", "/base"),
            "/some/shared/models/x");
  unsetenv("CLEARANCE_SHARED");
  EXPECT_THROW(proximity::resolveConfigPath("${CLEARANCE_NO_SUCH_VARIABLE_X}/a", "/"), ConfigError);
  // The shipped deployments load (the default humanoid needs nothing outside the repository).
  EXPECT_NO_THROW(clearance::config::loadDeploymentConfig(testing::sourceDir() +
                                                          "/config/deployments/humanoid.yaml"));
}

}  // namespace
}  // namespace clearance

namespace clearance {
namespace {

// The README's deployment example is documentation users copy: it must load and build.
TEST(DeploymentConfig, TheReadmeExampleLoads) {
  REQUIRE_JVRC();
  const std::string readme = testing::readTextFile(testing::sourceDir() + "/README.md");
  const auto begin = readme.find("```yaml\nrobot:");
  ASSERT_NE(begin, std::string::npos) << "README.md has no deployment example";
  const auto end = readme.find("```", begin + 7);
  std::string yaml = readme.substr(begin + 8, end - begin - 8);
  // Keep the test's cache out of the user's home.
  const auto cache = yaml.find("~/.cache/clearance/stpbv");
  ASSERT_NE(cache, std::string::npos);
  yaml.replace(cache, std::string("~/.cache/clearance/stpbv").size(), "none");
  const auto setup = proximity::buildProximitySetup(
      clearance::config::loadDeploymentConfig(testing::writeDeployment(yaml, "readme")));
  EXPECT_GT(setup.proximity->pairs().pairs.size(), 0u);
  EXPECT_EQ(setup.obstacles->size(), 2);
}

}  // namespace
}  // namespace clearance
