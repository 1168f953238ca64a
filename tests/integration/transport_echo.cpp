// clearance_transport_echo QOS_FILE DOMAIN
//
// The peer process of transport_echo_test: answers every RobotState of rt/clearance/robot_state
// with a JointCommand on rt/clearance/joint_command (state_seq and state_stamp_ns from the state,
// v = the state's v), until SIGTERM or SIGINT. Exit 0 after a signal, 2 when DDS cannot start.

#include <sys/prctl.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "clearance/transport/clock.hpp"
#include "clearance/transport/error.hpp"
#include "clearance/transport/participant.hpp"
#include "clearance/transport/reader.hpp"
#include "clearance/transport/writer.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;

void onSignal(int) {
  g_stop = 1;
}

int run(const std::string& qos_file, int domain) {
  using namespace clearance;
  transport::Participant participant(qos_file, domain, "transport_echo");
  transport::Reader<msg::RobotState> states(participant);
  transport::Writer<msg::JointCommand> commands(participant);
  std::fprintf(stderr, "transport_echo: ready on domain %d\n", domain);

  msg::RobotState state;
  transport::reserveToBounds(state);
  msg::JointCommand command;
  transport::reserveToBounds(command);
  std::uint64_t seq = 0;
  while (!g_stop) {
    // Bounded waits, so that a signal is seen within 100 ms.
    if (!states.waitForData(std::chrono::milliseconds(100))) continue;
    while (states.take(state)) {
      command.seq(++seq);
      command.stamp_ns(transport::monotonicNs());
      command.state_seq(state.seq());
      command.state_stamp_ns(state.stamp_ns());
      command.mode(msg::MODE_RUNNING);
      command.v() = state.v();
      commands.write(command);
    }
  }
  std::fprintf(stderr, "transport_echo: stopping after %llu commands\n",
               static_cast<unsigned long long>(seq));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s QOS_FILE DOMAIN\n", argv[0]);
    return 2;
  }
  // A test that dies without stopping us must not leave us running.
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  std::signal(SIGTERM, onSignal);
  std::signal(SIGINT, onSignal);
  try {
    return run(argv[1], std::atoi(argv[2]));
  } catch (const clearance::transport::StartupError& e) {
    std::fprintf(stderr, "transport_echo: %s\n", e.what());
    return 2;
  }
}
