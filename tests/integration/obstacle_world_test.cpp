// The obstacle world across processes: a sphere published mid-run by another app
// (`clearance pub obstacle add`, which exits right after) is checked by proximity and avoided by
// the controller; it survives that app's exit and a kill -9 and restart of proximity (the
// restarted proximity gets it back from the sequencer's transient-local "world keeper" writer);
// `pub obstacle remove` takes it out of the frames.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "service_harness.hpp"

namespace clearance {
namespace {

using nlohmann::json;
using testing::Services;

class ObstacleWorld : public ::testing::Test {
 protected:
  // proximity is killed with SIGKILL: its peers' ports keep its reference (shm_clean.hpp).
  void TearDown() override { testing::runCommand(testing::cli() + " shm clean"); }
};

struct ObstacleView {
  bool named = false;  // in the frame's obstacle_names
  int pairs = 0;       // body-obstacle pairs with it
  double min_distance = std::numeric_limits<double>::infinity();
};

ObstacleView view(const json& frame, const std::string& name) {
  ObstacleView v;
  const auto& names = frame["obstacle_names"];
  for (const auto& p : frame["pairs"]) {
    const int slot = p["obstacle_slot"].get<int>();
    if (p["body_b"].get<int>() >= 0 || slot < 0 || slot >= static_cast<int>(names.size())) continue;
    if (names[static_cast<std::size_t>(slot)] != name) continue;
    ++v.pairs;
    v.min_distance = std::min(v.min_distance, p["distance"].get<double>());
  }
  for (const auto& n : names)
    v.named = v.named || n == name;
  return v;
}

// The restart part failed in 5 of 8 runs until `pub obstacle add` waited for the world keeper:
// the app wrote as soon as proximity's reader matched and exited before the sequencer's reader
// had, so only the proximity it then killed ever held box1.
TEST_F(ObstacleWorld, PublishedObstacleIsAvoidedAndSurvivesThePublisherAndAProximityRestart) {
  const int domain = testing::testDomain(32);
  const std::string deployment = testing::sourceDir() + "/config/deployments/humanoid.yaml";
  const std::string dir = testing::makeTempDir("obstacle-world");
  Services services(domain, deployment, testing::writeHoldScenario(dir), dir);
  std::string why;
  ASSERT_TRUE(services.startAll(why)) << why;
  ASSERT_TRUE(services.waitAlive(why)) << why;
  const std::string env = testing::shellEnv(domain);
  const std::string cli = testing::cli();

  const auto frames = [&](int count, double timeout) {
    return testing::jsonLines(testing::runCommand(env + cli + " echo proximity --config " +
                                                  deployment + " --count " + std::to_string(count) +
                                                  " --timeout " + std::to_string(timeout))
                                  .output);
  };

  // Where the right gripper is: the robot's state, through the model's forward kinematics.
  const auto states =
      testing::jsonLines(testing::runCommand(env + cli + " echo robot_state --config " +
                                             deployment + " --count 1 --timeout 5")
                             .output);
  ASSERT_EQ(states.size(), 1u);
  std::string q;
  for (const auto& x : states[0]["q"])
    q += (q.empty() ? "" : ",") + std::to_string(x.get<double>());
  const auto fk = testing::runCommand(cli + " fk --config " + deployment + " --q " + q + " --json");
  ASSERT_EQ(fk.exit_code, 0) << fk.output;
  const json hand = json::parse(fk.output)["frames"]["r_gripper_link"]["position"];
  // 10 cm in front of the hand (world x), 5 cm radius, activation distance 3 cm: held back there,
  // the hand stays inside the monitoring distance (10 cm), so its pairs are in every frame.
  const double bx = hand[0].get<double>() + 0.10, by = hand[1].get<double>(),
               bz = hand[2].get<double>();
  const std::string position =
      std::to_string(bx) + "," + std::to_string(by) + "," + std::to_string(bz);

  const auto add =
      testing::runCommand(env + cli + " pub obstacle add --config " + deployment +
                              " --name box1 --radius 0.05 --activation 0.03 --position " + position,
                          true);
  ASSERT_EQ(add.exit_code, 0) << add.output;  // the pub process has exited

  // Proximity checks it: pairs with box1 in its frames (poll: the frames before the sample
  // landed do not have it).
  const auto waitFor = [&](bool present, ObstacleView& last) {
    const auto deadline = testing::SteadyClock::now() + std::chrono::seconds(10);
    while (testing::SteadyClock::now() < deadline) {
      const auto f = frames(1, 3);
      if (f.empty()) continue;
      last = view(f.back(), "box1");
      if (present ? (last.named && last.pairs > 0) : !last.named) return true;
    }
    return false;
  };
  ObstacleView seen;
  ASSERT_TRUE(waitFor(true, seen))
      << "box1 never in the frames (named " << seen.named << ", pairs " << seen.pairs << ")";
  EXPECT_GT(seen.min_distance, 0.0);

  // The hand reaches 20 cm forward, straight through the sphere: held back, never inside it.
  testing::Child watch;
  const std::string watch_log = dir + "/watch.jsonl";
  ASSERT_TRUE(watch.start({cli, "echo", "proximity", "--config", deployment, "--timeout", "4"},
                          domain, watch_log));
  // The echo has discovered proximity once it printed a frame.
  const auto deadline = testing::SteadyClock::now() + std::chrono::seconds(5);
  while (testing::readFile(watch_log).find('\n') == std::string::npos &&
         testing::SteadyClock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const auto reach = testing::runCommand(
      env + cli + " pub task push --config " + deployment +
          " --spec '{\"name\":\"reach\",\"type\":\"position\",\"frame\":\"right_gripper\","
          "\"level\":2,\"gain\":1.0,\"target\":{\"offset\":[0.2,0,0]}}'",
      true);
  ASSERT_EQ(reach.exit_code, 0) << reach.output;
  EXPECT_NE(watch.wait(std::chrono::seconds(8)), -1) << "the watching echo did not end";
  const auto watched = testing::jsonLines(testing::readFile(watch_log));
  double min_distance = std::numeric_limits<double>::infinity();
  int with_box = 0;
  for (const auto& f : watched) {
    const ObstacleView v = view(f, "box1");
    if (v.pairs == 0) continue;
    ++with_box;
    min_distance = std::min(min_distance, v.min_distance);
  }
  std::cout << "[ obstacle ] " << watched.size() << " frames while reaching, " << with_box
            << " with box1 pairs, min distance " << min_distance << " m\n";
  EXPECT_GT(watched.size(), 100u);  // 200 Hz; the echo's reader keeps the last frame only
  EXPECT_EQ(with_box, static_cast<int>(watched.size()));
  EXPECT_GT(min_distance, 0.0) << "the hand went into box1";
  EXPECT_LT(min_distance, 0.03 + 0.005) << "the hand never came up to box1's activation distance";

  // kill -9 proximity and start it again, same binary and arguments: the new one has box1
  // (nobody but the sequencer's writer holds it now).
  services.kill9("proximity");
  ASSERT_TRUE(services.start("proximity", why)) << why;
  seen = {};
  ASSERT_TRUE(waitFor(true, seen)) << "the restarted proximity never had box1 (named " << seen.named
                                   << ", pairs " << seen.pairs << ")";
  EXPECT_GT(seen.min_distance, 0.0);
  EXPECT_NE(testing::readFile(services.logOf("proximity")).find("obstacle 'box1' (sphere) added"),
            std::string::npos);

  // Removed: out of the frames.
  const auto remove = testing::runCommand(
      env + cli + " pub obstacle remove --config " + deployment + " --name box1", true);
  ASSERT_EQ(remove.exit_code, 0) << remove.output;
  seen = {};
  EXPECT_TRUE(waitFor(false, seen))
      << "box1 still in the frames after remove (pairs " << seen.pairs << ")";
  // The deployment's ball stays.
  const auto f = frames(1, 3);
  ASSERT_FALSE(f.empty());
  EXPECT_TRUE(view(f.back(), "ball").named);
  std::string dead;
  EXPECT_TRUE(services.allRunning(dead)) << "died: " << dead;
}

}  // namespace
}  // namespace clearance
