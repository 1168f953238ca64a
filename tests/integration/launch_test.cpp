// The distributed system as four real processes, through `clearance launch --record`: the ball
// scenario succeeds without collision and follows `clearance sim --proximity-lag 1`:
//  - the same `steps_reached` and `transitions` (the controller's stack events: commands,
//    constraint rows, resumptions) in the same order, each within 2 cycles, through the hold and
//    the start of the return swing; after it only constraint-row events, in either run;
//  - every frame's watched distance within 2 mm + 2·dt·max|δ̇| of the in-process run's, aligned
//    by state sequence (scenario time = (state seq − start seq)·dt in both), through the hold
//    and the start of the return swing; within 2 cm after it (see expectFollowsSim for why);
//  - the record keeps a histogram of the proximity lag.
// A second run has another DDS app send malformed task commands (NaN, infinity, unknown names,
// levels and gains out of range, a duplicate) and an obstacle with a non-unit quaternion
// mid-motion: each is refused with its reason, and the run still follows the clean one.
// A third has the controller killed with SIGKILL: the launcher reports it, stops the others
// and cleans the shared memory, so that none of the run's Fast DDS files is left.
// Each test runs on its own DDS domain with the loopback profiles (config/qos/test.xml) and
// cleans Fast DDS's shared memory afterwards.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "service_harness.hpp"

namespace clearance {
namespace {

using nlohmann::json;

constexpr double kDt = 0.005;  // humanoid.yaml: control.rate_hz 200
const char* const kWatched = "distance:right_gripper / ball";

std::string deploymentPath() {
  return testing::sourceDir() + "/config/deployments/humanoid.yaml";
}
std::string scenarioPath() {
  return testing::sourceDir() + "/config/scenarios/ball_obstacle.yaml";
}

/// The in-process reference run, once per test program.
struct SimRun {
  json summary;
  std::map<long, double> distance;  // step -> watched distance
  double max_rate = 0;              // max |δ̇| (m/s)
};
const SimRun& simRun() {
  static const SimRun run = [] {
    SimRun r;
    const std::string out = testing::makeTempDir("launch-ball-sim");
    const auto sim =
        testing::runCommand(testing::cli() + " sim --quiet --config " + deploymentPath() +
                            " --scenario " + scenarioPath() + " --proximity-lag 1 --out " + out);
    if (sim.exit_code != 0) return r;
    r.summary = json::parse(sim.output);
    double previous = std::nan("");
    for (const auto& row : testing::readCsv(out + "/timeseries.csv")) {
      const double d = std::stod(row.at(kWatched));
      if (std::isfinite(previous)) r.max_rate = std::max(r.max_rate, std::abs(d - previous) / kDt);
      previous = d;
      r.distance[std::lround(std::stod(row.at("time")) / kDt)] = d;
    }
    return r;
  }();
  return run;
}

/// The distributed record `out` follows the in-process run (the criteria at the top).
///
/// Two things the in-process run does not model end the comparison, and are printed:
///  - a safety stop. This 2-core VM stalls a whole core for up to 16 ms every few tens of seconds
///    (cyclictest, idle, SCHED_FIFO 90: p99 0.33 ms, max 16 ms); a stall longer than the
///    staleness bound (3 states, 15 ms) makes the controller stop smoothly and resume, as it must.
///    Before a stop everything is compared; after it, only that the run succeeds.
///  - the return swing's release of the ball. The scalar form's row (eq. 14-16) is
///    J' = Σ (δ_i − α) ∇δ_i / √V: as the pairs it holds settle at α, its direction is a ratio of
///    vanishing depths, so inputs that differ in the last bits (the distributed run's occasional
///    frame fresher than sim's lag of 1, a few % of the cycles) give directions that differ by
///    O(1). The hold and the swing itself are compared to the tolerance; from the swing on,
///    within 2 cm (up to 1.4 cm seen).
void expectFollowsSim(const std::string& out) {
  const SimRun& sim = simRun();
  ASSERT_FALSE(sim.summary.is_null()) << "clearance sim failed";
  std::ifstream in(out + "/summary.json");
  ASSERT_TRUE(in.good()) << "no summary in " << out;
  const json d = json::parse(in);
  EXPECT_TRUE(d["success"].get<bool>()) << d.dump(2);
  EXPECT_EQ(d["collisions"].get<int>(), 0);
  EXPECT_GT(d["frames"].get<int>(), 1000);
  EXPECT_FALSE(d["proximity_lag_histogram"].empty());
  std::cout << "[ launch ] latency " << d["latency_us"].dump() << ", lag "
            << d["proximity_lag_histogram"].dump() << ", deadline misses " << d["deadline_misses"]
            << ", coasted states " << d["coasted_states"] << ", max_dq_step " << d["max_dq_step"]
            << ", safety " << d["safety"].dump() << "\n";

  // The first safety stop, if any (the safety list starts with the state at the start).
  double stop_t = std::numeric_limits<double>::infinity();
  for (const auto& e : d["safety"])
    if (e["what"].get<std::string>().rfind("running", 0) != 0) {
      stop_t = e["t"].get<double>();
      std::cout << "[ launch ] safety stop at t = " << stop_t << " s (" << e["what"]
                << "): compared up to it\n";
      break;
    }

  const json& s = sim.summary;
  // The record holds every key of sim's summary (the distributed run adds its own) and the
  // same figures.
  for (const auto& [key, value] : s.items())
    EXPECT_TRUE(d.contains(key)) << "the record lacks sim's key '" << key << "'";
  EXPECT_EQ(d["solver"]["name"], s["solver"]["name"]);
  EXPECT_LE(d["support_foot_error"].get<double>(), 1e-3);
  for (const char* f : {"distances.svg", "errors.svg", "gradients.svg", "gradients.csv"})
    EXPECT_GT(testing::readFile(out + "/" + f).size(), 200u) << f;
  const double two_cycles = 2 * kDt + 1e-9;
  ASSERT_EQ(d["steps_reached"].size(), s["steps_reached"].size()) << d["steps_reached"].dump();
  for (std::size_t i = 0; i < s["steps_reached"].size(); ++i) {
    EXPECT_EQ(d["steps_reached"][i]["name"], s["steps_reached"][i]["name"]);
    EXPECT_NEAR(d["steps_reached"][i]["t"].get<double>(), s["steps_reached"][i]["t"].get<double>(),
                two_cycles);
  }
  // The transitions before the stop. Through the hold and the start of the swing: sim's, in
  // order, each within 2 cycles. After it a row lets its pair go once the pair has sat past α
  // for the leave confirmation, and where the pairs settle at α the two runs part in the last
  // bits (see above): the ball's release came 25 ms to 2.5 s apart between runs, or after the
  // end. So after the swing either run may hold constraint-row events (and a resume after a
  // safety stop), in any number; nothing else.
  const double swing_end = s["steps_reached"].back()["t"].get<double>() + 0.1;
  std::vector<json> ours, theirs;
  const auto late = [&](const json& transitions, std::vector<json>& early, const char* who) {
    for (const auto& e : transitions) {
      const double t = e["t"].get<double>();
      if (t >= stop_t) break;
      if (t < swing_end) {
        early.push_back(e);
        continue;
      }
      const std::string event = e["event"].get<std::string>();
      EXPECT_TRUE(event == "constraint row" || event == "resume") << who << ": " << e.dump();
      std::cout << "[ launch ] " << who << " after the swing: " << e.dump() << "\n";
    }
  };
  late(d["transitions"], ours, "distributed");
  late(s["transitions"], theirs, "sim");
  // The sequencer's start-up pushes may reach the controller over two cycles (CI saw the feet
  // one cycle before the rest): pushes within two cycles of each other count as one change.
  const auto coalesce = [&](std::vector<json>& events) {
    std::vector<json> merged;
    for (const auto& e : events) {
      const std::string event = e["event"].get<std::string>();
      if (!merged.empty() && event.rfind("push ", 0) == 0 &&
          merged.back()["event"].get<std::string>().rfind("push ", 0) == 0 &&
          e["t"].get<double>() - merged.back()["t"].get<double>() <= two_cycles) {
        merged.back()["event"] = merged.back()["event"].get<std::string>() + "; " + event;
        continue;
      }
      merged.push_back(e);
    }
    events = merged;
  };
  coalesce(ours);
  coalesce(theirs);
  const std::string both =
      "distributed " + d["transitions"].dump() + "\nsim " + s["transitions"].dump();
  ASSERT_EQ(ours.size(), theirs.size()) << both;
  for (std::size_t i = 0; i < theirs.size(); ++i) {
    EXPECT_EQ(ours[i]["event"], theirs[i]["event"]) << i << ": " << both;
    EXPECT_NEAR(ours[i]["t"].get<double>(), theirs[i]["t"].get<double>(), two_cycles) << both;
  }

  // Every frame before the stop, aligned by state sequence.
  const double return_t = s["steps_reached"].back()["t"].get<double>();
  const double tolerance = 2e-3 + 2 * kDt * sim.max_rate;
  double worst_hold = 0, worst_after = 0, worst_t = 0;
  int compared = 0, outside = 0;
  for (const auto& row : testing::readCsv(out + "/timeseries.csv")) {
    // The frame carries exact pairs only: beyond activation + proximity's margin the ball pair
    // is not in it (the record writes nan).
    if (row.at(kWatched).empty() || !std::isfinite(std::stod(row.at(kWatched)))) continue;
    const double t = std::stod(row.at("time"));
    if (t >= stop_t) break;
    const auto it = sim.distance.find(std::lround(t / kDt));
    if (it == sim.distance.end()) continue;
    const double diff = std::abs(std::stod(row.at(kWatched)) - it->second);
    ++compared;
    if (t < return_t + 0.1) {  // the hold, and the start of the swing
      if (!(diff <= tolerance)) ++outside;
      if (!(diff <= worst_hold)) worst_hold = diff, worst_t = t;
    } else {
      worst_after = std::max(worst_after, diff);
      EXPECT_LE(diff, 0.02) << "at t = " << t;
    }
  }
  std::cout << "[ launch ] " << compared
            << " frames aligned by state seq; to t = " << return_t + 0.1
            << " s the worst difference is " << worst_hold << " m at t = " << worst_t
            << " s (tolerance " << tolerance << " m = 2 mm + 2 dt max|ddelta/dt|, max "
            << sim.max_rate << " m/s); after it " << worst_after << " m\n";
  if (std::isinf(stop_t)) {
    EXPECT_GT(compared, 600);
  }
  EXPECT_EQ(outside, 0) << "frames beyond the tolerance; worst " << worst_hold
                        << " m at t = " << worst_t;
}

class Launch : public ::testing::Test {
 protected:
  void TearDown() override { testing::runCommand(testing::cli() + " shm clean"); }
};

/// The pid of `parent`'s child whose program is `program` (read from /proc), or -1.
pid_t childPid(pid_t parent, const std::string& program) {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/proc", ec)) {
    const std::string pid = e.path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(e.path() / "stat");
    std::string line;
    std::getline(stat, line);
    const auto close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid != parent) continue;
    std::ifstream cmdline(e.path() / "cmdline");
    std::string argv0;
    std::getline(cmdline, argv0, '\0');
    if (std::filesystem::path(argv0).filename() == program) return std::stoi(pid);
  }
  return -1;
}

TEST_F(Launch, ACrashedServiceStopsTheOthersAndItsSharedMemoryIsCleaned) {
  const int domain = testing::testDomain(38);
  const std::string dir = testing::makeTempDir("launch-crash");
  const auto shm_before = testing::fastddsShmNames();
  testing::Child launch;
  ASSERT_TRUE(launch.start({testing::cli(), "launch", "--config", deploymentPath(), "--scenario",
                            testing::writeHoldScenario(dir), "--timeout", "120"},
                           domain, dir + "/launch.log"));
  for (auto deadline = testing::SteadyClock::now() + std::chrono::seconds(120);
       testing::readFile(dir + "/launch.log").find("all four services ready") == std::string::npos;
       std::this_thread::sleep_for(std::chrono::milliseconds(20)))
    ASSERT_TRUE(testing::SteadyClock::now() < deadline && launch.running())
        << testing::readFile(dir + "/launch.log");
  // A second of 200 Hz traffic, so that the controller has opened its peers' ports.
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const pid_t controller = childPid(launch.pid(), "clearance-controller");
  ASSERT_GT(controller, 0) << "no clearance-controller child of the launcher";
  ASSERT_EQ(::kill(controller, SIGKILL), 0);
  const int code = launch.wait(std::chrono::seconds(30));
  const std::string log = testing::readFile(dir + "/launch.log");
  EXPECT_EQ(code, 1) << log;
  EXPECT_NE(log.find("clearance-controller was killed by signal 9"), std::string::npos) << log;
  EXPECT_NE(log.find("shared memory cleaned"), std::string::npos) << log;
  // Every Fast DDS file of the run is gone: what is left is older, or some live process's.
  const std::set<std::string> live = testing::shmFilesMappedByAnyProcess();
  for (const std::string& f : testing::fastddsShmNames())
    EXPECT_TRUE(shm_before.count(f) || live.count(f)) << "/dev/shm/" << f << " is left\n" << log;
}

// A record folder that cannot be written is refused before any service starts (exit 2, the
// folder named), not found unwritable at the end of the run.
TEST_F(Launch, AnUnwritableRecordFolderIsRefusedBeforeAnythingStarts) {
  const auto r = testing::runCommand(testing::cli() + " launch --config " + deploymentPath() +
                                         " --record /proc/clearance-launch-record --timeout 5",
                                     true);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--record /proc/clearance-launch-record: cannot write there"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("ready"), std::string::npos) << r.output;
}

TEST_F(Launch, BallScenarioAsFourProcessesFollowsTheInProcessRun) {
  const std::string out = testing::makeTempDir("launch-ball");
  const auto run = testing::runCommand(testing::shellEnv(testing::testDomain(30)) + testing::cli() +
                                           " launch --config " + deploymentPath() + " --scenario " +
                                           scenarioPath() + " --record " + out + " --timeout 120",
                                       true);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  expectFollowsSim(out);
  const json d = json::parse(testing::readFile(out + "/summary.json"));
  EXPECT_TRUE(d["refused_commands"].empty()) << d["refused_commands"].dump();
}

// The default deployment's own scenario (distance_head_gripper) as four processes: its distance
// task's pair is computed exactly only from the frame after the controller lists it, so its
// sample arrives a cycle or two after the push. That arrival is blended like a push (the run
// stepped q̇ by 0.36 rad/s there), and the task's first reported error is the true distance's
// (0.72 m from α0), not |α0| from before the sample. Then the turn must reach the controller
// through DDS (TargetSpec.has_turn) and turn the gripper.
TEST_F(Launch, DefaultScenarioStaysWithinTheStepBoundWhenItsPairArrivesLate) {
  const std::string out = testing::makeTempDir("launch-dhg");
  const auto run = testing::runCommand(testing::shellEnv(testing::testDomain(39)) + testing::cli() +
                                           " launch --config " + deploymentPath() + " --record " +
                                           out + " --timeout 120",
                                       true);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const json d = json::parse(testing::readFile(out + "/summary.json"));
  EXPECT_TRUE(d["success"].get<bool>()) << d["success_report"].dump();
  EXPECT_EQ(d["collisions"].get<int>(), 0);
  // q̈_max·dt is 0.1 rad/s. The in-process run with one frame of lag steps 0.086 at most; here
  // the frames' lag varies with the VM's scheduling, and the largest step was 0.102 in one of
  // six runs (a fresh clone's suite). The unblended arrival stepped 0.36:
  // the bound keeps room for the scheduling and none for that.
  EXPECT_LE(d["max_dq_step"].get<double>(), 1.5 * 20.0 * kDt);
  bool arrival = false;
  for (const auto& t : d["transitions"])
    arrival = arrival || t["event"] == "task data";
  EXPECT_TRUE(arrival) << d["transitions"].dump();
  std::map<std::string, json> tasks;
  for (const auto& t : d["tasks"])
    tasks[t["name"].get<std::string>()] = t;
  ASSERT_TRUE(tasks.count("head_gripper") && tasks.count("turn")) << d["tasks"].dump();
  EXPECT_GT(tasks["head_gripper"]["initial_error"].get<double>(), 0.5);
  EXPECT_LT(tasks["turn"]["final_error"].get<double>(),
            0.3 * tasks["turn"]["initial_error"].get<double>());
}

TEST_F(Launch, MalformedCommandsFromAnotherAppAreRefusedAndChangeNothing) {
  const int domain = testing::testDomain(37);
  const std::string out = testing::makeTempDir("launch-ball-bad");
  testing::Child launch;
  ASSERT_TRUE(launch.start({testing::cli(), "launch", "--config", deploymentPath(), "--scenario",
                            scenarioPath(), "--record", out, "--timeout", "120"},
                           domain, out + "/launch.log"));
  // The app starts once the hand is moving (the reach task is in the stack).
  const auto bad =
      testing::runCommand(testing::shellEnv(domain) + CLEARANCE_BAD_COMMANDS + " " +
                          testing::testQosProfiles() + " " + std::to_string(domain) + " reach");
  const int launched = launch.wait(std::chrono::seconds(120));
  ASSERT_EQ(launched, 0) << testing::readFile(out + "/launch.log");
  ASSERT_EQ(bad.exit_code, 0) << bad.output;

  const std::map<std::string, std::string> expected = {
      {"bad-type", "unknown task type 'teleport'"},
      {"bad-frame", "'tail' is neither a role"},
      {"bad-pair", "'unicorn' is not a role or link with a collision body"},
      {"bad-nan-gain", "finite"},
      {"bad-inf-target", "finite"},
      {"bad-level", "level 9 is beyond the maximum"},
      {"bad-zero-gain", "expected > 0"},
      {"bad-negative-gain", "gain"},
      {"bad-duplicate", "a task named 'posture' is in the stack"},
  };
  for (const auto& [id, reason] : expected) {
    const auto at = bad.output.find("REPLY " + id + " ");
    ASSERT_NE(at, std::string::npos) << id << " got no reply:\n" << bad.output;
    const std::string line = bad.output.substr(at, bad.output.find('\n', at) - at);
    EXPECT_NE(line.find(" refused "), std::string::npos) << line;
    EXPECT_NE(line.find(reason), std::string::npos) << "expected '" << reason << "' in: " << line;
  }
  EXPECT_NE(bad.output.find("OBSTACLE bad_quaternion absent"), std::string::npos) << bad.output;

  const json d = json::parse(testing::readFile(out + "/summary.json"));
  EXPECT_EQ(d["refused_commands"].size(), expected.size()) << d["refused_commands"].dump();
  for (const auto& t : d["tasks"])
    EXPECT_EQ(expected.count(t["name"].get<std::string>()), 0u) << t.dump();
  expectFollowsSim(out);
}

}  // namespace
}  // namespace clearance
