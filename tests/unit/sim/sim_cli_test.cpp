// The contract of `clearance sim`, through the real binary ($CLEARANCE_CLI): scenario success,
// continuity, the exponential decay of eq. 19, determinism, safety ramps, and bad input.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "shared_data.hpp"

namespace clearance {
namespace {

using nlohmann::json;

constexpr double kMaxAcceleration = 20.0;  // the deployments' control.max_acceleration
constexpr double kDt = 0.005;

std::string deployment(const std::string& name) {
  return testing::sourceDir() + "/config/deployments/" + name + ".yaml";
}
std::string scenario(const std::string& name) {
  return testing::sourceDir() + "/config/scenarios/" + name + ".yaml";
}

struct Sim {
  int exit_code;
  json summary;
  std::string output;
};

Sim runSim(const std::string& args) {
  const auto r = testing::runCommand(testing::cliPath() + " sim --quiet " + args);
  Sim s{r.exit_code, json(), r.output};
  if (r.exit_code == 0 || r.exit_code == 1) s.summary = json::parse(r.output);
  return s;
}

TEST(SimCli, DistanceHeadGripperOnTheHumanoidDecaysExponentiallyWithoutCollision) {
  const std::string out = testing::makeTempDir("sim-dhg");
  const Sim s = runSim("--config " + deployment("humanoid") + " --out " + out);
  ASSERT_EQ(s.exit_code, 0) << s.output;
  const json& j = s.summary;
  EXPECT_TRUE(j["success"].get<bool>());
  EXPECT_EQ(j["collisions"].get<int>(), 0);
  EXPECT_EQ(j["limited_steps"].get<int>(), 0);
  // The goal task's error falls by >= 90 %.
  bool found = false;
  for (const auto& t : j["tasks"])
    if (t["name"] == "head_gripper") {
      found = true;
      EXPECT_LT(t["final_error"].get<double>(), 0.1 * t["initial_error"].get<double>());
    }
  EXPECT_TRUE(found);
  // Least-squares slope of ln|δ − α0| from 5/μ after the push until |δ − α0| = 1e-4: −λ/2 (λ = 1).
  const auto rows = testing::readCsv(out + "/timeseries.csv");
  const double push = 0.2, mu = 5.0, lambda = 1.0;
  double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  int n = 0;
  for (const auto& row : rows) {
    const double t = std::stod(row.at("time"));
    const std::string& e = row.at("error:head_gripper");
    if (t < push + 5.0 / mu || e.empty()) continue;
    const double err = std::stod(e);
    if (err < 1e-4) break;
    const double y = std::log(err);
    sx += t, sy += y, sxx += t * t, sxy += t * y, syy += y * y;
    ++n;
  }
  ASSERT_GT(n, 100);
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  const double r = (n * sxy - sx * sy) / std::sqrt((n * sxx - sx * sx) * (n * syy - sy * sy));
  std::cout << "[ fit ] slope " << slope << " (λ/2 = " << lambda / 2 << "), R² " << r * r << "\n";
  EXPECT_GE(slope, -0.55 * lambda);
  EXPECT_LE(slope, -0.45 * lambda);
  EXPECT_GE(r * r, 0.99);
  // At every push the transition keeps q̇ continuous where the plain law jumps.
  for (const auto& t : j["transitions"])
    EXPECT_LE(t["dq_jump"].get<double>(), kMaxAcceleration * kDt);
  for (const char* f :
       {"summary.json", "timeseries.csv", "distances.svg", "gradients.svg", "errors.svg"})
    EXPECT_TRUE(std::ifstream(out + "/" + f).good()) << f;
  // The figures name what they plot: the watched pair's activation, dashed, and the gradient's
  // components by joint.
  const std::string distances = testing::readTextFile(out + "/distances.svg");
  EXPECT_NE(distances.find("stroke-dasharray"), std::string::npos);
  EXPECT_NE(distances.find(">α head / right_gripper<"), std::string::npos);
  EXPECT_NE(testing::readTextFile(out + "/gradients.svg").find(">r_elbow_joint<"),
            std::string::npos);
}

/// The largest per-step change ‖∇δ_k − ∇δ_{k−1}‖₂ of the watched pair's gradient after `from`
/// (s), from DIR/gradients.csv.
double largestGradientStep(const std::string& dir, double from) {
  std::ifstream in(dir + "/gradients.csv");
  std::string line;
  std::getline(in, line);  // header
  std::vector<double> previous;
  double worst = 0;
  while (std::getline(in, line)) {
    std::stringstream cells(line);
    std::vector<double> row;
    for (std::string c; std::getline(cells, c, ',');)
      row.push_back(std::stod(c));
    if (!previous.empty() && row[0] > from) {
      double d2 = 0;
      for (std::size_t i = 1; i < row.size(); ++i)
        d2 += (row[i] - previous[i]) * (row[i] - previous[i]);
      worst = std::max(worst, std::sqrt(d2));
    }
    previous = row;
  }
  return worst;
}

// The comparison of the paper's Fig. 4 through the same code: the bodies as their polyhedral
// hulls (proximity.volumes: hull, here --volumes hull). Once the gripper is held at α0 the
// scenario turns it by 1.1 rad: on the humanoid's boxes the turn brings extended features of the
// two bodies parallel, where the polyhedra's witness points jump between them and the STP-BVs'
// move continuously. Measured after the approach (5/μ after the push), on the humanoid.
// The hull run is exempt from continuity; it must still run and avoid collisions.
TEST(SimCli, HullVolumesShowTheGradientJumpsThatStpBvsSmoothOut) {
  const double from = 0.2 + 5.0 / 5.0;  // the push, then 5/μ (μ = 5 1/s)
  double steps[2] = {0, 0};
  const char* volumes[2] = {"stpbv", "hull"};
  for (int k = 0; k < 2; ++k) {
    const std::string out = testing::makeTempDir(std::string("sim-dhg-") + volumes[k]);
    const Sim s =
        runSim("--config " + deployment("humanoid") + " --scenario " +
               scenario("distance_head_gripper") + " --volumes " + volumes[k] + " --out " + out);
    if (k == 0) {
      ASSERT_EQ(s.exit_code, 0) << s.output;
      EXPECT_LE(s.summary["max_dq_step"].get<double>(), kMaxAcceleration * kDt);
    } else {
      ASSERT_TRUE(s.exit_code == 0 || s.exit_code == 1) << s.output;
    }
    EXPECT_EQ(s.summary["collisions"].get<int>(), 0) << volumes[k];
    bool turned = false;
    for (const auto& t : s.summary["tasks"])
      if (t["name"] == "turn")
        turned = t["final_error"].get<double>() < 0.3 * t["initial_error"].get<double>();
    EXPECT_TRUE(turned) << volumes[k] << ": the turn did not happen";
    steps[k] = largestGradientStep(out, from);
  }
  std::cout << "[ hull ] largest per-step gradient change after the approach: STP-BV " << steps[0]
            << ", hull " << steps[1] << " (" << steps[1] / steps[0] << "x)\n";
  EXPECT_GT(steps[0], 0.0);
  EXPECT_GE(steps[1], 10.0 * steps[0]);
  // A bad value is refused before anything runs.
  const auto bad = testing::runCommand(
      testing::cliPath() + " sim --quiet --config " + deployment("humanoid") + " --volumes spheres",
      true);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("--volumes: expected stpbv or hull, got 'spheres'"), std::string::npos)
      << bad.output;
}

TEST(SimCli, PlainTransitionJumpsWhereTheBlendDoesNot) {
  const Sim blended = runSim("--config " + deployment("humanoid"));
  const Sim plain = runSim("--config " + deployment("humanoid") + " --transition plain");
  // The scenario's own stack changes (constraint rows come and go differently in the two runs).
  const auto scenarioEvents = [](const json& transitions) {
    json out = json::array();
    for (const auto& t : transitions)
      if (t["event"].get<std::string>().rfind("constraint row", 0) != 0) out.push_back(t);
    return out;
  };
  const json tb = scenarioEvents(blended.summary["transitions"]);
  const json tp = scenarioEvents(plain.summary["transitions"]);
  ASSERT_EQ(tb.size(), tp.size());
  ASSERT_GE(tb.size(), 2u);
  for (std::size_t i = 0; i < tb.size(); ++i) {
    EXPECT_EQ(tb[i]["event"], tp[i]["event"]);
    EXPECT_LE(tb[i]["dq_jump"].get<double>(), kMaxAcceleration * kDt) << tb[i]["event"];
    if (tp[i]["t"].get<double>() > 0) {  // the push mid-motion (t = 0 starts from rest)
      EXPECT_GE(tp[i]["dq_jump"].get<double>(), 0.05) << tp[i]["event"];
    }
  }
}

TEST(SimCli, TwoRunsGiveIdenticalSummariesExceptTiming) {
  Sim a = runSim("--config " + deployment("humanoid") + " --proximity-lag 2");
  Sim b = runSim("--config " + deployment("humanoid") + " --proximity-lag 2");
  for (Sim* s : {&a, &b}) {
    s->summary.erase("solver_time_us");
    s->summary.erase("proximity_time_us");
  }
  EXPECT_EQ(a.summary.dump(), b.summary.dump());
  EXPECT_EQ(a.summary["collisions"].get<int>(), 0);
}

TEST(SimCli, FaultsRampTheCommandToZeroAndMotionResumes) {
  const std::string out = testing::makeTempDir("sim-fault");
  const Sim s = runSim("--config " + deployment("humanoid") + " --scenario " +
                       scenario("fault_resume") + " --out " + out);
  ASSERT_TRUE(s.exit_code == 0 || s.exit_code == 1) << s.output;
  const json& j = s.summary;
  // The ramps and the resumptions change q̇ by no more than q̈_max·dt per step: every transition
  // (each resumption is one) starts exactly where the command was. (The whole-run bound is not
  // asserted: a joint-limit row entering its damped range still gives one 0.14 rad/s step.)
  for (const auto& t : j["transitions"])
    EXPECT_LE(t["dq_jump"].get<double>(), kMaxAcceleration * kDt);
  EXPECT_EQ(j["collisions"].get<int>(), 0);
  const double ramp = j["stop_ramp"].get<double>();
  // Each fault: "stopping" then "holding" within the ramp, then "running" again.
  std::vector<std::pair<double, std::string>> events;
  for (const auto& e : j["safety"])
    events.emplace_back(e["t"].get<double>(), e["what"].get<std::string>());
  int stops = 0, resumes = 0;
  for (std::size_t i = 0; i < events.size(); ++i) {
    if (events[i].second.rfind("stopping", 0) == 0) {
      ++stops;
      ASSERT_LT(i + 1, events.size());
      EXPECT_EQ(events[i + 1].second.rfind("holding", 0), 0u) << events[i + 1].second;
      EXPECT_LE(events[i + 1].first - events[i].first, ramp + 1e-9);
    }
    if (events[i].second == "running") ++resumes;
  }
  EXPECT_EQ(stops, 2);
  EXPECT_EQ(resumes, 2);
  EXPECT_TRUE(j["success"].get<bool>()) << j["success_report"];
  // The command never carries a NaN: every q̇ norm in the series is finite.
  for (const auto& row : testing::readCsv(out + "/timeseries.csv"))
    EXPECT_TRUE(std::isfinite(std::stod(row.at("qdot_norm"))));
}

std::string writeFile(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

/// The scenarios that succeed on both robots, each with the task it is about (its error must
/// fall by >= 90 %) and whether `--no-avoidance` must collide.
struct ScenarioCase {
  const char* scenario;
  const char* goal_task;
  bool collides_without_avoidance;
};

class ScenarioOnRobot : public ::testing::TestWithParam<std::tuple<std::string, ScenarioCase>> {};

TEST_P(ScenarioOnRobot, SucceedsWithoutCollisionAndTheAvoidanceIsWhatPreventsOne) {
  const auto& [robot, c] = GetParam();
  if (robot == "jvrc1" && !testing::sharedFile("models/jvrc1"))
    GTEST_SKIP() << "JVRC-1 not found; set CLEARANCE_SHARED to the shared/ folder";
  const std::string args = "--config " + deployment(robot) + " --scenario " + scenario(c.scenario);
  const Sim s = runSim(args);
  ASSERT_EQ(s.exit_code, 0) << args << "\n" << s.output;
  const json& j = s.summary;
  EXPECT_EQ(j["collisions"].get<int>(), 0);
  EXPECT_EQ(j["limited_steps"].get<int>(), 0);
  bool found = false;
  for (const auto& t : j["tasks"])
    if (t["name"] == c.goal_task) {
      found = true;
      EXPECT_LE(t["final_error"].get<double>(), 0.1 * t["initial_error"].get<double>()) << t;
    }
  EXPECT_TRUE(found) << c.goal_task;
  // Every stack change of the scenario starts exactly where the command was.
  for (const auto& t : j["transitions"])
    EXPECT_LE(t["dq_jump"].get<double>(), kMaxAcceleration * kDt) << t["event"];
  if (c.collides_without_avoidance) {
    const Sim control = runSim(args + " --no-avoidance");
    EXPECT_GT(control.summary["collisions"].get<int>(), 0) << "without avoidance nothing collides";
  }
  std::cout << "[ " << c.scenario << " / " << robot << " ] max_dq_step " << j["max_dq_step"]
            << ", saturations " << j["saturations"] << ", min distance "
            << j["min_distance"]["value"] << ", solver median " << j["solver_time_us"]["median"]
            << " us\n";
}

INSTANTIATE_TEST_SUITE_P(
    Scenarios, ScenarioOnRobot,
    ::testing::Combine(::testing::Values("humanoid", "jvrc1"),
                       ::testing::Values(ScenarioCase{"distance_head_gripper", "head_gripper",
                                                      false},
                                         ScenarioCase{"ball_obstacle", "reach", true},
                                         ScenarioCase{"fault_resume", "reach", false},
                                         ScenarioCase{"arm_leg", "hand_to_leg", true},
                                         ScenarioCase{"walk", "com", false})),
    [](const auto& param_info) {
      return std::get<0>(param_info.param) + "_" +
             std::string(std::get<1>(param_info.param).scenario);
    });

/// Distances of the two watched pairs of two_contacts (elbow, wrist): at the push of the
/// collision task (t = 5 s), their smallest after it, the largest after it, and at the end.
struct Contacts {
  double start[2], lowest[2], highest[2], final[2];
};
constexpr double kContactPush = 5.0;  // two_contacts*.yaml: the step in_contact

Contacts twoContacts(const std::string& robot, const std::string& name, bool* collided,
                     double* max_dq_step) {
  const std::string out = testing::makeTempDir("sim-" + name + "-" + robot);
  const Sim s =
      runSim("--config " + deployment(robot) + " --scenario " + scenario(name) + " --out " + out);
  EXPECT_EQ(s.exit_code, 0) << s.output;
  *collided = s.summary["collisions"].get<int>() > 0;
  *max_dq_step = s.summary["max_dq_step"].get<double>();
  const auto rows = testing::readCsv(out + "/timeseries.csv");
  const char* columns[2] = {"distance:right_elbow / right_elbow_neighbour",
                            "distance:right_wrist / right_wrist_neighbour"};
  Contacts c{};
  for (int k = 0; k < 2; ++k) {
    c.lowest[k] = 1e9;
    c.highest[k] = -1e9;
    for (const auto& row : rows) {
      const double t = std::stod(row.at("time")), d = std::stod(row.at(columns[k]));
      if (t < kContactPush) continue;
      if (c.lowest[k] == 1e9) c.start[k] = d;
      c.lowest[k] = std::min(c.lowest[k], d);
      c.highest[k] = std::max(c.highest[k], d);
      c.final[k] = d;
    }
  }
  return c;
}

// The constructed case of Fig. 2: both pairs start inside α = 1 cm (the elbow 6 mm below it,
// the wrist 1 mm); a lower task pulls the wrist in. One row per pair (eq. 18): neither pair
// falls more than 0.1 mm, and both come back to α (within 1 mm), on both robots.
class TwoContacts : public ::testing::TestWithParam<std::string> {};

TEST_P(TwoContacts, BothPairsHoldWithOneRowPerPair) {
  const std::string robot = GetParam();
  if (robot == "jvrc1" && !testing::sharedFile("models/jvrc1"))
    GTEST_SKIP() << "JVRC-1 not found; set CLEARANCE_SHARED";
  const double alpha = 0.01;
  bool collided = false;
  double max_dq = 0;
  const Contacts multi = twoContacts(robot, "two_contacts", &collided, &max_dq);
  EXPECT_FALSE(collided);
  for (int k = 0; k < 2; ++k) {
    EXPECT_LT(multi.start[k], alpha) << "pair " << k << " must start inside α";
    EXPECT_GE(multi.lowest[k], multi.start[k] - 1e-4) << "pair " << k;
    EXPECT_GE(multi.highest[k], alpha - 1e-3) << "pair " << k << " never came back to α";
    EXPECT_GE(multi.final[k], alpha - 1e-3) << "pair " << k << " held inside α";
  }
  std::cout << "[ two_contacts " << robot << " ] start " << multi.start[0] << ", " << multi.start[1]
            << "; falls " << multi.start[0] - multi.lowest[0] << ", "
            << multi.start[1] - multi.lowest[1] << "; ends at " << multi.final[0] << ", "
            << multi.final[1] << "; max_dq_step " << max_dq << "\n";
}

INSTANTIATE_TEST_SUITE_P(Robots, TwoContacts, ::testing::Values("humanoid", "jvrc1"));

// The scalar task (eq. 14-16) on JVRC-1: its one row weights each pair by δ − α, so the pull
// drives the shallow wrist pair at least 2 mm below its start while the elbow leaves. (On the
// default humanoid the elbow and the wrist pair share the joints that would let one go in while
// the other goes out: the wrist is carried out with the elbow, and it does not fall.)
TEST(SimCli, TheScalarTaskLetsAShallowPairFallWhereOneRowPerPairHoldsIt) {
  if (!testing::sharedFile("models/jvrc1"))
    GTEST_SKIP() << "JVRC-1 not found; set CLEARANCE_SHARED";
  bool collided = false;
  double max_dq = 0;
  const Contacts scalar = twoContacts("jvrc1", "two_contacts_scalar", &collided, &max_dq);
  EXPECT_FALSE(collided);
  const double fall = scalar.start[1] - scalar.lowest[1];
  std::cout << "[ two_contacts_scalar ] start " << scalar.start[0] << ", " << scalar.start[1]
            << "; the wrist falls " << fall << " m; ends at " << scalar.final[0] << ", "
            << scalar.final[1] << "; max_dq_step " << max_dq << "\n";
  EXPECT_GE(fall, 2e-3);
  EXPECT_LT(scalar.start[1], 0.01);
  // Without avoidance, the pull drives the wrist into its neighbour.
  const Sim control = runSim("--config " + deployment("jvrc1") + " --scenario " +
                             scenario("two_contacts") + " --no-avoidance");
  EXPECT_GT(control.summary["collisions"].get<int>(), 0);
}

TEST(SimCli, BallObstacleEngagesTheBall) {
  const Sim s =
      runSim("--config " + deployment("humanoid") + " --scenario " + scenario("ball_obstacle"));
  bool engaged = false;
  for (const auto& p : s.summary["pairs"])
    engaged = engaged || (p["b"] == "ball" && p["engaged"].get<bool>());
  EXPECT_TRUE(engaged);
}

// The projection solver does not keep every step within q̈_max·dt (issue 6, README "Control
// figures"); the runs that do are held to it, so that a change that breaks one is seen.
TEST(SimCli, ProjectionRunsThatMeetTheStepBoundKeepIt) {
  const std::pair<const char*, const char*> runs[] = {{"humanoid", "distance_head_gripper"},
                                                      {"humanoid", "ball_obstacle"},
                                                      {"humanoid", "walk"},
                                                      {"humanoid", "arm_leg"},
                                                      {"humanoid", "fault_resume"},
                                                      {"humanoid", "stuck"},
                                                      {"humanoid", "two_contacts"},
                                                      {"jvrc1", "distance_head_gripper"},
                                                      {"jvrc1", "two_contacts"},
                                                      {"jvrc1", "walk"},
                                                      {"jvrc1", "arm_leg"},
                                                      {"jvrc1", "fault_resume"},
                                                      {"jvrc1", "stuck"}};
  for (const auto& [robot, name] : runs) {
    SCOPED_TRACE(std::string(robot) + " " + name);
    if (std::string(robot) == "jvrc1" && !testing::sharedFile("models/jvrc1")) continue;
    const Sim s = runSim("--config " + deployment(robot) + " --scenario " + scenario(name));
    ASSERT_TRUE(s.exit_code == 0 || s.exit_code == 1) << s.output;  // stuck fails by design
    EXPECT_EQ(s.summary["collisions"].get<int>(), 0);
    EXPECT_EQ(s.summary["limited_steps"].get<int>(), 0);
    EXPECT_LE(s.summary["max_dq_step"].get<double>(), kMaxAcceleration * kDt);
  }
}

// The hierarchical QP (issue 9) on the scenarios with contacts: velocity dampers hold the pairs
// off, the top level's acceleration bounds keep every step within q̈_max·dt.
TEST(SimCli, HqpRunsEveryScenarioWithoutCollisionOrJump) {
  for (const std::string robot : {"humanoid", "jvrc1"}) {
    for (const std::string name :
         {"distance_head_gripper", "ball_obstacle", "arm_leg", "two_contacts",
          "two_contacts_scalar", "walk", "fault_resume", "grasp_walk"}) {
      SCOPED_TRACE(robot + " " + name);
      const Sim s = runSim("--config " + deployment(robot) + " --scenario " + scenario(name) +
                           " --solver hqp");
      ASSERT_EQ(s.exit_code, 0) << s.output;
      EXPECT_EQ(s.summary["solver"]["name"], "hqp");
      EXPECT_EQ(s.summary["collisions"].get<int>(), 0);
      EXPECT_EQ(s.summary["limited_steps"].get<int>(), 0);
      EXPECT_EQ(s.summary["solver"]["cap_reached"].get<int>(), 0);
      EXPECT_LE(s.summary["max_dq_step"].get<double>(), kMaxAcceleration * kDt);
      // The support feet hold within 1 mm, through the bounds, the transitions and the walk.
      EXPECT_LE(s.summary["support_foot_error"].get<double>(), 1e-3);
      if (name == "ball_obstacle" || name == "two_contacts") {
        EXPECT_GT(s.summary["solver"]["active_constraints"]["max"].get<double>(), 0);
      }
      if (name == "grasp_walk") {
        // Fig. 7: the grasp completes while walking, the base advances at least 0.5 m.
        EXPECT_GE(s.summary["base_advance"].get<double>(), 0.5);
        bool grasp_found = false;
        for (const auto& t : s.summary["tasks"]) {
          if (t["name"] != "grasp") continue;
          grasp_found = true;
          EXPECT_LE(t["final_error"].get<double>(), 0.1 * t["initial_error"].get<double>());
        }
        EXPECT_TRUE(grasp_found);
      }
    }
  }
  const auto bad = testing::runCommand(
      testing::cliPath() + " sim --quiet --config " + deployment("jvrc1") + " --solver qp", true);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("--solver"), std::string::npos) << bad.output;
}

// METHOD.md §5: the equality task holds the hand at the ball's activation distance and the reach
// stalls; velocity dampers let it slide around and come closer, and it completes.
TEST(SimCli, StuckStallsWithTheProjectionSolverAndCompletesWithHqp) {
  for (const std::string robot : {"humanoid", "jvrc1"}) {
    SCOPED_TRACE(robot);
    const auto reduction = [](const Sim& s) {
      for (const auto& t : s.summary["tasks"])
        if (t["name"] == "reach")
          return 1.0 - t["final_error"].get<double>() / t["initial_error"].get<double>();
      return 0.0;
    };
    const Sim hqp = runSim("--config " + deployment(robot) + " --scenario " + scenario("stuck") +
                           " --solver hqp");
    const Sim projection = runSim("--config " + deployment(robot) + " --scenario " +
                                  scenario("stuck") + " --solver projection");
    ASSERT_EQ(hqp.exit_code, 0) << hqp.output;
    EXPECT_EQ(projection.exit_code, 1) << "the paper's law is expected to stall here";
    EXPECT_GE(reduction(hqp), 0.9);
    EXPECT_LT(reduction(projection), 0.8);
    EXPECT_EQ(hqp.summary["collisions"].get<int>(), 0);
    EXPECT_EQ(projection.summary["collisions"].get<int>(), 0);
    EXPECT_LE(hqp.summary["max_dq_step"].get<double>(), kMaxAcceleration * kDt);
    std::cout << "[ stuck / " << robot << " ] reach error down " << 100 * reduction(hqp)
              << " % with hqp, " << 100 * reduction(projection) << " % with projection\n";
  }
}

// control.damper_overrides: a larger security distance for the right arm against the ball holds
// it off there (the default, 5 mm, lets the stuck scenario's hand come that close).
TEST(SimCli, DamperOverridesApplyByPairPattern) {
  const std::string dir = testing::makeTempDir("sim-dampers");
  std::ifstream in(deployment("humanoid"));
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  yaml.replace(yaml.find("../robots"), 9, testing::sourceDir() + "/config/robots");
  yaml.replace(yaml.find("../scenarios"), 12, testing::sourceDir() + "/config/scenarios");
  yaml.replace(yaml.find("../qos"), 6, testing::sourceDir() + "/config/qos");
  const auto at = yaml.find("\ncontrol:\n") + 10;
  const std::string good = yaml.substr(0, at) +
                           "  damper_overrides:\n    - {pair: [\"r_*\", ball], security: 0.03}\n" +
                           yaml.substr(at);
  const Sim s = runSim("--config " + writeFile(dir, "good.yaml", good) + " --scenario " +
                       scenario("stuck") + " --solver hqp");
  ASSERT_TRUE(s.exit_code == 0 || s.exit_code == 1) << s.output;
  double closest = 1.0;
  for (const auto& p : s.summary["pairs"])
    if (p["b"] == "ball" && p["a"].get<std::string>().rfind("r_", 0) == 0)
      closest = std::min(closest, p["min_distance"].get<double>());
  EXPECT_GT(closest, 0.025);
  EXPECT_EQ(s.summary["collisions"].get<int>(), 0);
  const std::string bad =
      yaml.substr(0, at) + "  damper_overrides:\n    - {pair: [\"r_*\", ball]}\n" + yaml.substr(at);
  const auto refused = testing::runCommand(testing::cliPath() + " sim --quiet --config " +
                                               writeFile(dir, "bad.yaml", bad) + " --solver hqp",
                                           true);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.output.find("damper_overrides"), std::string::npos) << refused.output;
}

/// Pushes an orientation task on the right gripper with `target` at 0.1 s (feet held, posture
/// below), runs 3 s and returns the summary's entry for the task.
json orientationTargetRun(const std::string& tag, const std::string& target) {
  const std::string dir = testing::makeTempDir(tag);
  const std::string file =
      writeFile(dir, "turn.yaml",
                "name: turn\n"
                "duration: 3.0\n"
                "tasks:\n"
                "  - {name: left_foot, type: frame, frame: left_foot, level: 0}\n"
                "  - {name: right_foot, type: frame, frame: right_foot, level: 0}\n"
                "  - {name: posture, type: posture, level: 2, gain: 1.0}\n"
                "steps:\n"
                "  - name: turn\n"
                "    when: {time: 0.1}\n"
                "    do:\n"
                "      - push: {name: turn, type: orientation, frame: right_gripper,\n"
                "               target: " +
                    target +
                    ", level: 1, gain: 2.0}\n"
                    "success: [no_collision]\n");
  const Sim s = runSim("--config " + deployment("humanoid") + " --scenario " + file);
  EXPECT_EQ(s.exit_code, 0) << s.output;
  for (const auto& t : s.summary["tasks"])
    if (t["name"] == "turn") return t;
  ADD_FAILURE() << "no task 'turn' in " << s.output;
  return json{{"initial_error", 0.0}, {"final_error", 1.0}};
}

// A target of `rpy` alone sets the rotation and keeps the current position: pushed as a task, it
// was once taken for `current` (the rotation dropped, the task's error 0 from the start).
TEST(SimCli, AnOrientationTargetOfRpyAloneTurnsTheFrame) {
  const json turn = orientationTargetRun("sim-rpy-target", "{rpy: [0.0, -0.5, 0.0]}");
  // The gripper hangs about 0.1 rad off the world's axes at the reference posture (the arm's
  // 0.1 rad roll), so the target lies about 0.5 rad away.
  const double initial = turn["initial_error"].get<double>();
  EXPECT_GT(initial, 0.45);
  EXPECT_LT(initial, 0.6);
  EXPECT_LT(turn["final_error"].get<double>(), 0.1 * initial);
}

// A target of `turn` rotates the frame's current orientation by a rotation vector (here world
// axes): the task's initial error is that rotation's angle, whatever the frame's orientation.
TEST(SimCli, AnOrientationTargetOfTurnRotatesTheFrameByThatAngle) {
  const json turn = orientationTargetRun("sim-turn-target", "{turn: [0.0, -0.3, 0.4]}");
  const double initial = turn["initial_error"].get<double>();
  EXPECT_NEAR(initial, 0.5, 1e-6);  // ‖(0, −0.3, 0.4)‖
  EXPECT_LT(turn["final_error"].get<double>(), 0.1 * initial);
}

TEST(SimCli, WalkKeepsTheSupportFootAndAdvances) {
  for (const std::string robot : {"humanoid", "jvrc1"}) {
    if (robot == "jvrc1" && !testing::sharedFile("models/jvrc1")) continue;
    const Sim s = runSim("--config " + deployment(robot) + " --scenario " + scenario("walk"));
    ASSERT_EQ(s.exit_code, 0) << s.output;
    EXPECT_LE(s.summary["support_foot_error"].get<double>(), 1e-3) << robot;
    EXPECT_GE(s.summary["base_advance"].get<double>(), 0.5) << robot;
    std::cout << "[ walk / " << robot << " ] support foot " << s.summary["support_foot_error"]
              << " m, swing foot " << s.summary["swing_foot_error"] << " m, base advance "
              << s.summary["base_advance"] << " m\n";
  }
}

// A fault mid-walk: the robot ramps to rest and holds for 0.4 s, and the walk's pattern waits
// for it (its clock runs at the share of the stack's motion the controller sends). On the
// scenario's clock the pattern ran on while the robot stood, and on resumption the feet chased
// targets 14 cm ahead (the support foot's among them).
TEST(SimCli, AFaultMidWalkPausesTheWalkAndTheSupportFootHolds) {
  const std::string dir = testing::makeTempDir("sim-walk-fault");
  std::string yaml = testing::readTextFile(scenario("walk"));
  const std::string walk_step = "      - walk: {steps: 4, length: 0.175, duration: 0.8}\n";
  ASSERT_NE(yaml.find(walk_step), std::string::npos);
  yaml.replace(yaml.find(walk_step), walk_step.size(),
               walk_step +
                   "  - name: fault\n    when: {time: 2.7}\n    do:\n"
                   "      - fault: {input: proximity, kind: stale, for: 0.4}\n");
  yaml.replace(yaml.find("duration: 5.5"), 13, "duration: 6.5");
  const std::string file = writeFile(dir, "walk_fault.yaml", yaml);
  for (const std::string robot : {"humanoid", "jvrc1"}) {
    if (robot == "jvrc1" && !testing::sharedFile("models/jvrc1")) continue;
    const Sim s = runSim("--config " + deployment(robot) + " --scenario " + file);
    ASSERT_EQ(s.exit_code, 0) << s.output;
    bool held = false;
    for (const auto& e : s.summary["safety"])
      held = held || e["what"].get<std::string>().find("holding") != std::string::npos;
    EXPECT_TRUE(held) << s.summary["safety"].dump();
    EXPECT_LE(s.summary["support_foot_error"].get<double>(), 1e-3) << robot;
    EXPECT_GE(s.summary["base_advance"].get<double>(), 0.5) << robot;  // all four steps
    EXPECT_EQ(s.summary["collisions"].get<int>(), 0) << robot;
    std::cout << "[ walk with a fault / " << robot << " ] support foot "
              << s.summary["support_foot_error"] << " m, base advance " << s.summary["base_advance"]
              << " m\n";
  }
}

// The feet of grasp_walk under the projection solver, whose many stack changes (constraint rows
// assigned and released) each start a blend: a blend must keep out of the feet whatever blend
// ran before it, and eq. 7 must not freeze a walking foot's reference (the support foot slipped
// 4.1 mm on JVRC-1 and 3.8 mm on the humanoid; the humanoid's run fails its grasp either way).
TEST(SimCli, ProjectionGraspWalkKeepsTheSupportFootWithinAMillimetre) {
  for (const std::string robot : {"humanoid", "jvrc1"}) {
    if (robot == "jvrc1" && !testing::sharedFile("models/jvrc1")) continue;
    const Sim s = runSim("--config " + deployment(robot) + " --scenario " + scenario("grasp_walk"));
    ASSERT_TRUE(s.exit_code == 0 || s.exit_code == 1) << s.output;
    EXPECT_GT(s.summary["transitions"].size(), 20u) << robot << ": the run should change often";
    EXPECT_LE(s.summary["support_foot_error"].get<double>(), 1e-3) << robot;
    EXPECT_EQ(s.summary["collisions"].get<int>(), 0) << robot;
    std::cout << "[ grasp_walk, projection / " << robot << " ] support foot "
              << s.summary["support_foot_error"] << " m, swing foot "
              << s.summary["swing_foot_error"] << " m, " << s.summary["transitions"].size()
              << " transitions\n";
  }
}

/// `clearance sim` on the humanoid deployment with `args` must exit 2 with a message holding
/// every one of `expected`.
void expectRefused(const std::string& args, const std::vector<std::string>& expected,
                   const std::string& config = deployment("humanoid")) {
  const auto r = testing::runCommand(
      testing::cliPath() + " sim --quiet --config " + config + " " + args, true);
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
  for (const std::string& e : expected)
    EXPECT_NE(r.output.find(e), std::string::npos) << args << ": no '" << e << "' in\n" << r.output;
}

TEST(SimCli, BadInputIsRefusedNamingFileLineAndValue) {
  const std::string dir = testing::makeTempDir("sim-bad");
  const auto scenarioWith = [&](const std::string& name, const std::string& task) {
    return "--scenario " + writeFile(dir, name, "name: x\ntasks:\n  - " + task + "\n");
  };
  expectRefused(scenarioWith("type.yaml", "{name: a, type: reachh, level: 0}"),
                {"type.yaml:3", "reachh"});
  expectRefused(scenarioWith("role.yaml", "{name: a, type: position, frame: tail, level: 0}"),
                {"role.yaml:3", "'tail'"});
  expectRefused(
      scenarioWith("pair.yaml", "{name: a, type: distance, pair: [head, head], level: 0}"),
      {"pair.yaml:3", "not checked"});
  expectRefused(scenarioWith("field.yaml", "{name: a, type: com, level: 0, gian: 2}"),
                {"field.yaml:3", "gian"});
  // A field of another task type is refused, not ignored.
  expectRefused(scenarioWith("posture-axes.yaml", "{name: a, type: posture, level: 0, axes: [x]}"),
                {"posture-axes.yaml:3", "axes", "not used by a posture task",
                 "name, type, level, gain, joints, target"});
  expectRefused(
      scenarioWith("collision-margin.yaml", "{name: a, type: collision, level: 0, margin: 0.1}"),
      {"collision-margin.yaml:3", "margin", "not used by a collision task"});
  expectRefused(scenarioWith("com-frame.yaml", "{name: a, type: com, level: 0, frame: head}"),
                {"com-frame.yaml:3", "frame", "not used by a com task"});
  // A target names one place, and only what its task can take.
  expectRefused(scenarioWith("two-places.yaml",
                             "{name: a, type: position, frame: right_gripper, level: 0, "
                             "target: {position: [0.3, 0, 1], offset: [0.1, 0, 0]}}"),
                {"two-places.yaml:3", "target.position", "takes no offset, frame or obstacle"});
  expectRefused(scenarioWith("posture-point.yaml",
                             "{name: a, type: posture, level: 0, target: {offset: [0.1, 0, 0]}}"),
                {"posture-point.yaml:3", "a posture's target is current or reference"});
  expectRefused(
      scenarioWith("com-rpy.yaml", "{name: a, type: com, level: 0, target: {rpy: [0, 0, 1]}}"),
      {"com-rpy.yaml:3", "target.rpy", "a com target is a point: it has no rotation"});
  expectRefused(
      scenarioWith("com-turn.yaml", "{name: a, type: com, level: 0, target: {turn: [0, 0, 1]}}"),
      {"com-turn.yaml:3", "target.turn", "a com target is a point: it has no rotation"});
  expectRefused(scenarioWith("rpy-turn.yaml",
                             "{name: a, type: orientation, frame: right_gripper, level: 0, "
                             "target: {rpy: [0, 0, 1], turn: [0, 0, 1]}}"),
                {"rpy-turn.yaml:3", "target.turn", "rpy (absolute) or turn (relative), not both"});
  // A key twice in one mapping (yaml-cpp keeps both, a lookup finds the first) and a step name
  // twice (`after`, `reached` and steps_reached name steps).
  expectRefused("--scenario " + writeFile(dir, "twice.yaml",
                                          "name: x\nduration: 1\nduration: 2\ntasks:\n"
                                          "  - {name: posture, type: posture, level: 0}\n"),
                {"twice.yaml:3", "duration: appears twice in one mapping"});
  expectRefused(
      "--scenario " + writeFile(dir, "step-twice.yaml",
                                "name: x\ntasks:\n  - {name: posture, type: posture, level: 0}\n"
                                "steps:\n"
                                "  - {name: a, when: {time: 0.1}, do: [{remove: posture}]}\n"
                                "  - {name: a, when: {time: 0.2}, do: [{remove: posture}]}\n"),
      {"step-twice.yaml:6", "steps[1].name", "step name 'a' used twice"});
  // The same for a target moved by a step, which names its task only by name.
  const auto moved = [&](const std::string& name, const std::string& action) {
    return "--scenario " + writeFile(dir, name,
                                     "name: x\ntasks:\n"
                                     "  - {name: com, type: com, level: 0}\n"
                                     "  - {name: posture, type: posture, level: 1}\n"
                                     "steps:\n  - name: move\n    when: {time: 0.1}\n"
                                     "    do:\n      - " +
                                         action + "\n");
  };
  expectRefused(moved("move-com-rpy.yaml", "move_target: {name: com, target: {rpy: [0, 0, 1]}}"),
                {"move-com-rpy.yaml:9", "a com target is a point: it has no rotation"});
  expectRefused(
      moved("move-posture.yaml", "move_target: {name: posture, target: {offset: [0.1, 0, 0]}}"),
      {"move-posture.yaml:9", "a posture's target is current or reference"});
  expectRefused("--proximity-lag 3", {"staleness"});
  // An output folder that cannot be written is refused before the run, not after it.
  expectRefused("--out /proc/clearance-sim-out", {"--out /proc/clearance-sim-out", "cannot write"});
  expectRefused("--event grasp", {"NAME@T"});

  // A misspelt section is refused, not ignored.
  std::ifstream in(deployment("humanoid"));
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  yaml.replace(yaml.find("\ncontrol:"), 9, "\ncontroler:");
  yaml.replace(yaml.find("../robots"), 9, testing::sourceDir() + "/config/robots");
  yaml.replace(yaml.find("../scenarios"), 12, testing::sourceDir() + "/config/scenarios");
  expectRefused("", {"controler"}, writeFile(dir, "deploy.yaml", yaml));

  // The joint clamping's settings: a boolean, and a deceleration the joints can have.
  yaml.replace(yaml.find("\ncontroler:"), 11, "\ncontrol:");
  const auto at = yaml.find("\ncontrol:\n") + 10;
  expectRefused("", {"deploy-clamp.yaml", "control.joint_clamping", "'maybe'", "true or false"},
                writeFile(dir, "deploy-clamp.yaml",
                          yaml.substr(0, at) + "  joint_clamping: maybe\n" + yaml.substr(at)));
  expectRefused("", {"control.clamp_deceleration", "at most control.max_acceleration"},
                writeFile(dir, "deploy-decel.yaml",
                          yaml.substr(0, at) + "  clamp_deceleration: 30.0\n" + yaml.substr(at)));
}

}  // namespace
}  // namespace clearance
