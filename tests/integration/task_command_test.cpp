// Task commands from another app (`clearance pub task`) against the four services: every
// malformed command is refused with its reason and leaves the controller's stack as it was; a
// valid one is accepted and appears in the stack. Some malformed commands never reach the
// controller: the CLI refuses them first (exit 2), which is asserted too.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "service_harness.hpp"

namespace clearance {
namespace {

using nlohmann::json;
using testing::Services;

class TaskCommands : public ::testing::Test {
 protected:
  void TearDown() override { testing::runCommand("fastdds shm clean"); }
};

std::string quote(const std::string& s) {
  return "'" + s + "'";
}

/// The stack's task names in one controller status.
std::vector<std::string> stackNames(const json& status) {
  std::vector<std::string> names;
  for (const auto& t : status["tasks"])
    names.push_back(t["name"].get<std::string>());
  return names;
}

TEST_F(TaskCommands, MalformedCommandsAreRefusedWithTheirReasonAndChangeNothing) {
  const int domain = testing::testDomain(31);
  const std::string deployment = testing::sourceDir() + "/config/deployments/humanoid.yaml";
  const std::string dir = testing::makeTempDir("task-commands");
  Services services(domain, deployment, testing::writeHoldScenario(dir), dir);
  std::string why;
  ASSERT_TRUE(services.startAll(why)) << why;
  ASSERT_TRUE(services.waitAlive(why)) << why;

  const std::string env = testing::shellEnv(domain);
  const auto status = [&]() -> json {
    const auto r = testing::runCommand(env + testing::cli() + " echo controller_status --config " +
                                       deployment + " --count 1 --timeout 5");
    const auto lines = testing::jsonLines(r.output);
    return lines.empty() ? json() : lines.back();
  };
  // The scenario's six tasks are in before anything else is sent.
  std::vector<std::string> before;
  const auto deadline = testing::SteadyClock::now() + std::chrono::seconds(10);
  while (testing::SteadyClock::now() < deadline) {
    const json s = status();
    if (!s.is_null()) before = stackNames(s);
    if (before.size() >= 6) break;
  }
  ASSERT_EQ(before.size(), 6u) << "the scenario's tasks never reached the stack";

  const auto push = [&](const std::string& spec) {
    return testing::runCommand(env + testing::cli() + " pub task push --config " + deployment +
                                   " --timeout 8 --spec " + quote(spec),
                               true);
  };
  struct Case {
    std::string what, spec;
    int exit_code;
    std::string reason;
  };
  const std::vector<Case> cases = {
      {"unknown task type", R"({"name":"bad_type","type":"teleport","level":2})", 3,
       "unknown task type 'teleport'"},
      {"unknown role or link in frame",
       R"({"name":"bad_frame","type":"position","frame":"tail","level":2,"target":{"offset":[0.1,0,0]}})",
       3, "'tail' is neither a role"},
      {"unknown body in a distance pair",
       R"({"name":"bad_pair","type":"distance","pair":["right_gripper","unicorn"],"target":0.05,"level":2})",
       3, "'unicorn' is not a role or link with a collision body"},
      // JSON has no inf or NaN: 1e400 overflows, and the CLI refuses the spec before sending it.
      // (The Cyclone client test sends a NaN gain straight over DDS.)
      {"non-finite gain", R"({"name":"bad_inf","type":"posture","level":4,"gain":1e400})", 2,
       "number overflow"},
      {"level beyond the maximum", R"({"name":"bad_level","type":"posture","level":9})", 3,
       "level 9 is beyond the maximum"},
      {"a field the type does not read",
       R"({"name":"bad_field","type":"posture","level":4,"axes":["x"]})", 3,
       "axes: not used by a posture task"},
      {"zero gain", R"({"name":"bad_gain0","type":"posture","level":4,"gain":0})", 3,
       "expected > 0"},
      {"negative gain", R"({"name":"bad_gainneg","type":"posture","level":4,"gain":-1})", 3,
       "expected a number >= 0"},
      // An orientation alone ({rpy} or {turn}, the current position) crosses the wire: the
      // controller refuses it on a point. (The rotation of {rpy} alone was once dropped there.)
      {"a turn on a point target",
       R"({"name":"bad_turn","type":"com","level":2,"target":{"turn":[0,0,0.5]}})", 3,
       "a com target is a point: it has no rotation"},
      {"an rpy alone on a point target",
       R"({"name":"bad_rpy","type":"com","level":2,"target":{"rpy":[0,0,0.5]}})", 3,
       "a com target is a point: it has no rotation"},
      // A wrong-length vector: the CLI's message type holds three numbers, it refuses first.
      {"offset of two numbers",
       R"({"name":"bad_offset","type":"position","frame":"right_gripper","offset":[0.1,0.2],"level":2})",
       2, "offset: expected [x, y, z]"},
  };
  // All at once (each `pub` is its own participant and waits for its own reply), then checked
  // one by one.
  std::string batch;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string out = dir + "/case" + std::to_string(i);
    batch += "(" + env + testing::cli() + " pub task push --config " + deployment +
             " --timeout 8 --spec " + quote(cases[i].spec) + " >" + out + ".txt 2>&1; echo $? >" +
             out + ".rc) & ";
  }
  testing::runCommand(batch + "wait");
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    testing::CommandResult r;
    r.output = testing::readFile(dir + "/case" + std::to_string(i) + ".txt");
    r.exit_code = std::atoi(testing::readFile(dir + "/case" + std::to_string(i) + ".rc").c_str());
    EXPECT_EQ(r.exit_code, c.exit_code) << c.what << ": " << r.output;
    EXPECT_NE(r.output.find(c.reason), std::string::npos)
        << c.what << ": expected '" << c.reason << "' in: " << r.output;
    if (c.exit_code == 3) {
      EXPECT_NE(r.output.find("refused"), std::string::npos) << r.output;
    }
  }
  // Nothing changed.
  const json after_refusals = status();
  ASSERT_FALSE(after_refusals.is_null());
  EXPECT_EQ(stackNames(after_refusals), before);

  // A valid push is accepted; the same name again is refused: it is in the stack.
  const std::string valid =
      R"({"name":"probe","type":"position","frame":"right_gripper","level":2,"gain":1.0,"target":"current"})";
  const auto ok = push(valid);
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(ok.output.find("accepted"), std::string::npos) << ok.output;
  const auto twice = push(valid);
  EXPECT_EQ(twice.exit_code, 3) << twice.output;
  EXPECT_NE(twice.output.find("a task named 'probe' is in the stack"), std::string::npos)
      << twice.output;

  const json last = status();
  ASSERT_FALSE(last.is_null());
  const auto names = stackNames(last);
  std::vector<std::string> expected = before;
  expected.push_back("probe");
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()),
            std::set<std::string>(expected.begin(), expected.end()));
  EXPECT_EQ(std::count(names.begin(), names.end(), "probe"), 1);
  for (const Case& c : cases) {
    const std::string name = json::parse(
        c.spec.find("1e400") == std::string::npos ? c.spec : R"({"name":"bad_inf"})")["name"];
    EXPECT_EQ(std::count(names.begin(), names.end(), name), 0) << name << " is in the stack";
  }
  EXPECT_EQ(last["safety"], "running") << last.dump();
  // The refusals are in the status's replies: the last 16, newest last; ours are the last ones.
  int refused = 0;
  for (const auto& r : last["replies"])
    if (!r["accepted"].get<bool>()) {
      ++refused;
      EXPECT_FALSE(r["reason"].get<std::string>().empty()) << r.dump();
    }
  // 9 malformed pushes that reached the controller and the duplicate.
  EXPECT_EQ(refused, 10) << last["replies"].dump();
  std::string dead;
  EXPECT_TRUE(services.allRunning(dead)) << "died: " << dead;
  // The obstacle quaternion case is not here: `clearance pub obstacle` always sends the identity
  // rotation (it has no option for one).
}

}  // namespace
}  // namespace clearance
