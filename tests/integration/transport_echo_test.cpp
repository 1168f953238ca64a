// Two processes over DDS: this test and clearance_transport_echo (started with posix_spawn) on a
// private domain with config/qos/test.xml. States go out on robot_state, their echoes come back
// on joint_command.

#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "alloc_counter.hpp"
#include "clearance/transport/clock.hpp"
#include "clearance/transport/participant.hpp"
#include "clearance/transport/reader.hpp"
#include "clearance/transport/writer.hpp"
#include "shared_data.hpp"
#include "test_domain.hpp"

extern char** environ;

namespace clearance {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

/// A child process, stopped (SIGTERM, then waitpid) by stop() or at the latest on destruction.
class ChildProcess {
 public:
  explicit ChildProcess(const std::vector<std::string>& args) {
    std::vector<char*> argv;
    for (const auto& a : args)
      argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (posix_spawn(&pid_, argv[0], nullptr, nullptr, argv.data(), environ) != 0) pid_ = -1;
  }
  ~ChildProcess() {
    if (pid_ > 0) stop(5s);
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  bool running() const { return pid_ > 0 && waitpid(pid_, nullptr, WNOHANG) == 0; }

  /// SIGTERM, then waits up to `timeout` for the exit (SIGKILL after that). Returns the wait
  /// status.
  int stop(std::chrono::milliseconds timeout) {
    int status = -1;
    if (pid_ <= 0) return status;
    kill(pid_, SIGTERM);
    const auto deadline = Clock::now() + timeout;
    while (waitpid(pid_, &status, WNOHANG) == 0) {
      if (Clock::now() > deadline) {
        kill(pid_, SIGKILL);
        waitpid(pid_, &status, 0);
        break;
      }
      std::this_thread::sleep_for(10ms);  // polling the exit, bounded by the timeout
    }
    pid_ = -1;
    return status;
  }

 private:
  pid_t pid_ = -1;
};

msg::RobotState stateNumber(std::uint64_t seq) {
  msg::RobotState s;
  s.seq(seq);
  s.stamp_ns(transport::monotonicNs());
  s.q().assign(37, 0.01 * static_cast<double>(seq));
  for (int i = 0; i < 36; ++i)
    s.v().push_back(static_cast<double>(seq) + 0.001 * i);
  return s;
}

/// Takes commands until one answers `seq` (true) or the timeout passes.
bool awaitEcho(transport::Reader<msg::JointCommand>& commands, std::uint64_t seq,
               std::chrono::milliseconds timeout, msg::JointCommand& echo) {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    while (commands.take(echo))
      if (echo.state_seq() == seq) return true;
    const auto left = deadline - Clock::now();
    if (left <= 0s || !commands.waitForData(left)) return false;
  }
}

TEST(TransportTwoProcesses, EveryStateIsEchoedWithItsSeq) {
  const int domain = testing::testDomain(20);
  ChildProcess echo({CLEARANCE_TRANSPORT_ECHO, testing::testQosProfiles(), std::to_string(domain)});
  ASSERT_GT(echo.pid(), 0) << "could not start " << CLEARANCE_TRANSPORT_ECHO;
  {
    transport::Participant participant(testing::testQosProfiles(), domain, "echo_test");
    transport::Writer<msg::RobotState> states(participant);
    transport::Reader<msg::JointCommand> commands(participant);
    ASSERT_TRUE(states.waitForMatch(1, 10s)) << "the echo's reader was not discovered";
    ASSERT_TRUE(commands.waitForMatch(1, 10s)) << "the echo's writer was not discovered";
    ASSERT_TRUE(echo.running());

    // Best-effort: a state can be lost (the echo's writer may not know our reader yet when the
    // first one arrives), so one is sent again after 500 ms without its echo, 5 times at most.
    int resent = 0;
    std::size_t write_allocations = 0;
    msg::JointCommand reply;
    transport::reserveToBounds(reply);
    for (std::uint64_t seq = 1; seq <= 100; ++seq) {
      const msg::RobotState state = stateNumber(seq);
      bool echoed = false;
      for (int attempt = 0; attempt < 5 && !echoed; ++attempt) {
        resent += attempt > 0;
        testing::ThreadAllocationScope scope;
        ASSERT_TRUE(states.write(state));
        write_allocations += scope.allocations();
        echoed = awaitEcho(commands, seq, 500ms, reply);
      }
      ASSERT_TRUE(echoed) << "no echo of state " << seq;
      EXPECT_EQ(reply.state_seq(), seq);
      EXPECT_EQ(reply.state_stamp_ns(), state.stamp_ns());
      EXPECT_EQ(reply.v(), state.v());
      EXPECT_EQ(reply.mode(), msg::MODE_RUNNING);
    }
    std::printf("100 states echoed, %d sent again; write(): %zu allocations\n", resent,
                write_allocations);
    EXPECT_LE(resent, 5);
    // The profile publishes robot_state asynchronously: the send leaves this thread alone.
    EXPECT_EQ(write_allocations, 0u);
    EXPECT_EQ(states.incompatibleQos(), 0u);
    EXPECT_EQ(commands.incompatibleQos(), 0u);
  }
  const int status = echo.stop(5s);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "echo wait status " << status;

  // Shared-memory segments of a crashed run would stay in /dev/shm: Fast DDS's tool removes
  // those whose owners are gone (never our files by hand).
  const auto clean = testing::runCommand("fastdds shm clean", true);
  if (clean.exit_code != 0) std::printf("fastdds shm clean failed:\n%s", clean.output.c_str());
}

}  // namespace
}  // namespace clearance
