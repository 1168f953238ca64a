// Real faults in the distributed run: a service killed with SIGKILL, no clean exit.
//  - the controller dies while the hand moves: robot-state coasts to rest, each state's velocity
//    at most q̈_max·dt from the previous one, never NaN; Fast DDS's shared memory the dead
//    process left is cleaned by `clearance shm clean` (`fastdds shm clean` + orphan ports).
//  - robot-state dies: the controller's status reports no_state within 3 of its periods (+1).
//  - proximity dies mid-motion: the command ramps to zero, each step <= q̈_max·dt; restarted, the
//    motion resumes from rest, each step <= q̈_max·dt.
#include <gtest/gtest.h>

#include <cmath>

#include "service_harness.hpp"

namespace clearance {
namespace {

using nlohmann::json;
using testing::Services;

constexpr double kDt = 0.005;              // humanoid.yaml: control.rate_hz 200
constexpr double kMaxAcceleration = 20.0;  // control.max_acceleration

std::int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             testing::SteadyClock::now().time_since_epoch())
      .count();
}

class Faults : public ::testing::Test {
 protected:
  void SetUp() override { shm_before_ = testing::fastddsShmNames(); }
  void TearDown() override { testing::runCommand(testing::cli() + " shm clean"); }

  /// After every process of the test ended: `clearance shm clean` (what the launcher runs after
  /// a crash) leaves no Fast DDS file of the test behind. A file is the test's when it is new
  /// since SetUp and no live process maps it (the host may run other DDS processes meanwhile).
  /// Fast DDS 2.9 leaves one kind that `fastdds shm clean` alone cannot see: a port the killed
  /// process had opened to send to (a survivor's listening port) keeps the dead sender's
  /// reference, so its owner's clean exit removes its _el lock file but not the port. Those must
  /// be reported as orphans, and be gone with everything else of the test.
  void expectShmCleaned(const std::set<std::string>& victim_mapped) {
    const auto unlocked_survivor_ports = [&] {
      std::set<std::string> out;
      for (const std::string& f : testing::fastddsShmNames())
        if (f.rfind("fastrtps_port", 0) == 0 && f.find('_', 13) == std::string::npos &&
            victim_mapped.count(f) && !shm_before_.count(f) &&
            !std::filesystem::exists("/dev/shm/" + f + "_el"))
          out.insert(f);
      return out;
    }();
    const auto run = testing::runCommand(testing::cli() + " shm clean --json", true);
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const auto lines = testing::jsonLines(run.output);
    ASSERT_EQ(lines.size(), 1u) << run.output;
    std::set<std::string> reported;
    for (const auto& p : lines[0]["orphan_ports"])
      reported.insert(p.get<std::string>());
    for (const auto& f : unlocked_survivor_ports)
      EXPECT_TRUE(reported.count(f)) << f << " has no _el lock but was not reported as an orphan";
    const std::set<std::string> live = testing::shmFilesMappedByAnyProcess();
    int left = 0;
    for (const std::string& f : testing::fastddsShmNames()) {
      if (shm_before_.count(f) || live.count(f)) continue;
      ++left;
      ADD_FAILURE() << "/dev/shm/" << f << " is left after `clearance shm clean`";
    }
    std::cout << "[ shm ] " << unlocked_survivor_ports.size()
              << " survivor ports without their lock after the kill, " << reported.size()
              << " orphans cleaned, " << left << " test files left\n";
  }

  std::set<std::string> shm_before_;
};

/// Waits until `log` holds at least `lines` lines.
bool waitLines(const std::string& log, int lines, std::chrono::milliseconds timeout) {
  const auto deadline = testing::SteadyClock::now() + timeout;
  while (testing::SteadyClock::now() < deadline) {
    const std::string text = testing::readFile(log);
    if (std::count(text.begin(), text.end(), '\n') >= lines) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

double maxAbs(const json& v) {
  double m = 0;
  for (const auto& x : v)
    m = std::max(m, std::abs(x.get<double>()));
  return m;
}

/// Polls the JSON lines of `log` until the newest has some joint velocity `v` above `threshold`
/// (rad/s), or `timeout` passes.
bool waitMoving(const std::string& log, double threshold, std::chrono::milliseconds timeout) {
  for (const auto deadline = testing::SteadyClock::now() + timeout;
       testing::SteadyClock::now() < deadline;) {
    const auto lines = testing::jsonLines(testing::readFile(log));
    if (!lines.empty() && maxAbs(lines.back()["v"]) > threshold) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

TEST_F(Faults, ControllerKilledRobotStateRampsToRest) {
  const int domain = testing::testDomain(33);
  const std::string deployment = testing::sourceDir() + "/config/deployments/humanoid.yaml";
  const std::string dir = testing::makeTempDir("fault-controller");
  std::set<std::string> victim_mapped;
  {
    Services services(domain, deployment, testing::writeHoldScenario(dir), dir);
    std::string why;
    ASSERT_TRUE(services.startAll(why)) << why;
    ASSERT_TRUE(services.waitAlive(why)) << why;
    const std::string env = testing::shellEnv(domain), cli = testing::cli();

    testing::Child watch;
    const std::string log = dir + "/states.jsonl";
    ASSERT_TRUE(watch.start({cli, "echo", "robot_state", "--config", deployment, "--timeout", "6"},
                            domain, log));
    ASSERT_TRUE(waitLines(log, 1, std::chrono::seconds(5))) << "no robot_state";
    // The right hand moves: a reach 25 cm forward and 10 cm up.
    const auto reach = testing::runCommand(
        env + cli + " pub task push --config " + deployment +
            " --spec '{\"name\":\"reach\",\"type\":\"position\",\"frame\":\"right_gripper\","
            "\"level\":2,\"gain\":2.0,\"target\":{\"offset\":[0.25,0,0.1]}}'",
        true);
    ASSERT_EQ(reach.exit_code, 0) << reach.output;
    // Moving: a state with some joint above 0.1 rad/s.
    ASSERT_TRUE(waitMoving(log, 0.1, std::chrono::seconds(2))) << "the robot never moved";
    victim_mapped = testing::mappedShmFiles(services.pid("controller"));
    const std::int64_t kill_ns = nowNs();
    services.kill9("controller");
    // One second of states after the kill. In 2 of about 8 whole-suite runs (and in none of about
    // ten runs of this test alone, nor of the ten suites before) the echo saw fewer than 200 states
    // within 3 s of the kill; the gaps printed below are there to tell a stalled robot-state
    // loop (stamps far apart, consecutive seq) from a stalled stream (seq jumps). Until that is
    // known, the test waits up to 10 s and still requires the ramp below.
    ASSERT_TRUE(waitLines(log,
                          static_cast<int>(testing::jsonLines(testing::readFile(log)).size()) + 200,
                          std::chrono::seconds(10)));
    watch.stop();

    const auto states = testing::jsonLines(testing::readFile(log));
    const double bound = kMaxAcceleration * kDt + 1e-9;
    double worst = 0, peak = 0;
    int steps = 0, after = 0;
    std::int64_t stamp_gap = 0;
    std::uint64_t seq_gap = 0;
    const json* previous = nullptr;
    const json* last = nullptr;
    for (const auto& s : states) {
      if (s["stamp_ns"].get<std::int64_t>() < kill_ns) {
        previous = &s;
        continue;
      }
      ++after;
      if (previous) {
        stamp_gap = std::max(stamp_gap, s["stamp_ns"].get<std::int64_t>() -
                                            (*previous)["stamp_ns"].get<std::int64_t>());
        seq_gap = std::max(seq_gap,
                           s["seq"].get<std::uint64_t>() - (*previous)["seq"].get<std::uint64_t>());
      }
      for (const auto& x : s["v"])
        ASSERT_TRUE(x.is_number() && std::isfinite(x.get<double>())) << "NaN in " << s.dump();
      // Compare consecutive states only (best effort: the echo may miss one).
      if (previous &&
          s["seq"].get<std::uint64_t>() == (*previous)["seq"].get<std::uint64_t>() + 1) {
        ++steps;
        for (std::size_t i = 0; i < s["v"].size(); ++i)
          worst = std::max(worst,
                           std::abs(s["v"][i].get<double>() - (*previous)["v"][i].get<double>()));
      }
      if (!last) peak = maxAbs(s["v"]);
      previous = &s;
      last = &s;
    }
    std::cout << "[ fault ] " << after << " states after the kill, " << steps
              << " consecutive steps, |v| at the kill " << peak << " rad/s, worst step " << worst
              << " (bound " << bound << "); largest gap " << stamp_gap * 1e-6 << " ms, " << seq_gap
              << " states\n";
    ASSERT_NE(last, nullptr);
    EXPECT_GT(after, 150);
    EXPECT_GT(steps, 100);
    EXPECT_GT(peak, 0.1);
    EXPECT_LE(worst, bound);
    EXPECT_EQ(maxAbs((*last)["v"]), 0.0) << "not at rest a second after the kill: " << last->dump();
    std::string dead;
    services.allRunning(dead);
    EXPECT_EQ(dead, "controller ");
  }
  // The services stopped; the dead controller's segments are what `clearance shm clean` removes.
  expectShmCleaned(victim_mapped);
}

TEST_F(Faults, RobotStateKilledControllerReportsNoStateWithinThreePeriods) {
  const int domain = testing::testDomain(34);
  const std::string deployment = testing::sourceDir() + "/config/deployments/humanoid.yaml";
  const std::string dir = testing::makeTempDir("fault-robot-state");
  std::set<std::string> victim_mapped;
  {
    Services services(domain, deployment, testing::writeHoldScenario(dir), dir);
    std::string why;
    ASSERT_TRUE(services.startAll(why)) << why;
    ASSERT_TRUE(services.waitAlive(why)) << why;
    const std::string cli = testing::cli();

    testing::Child watch;
    const std::string log = dir + "/status.jsonl";
    ASSERT_TRUE(watch.start(
        {cli, "echo", "controller_status", "--config", deployment, "--timeout", "5"}, domain, log));
    ASSERT_TRUE(waitLines(log, 100, std::chrono::seconds(5))) << "no controller_status";
    victim_mapped = testing::mappedShmFiles(services.pid("robot_state"));
    const std::int64_t kill_ns = nowNs();
    services.kill9("robot_state");
    // Half a second of statuses after the kill: the controller still publishes one per period.
    ASSERT_TRUE(waitLines(log,
                          static_cast<int>(testing::jsonLines(testing::readFile(log)).size()) + 100,
                          std::chrono::seconds(3)))
        << "the controller stopped publishing its status without states";
    watch.stop();

    const auto statuses = testing::jsonLines(testing::readFile(log));
    // The last state the controller saw, the last status of a fresh state (its first status
    // with that state_seq), and the first no_state after the kill.
    std::uint64_t last_state = 0;
    for (const auto& s : statuses)
      last_state = std::max(last_state, s["state_seq"].get<std::uint64_t>());
    const json* fresh = nullptr;
    const json* first_no_state = nullptr;
    bool contiguous = true;
    std::uint64_t previous_seq = 0;
    for (const auto& s : statuses) {
      const std::uint64_t seq = s["seq"].get<std::uint64_t>();
      if (fresh && !first_no_state && seq != previous_seq + 1) contiguous = false;
      previous_seq = seq;
      if (!fresh && s["state_seq"].get<std::uint64_t>() == last_state) fresh = &s;
      if (s["safety"] == "no_state" && !first_no_state) {
        first_no_state = &s;
        EXPECT_GE(s["stamp_ns"].get<std::int64_t>(), kill_ns) << "no_state before the kill";
      }
    }
    ASSERT_NE(fresh, nullptr);
    ASSERT_NE(first_no_state, nullptr) << "no no_state after the kill";
    ASSERT_TRUE(contiguous) << "the echo missed a status between the last state and no_state";
    const auto periods =
        (*first_no_state)["seq"].get<std::uint64_t>() - (*fresh)["seq"].get<std::uint64_t>();
    const double after_fresh_ms =
        static_cast<double>((*first_no_state)["stamp_ns"].get<std::int64_t>() -
                            (*fresh)["stamp_ns"].get<std::int64_t>()) *
        1e-6;
    const double after_kill_ms =
        static_cast<double>((*first_no_state)["stamp_ns"].get<std::int64_t>() - kill_ns) * 1e-6;
    std::cout << "[ fault ] no_state " << periods << " statuses (" << after_fresh_ms
              << " ms) after the last fresh state, " << after_kill_ms << " ms after the kill\n";
    EXPECT_LE(periods, 4u);  // 3 periods + 1 of slack
    EXPECT_GE(periods, 3u);  // not before the bound either
    EXPECT_LE(after_fresh_ms, 4 * kDt * 1e3 + 5.0);
    EXPECT_LE(after_kill_ms, 4 * kDt * 1e3 + 5.0);
    // no_state holds while there are no states, and the stack is kept.
    const json& final_status = statuses.back();
    EXPECT_EQ(final_status["safety"], "no_state");
    EXPECT_EQ(final_status["tasks"].size(), 6u);
    std::string dead;
    services.allRunning(dead);
    EXPECT_EQ(dead, "robot_state ");
  }
  expectShmCleaned(victim_mapped);
}

/// Steps of the joint command stream: consecutive commands (by seq) only; the largest change of
/// any joint, and whether a NaN appeared.
struct CommandSteps {
  double worst = 0;
  int steps = 0;
  bool nan = false;
};
CommandSteps commandSteps(const std::vector<json>& commands, std::int64_t from_ns,
                          std::int64_t to_ns) {
  CommandSteps r;
  const json* previous = nullptr;
  for (const auto& c : commands) {
    const std::int64_t t = c["stamp_ns"].get<std::int64_t>();
    if (t < from_ns || t > to_ns) continue;
    for (const auto& x : c["v"])
      if (!x.is_number() || !std::isfinite(x.get<double>())) r.nan = true;
    if (previous && c["seq"].get<std::uint64_t>() == (*previous)["seq"].get<std::uint64_t>() + 1) {
      ++r.steps;
      for (std::size_t i = 0; i < c["v"].size(); ++i)
        r.worst = std::max(r.worst,
                           std::abs(c["v"][i].get<double>() - (*previous)["v"][i].get<double>()));
    }
    previous = &c;
  }
  return r;
}

TEST_F(Faults, ProximityKilledMidMotionStopsSmoothlyAndResumesWhenRestarted) {
  const int domain = testing::testDomain(36);
  const std::string deployment = testing::sourceDir() + "/config/deployments/humanoid.yaml";
  const std::string dir = testing::makeTempDir("fault-proximity");
  std::set<std::string> victim_mapped;
  {
    Services services(domain, deployment, testing::writeHoldScenario(dir), dir);
    std::string why;
    ASSERT_TRUE(services.startAll(why)) << why;
    ASSERT_TRUE(services.waitAlive(why)) << why;
    const std::string env = testing::shellEnv(domain), cli = testing::cli();
    testing::Child watch;
    const std::string log = dir + "/commands.jsonl";
    ASSERT_TRUE(watch.start(
        {cli, "echo", "joint_command", "--config", deployment, "--timeout", "12"}, domain, log));
    ASSERT_TRUE(waitLines(log, 1, std::chrono::seconds(5))) << "no joint_command";
    // A slow reach that is still going when proximity dies, and after it comes back.
    const auto reach = testing::runCommand(
        env + cli + " pub task push --config " + deployment +
            " --spec '{\"name\":\"reach\",\"type\":\"position\",\"frame\":\"right_gripper\","
            "\"level\":2,\"gain\":0.5,\"target\":{\"offset\":[0.2,0,0.15]}}'",
        true);
    ASSERT_EQ(reach.exit_code, 0) << reach.output;
    ASSERT_TRUE(waitMoving(log, 0.05, std::chrono::seconds(3))) << "the robot never moved";
    const std::int64_t kill_ns = nowNs();
    victim_mapped = testing::mappedShmFiles(services.pid("proximity"));
    services.kill9("proximity");
    // Stale proximity frames: the controller ramps to zero within the stop ramp (0.1 s, or longer
    // for the fastest joint: at most 0.33 · its limit / q̈_max) and holds.
    bool held = false;
    std::int64_t held_ns = 0;
    for (auto deadline = testing::SteadyClock::now() + std::chrono::seconds(3);
         !held && testing::SteadyClock::now() < deadline;) {
      const auto lines = testing::jsonLines(testing::readFile(log));
      if (!lines.empty() && lines.back()["stamp_ns"].get<std::int64_t>() > kill_ns &&
          maxAbs(lines.back()["v"]) == 0.0) {
        held = true;
        held_ns = lines.back()["stamp_ns"].get<std::int64_t>();
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    }
    ASSERT_TRUE(held) << "the command never reached zero after proximity died";
    const double stop_s = static_cast<double>(held_ns - kill_ns) * 1e-9;
    // Restart: frames again, and the controller resumes from rest through the transition law.
    ASSERT_TRUE(services.start("proximity", why)) << why;
    const std::int64_t restart_ns = nowNs();
    bool resumed = false;
    for (auto deadline = testing::SteadyClock::now() + std::chrono::seconds(5);
         !resumed && testing::SteadyClock::now() < deadline;) {
      const auto lines = testing::jsonLines(testing::readFile(log));
      if (!lines.empty() && lines.back()["stamp_ns"].get<std::int64_t>() > restart_ns &&
          maxAbs(lines.back()["v"]) > 0.01)
        resumed = true;
      else
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ASSERT_TRUE(resumed) << "no motion after proximity came back";
    // Record 60 more commands of the resumption.
    ASSERT_TRUE(waitLines(log,
                          static_cast<int>(testing::jsonLines(testing::readFile(log)).size()) + 60,
                          std::chrono::seconds(3)));
    watch.stop();
    const auto commands = testing::jsonLines(testing::readFile(log));
    const CommandSteps stop = commandSteps(commands, kill_ns, restart_ns);
    const CommandSteps resume = commandSteps(commands, restart_ns, nowNs());
    const double bound = kMaxAcceleration * kDt + 1e-9;
    std::cout << "[ fault ] proximity killed: command at zero " << stop_s << " s later ("
              << stop.steps << " steps, largest " << stop.worst
              << " rad/s); resumed with steps up to " << resume.worst << " rad/s over "
              << resume.steps << " steps\n";
    EXPECT_FALSE(stop.nan);
    EXPECT_FALSE(resume.nan);
    EXPECT_GT(stop.steps, 10);
    EXPECT_LE(stop.worst, bound);
    EXPECT_LE(stop_s, 0.5);  // the ramp (at most 0.33 of the fastest limit / q̈_max) + detection
    EXPECT_GT(resume.steps, 10);
    EXPECT_LE(resume.worst, bound);
    std::string dead;
    EXPECT_TRUE(services.allRunning(dead)) << dead;
  }
  // The services stopped; the killed proximity's and the restarted one's files must be gone.
  expectShmCleaned(victim_mapped);
}

}  // namespace
}  // namespace clearance
