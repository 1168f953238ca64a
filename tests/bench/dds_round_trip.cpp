// clearance_dds_round_trip QOS_FILE DOMAIN RATE_HZ SECONDS [CPU PRIORITY]
//
// The raw two-process round trip of the control loop's topics, with nothing computed between:
// this process publishes a RobotState (robot_state_writer's QoS) at RATE_HZ on an absolute
// periodic timer; clearance_transport_echo (another process, started beforehand) answers each
// with a JointCommand (joint_command_writer's QoS). The round trip is this process's receive
// time of the answer minus its send time of the state (one clock, CLOCK_MONOTONIC). Also the
// period jitter of the sender's timer (|actual period − nominal|). Prints one line per figure
// and a JSON line; exit 0, 1 when the echo never matched, 2 when DDS cannot start.
//
// CPU (-1: none) and PRIORITY pin this process and give it SCHED_FIFO, as a services: entry
// does (a refusal is a warning). deploy/measure_latency.sh runs it beside the services' figures.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "clearance/transport/clock.hpp"
#include "clearance/transport/error.hpp"
#include "clearance/transport/participant.hpp"
#include "clearance/transport/reader.hpp"
#include "clearance/transport/service.hpp"
#include "clearance/transport/writer.hpp"

namespace {

using namespace clearance;

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

int run(const std::string& qos, int domain, double rate, double seconds,
        config::ServiceConfig sched) {
  transport::applySchedule(sched, "clearance_dds_round_trip");
  transport::Participant participant(qos, domain, "round_trip");
  transport::Writer<msg::RobotState> states(participant);
  transport::Reader<msg::JointCommand> answers(participant);
  if (!states.waitForMatch(1, std::chrono::seconds(10)) ||
      !answers.waitForMatch(1, std::chrono::seconds(10))) {
    std::fprintf(stderr, "clearance_dds_round_trip: no echo on domain %d within 10 s\n", domain);
    return 1;
  }
  msg::RobotState state;
  transport::reserveToBounds(state);
  state.q().assign(40, 0.0);  // a humanoid's size (JVRC-1 with its free-flyer: nq 41, nv 40)
  state.v().assign(40, 0.0);
  msg::JointCommand answer;
  transport::reserveToBounds(answer);

  const auto cycles = static_cast<std::size_t>(rate * seconds);
  std::vector<double> round_trip, jitter;
  round_trip.reserve(cycles);
  jitter.reserve(cycles);
  std::vector<std::int64_t> sent(cycles + 1, 0);
  std::size_t lost = 0, misses = 0;
  transport::PeriodTimer timer(rate);
  const double period_ns = static_cast<double>(timer.periodNs());
  std::int64_t last_send = 0;
  for (std::size_t k = 1; k <= cycles; ++k) {
    if (!timer.wait()) ++misses;
    const std::int64_t now = transport::monotonicNs();
    if (last_send)
      jitter.push_back(std::abs(static_cast<double>(now - last_send) - period_ns) * 1e-3);
    last_send = now;
    sent[k] = now;
    state.seq(k);
    state.stamp_ns(now);
    states.write(state);
    // The answer to this state, or give up at the next period (counted as lost).
    const std::int64_t give_up = now + timer.periodNs() * 9 / 10;
    bool answered = false;
    while (!answered && transport::monotonicNs() < give_up) {
      answers.waitForData(std::chrono::nanoseconds(give_up - transport::monotonicNs()));
      while (answers.take(answer)) {
        const std::int64_t at = transport::monotonicNs();
        if (answer.state_seq() == k) {
          round_trip.push_back(static_cast<double>(at - sent[k]) * 1e-3);
          answered = true;
        }
      }
    }
    if (!answered) ++lost;
  }
  const double rt50 = percentile(round_trip, 0.5), rt99 = percentile(round_trip, 0.99),
               rtmax = percentile(round_trip, 1.0);
  const double j50 = percentile(jitter, 0.5), j99 = percentile(jitter, 0.99),
               jmax = percentile(jitter, 1.0);
  std::printf(
      "%.0f Hz raw round trip (state out, echo back, two processes): median %.0f us, p99 "
      "%.0f us, max %.0f us over %zu; %zu unanswered within 0.9 period\n",
      rate, rt50, rt99, rtmax, round_trip.size(), lost);
  std::printf(
      "%.0f Hz sender period jitter: median %.0f us, p99 %.0f us, max %.0f us; %zu timer "
      "misses\n",
      rate, j50, j99, jmax, misses);
  std::printf(
      "{\"rate_hz\": %.0f, \"round_trip_us\": {\"median\": %.1f, \"p99\": %.1f, \"max\": "
      "%.1f, \"samples\": %zu, \"unanswered\": %zu}, \"period_jitter_us\": {\"median\": "
      "%.1f, \"p99\": %.1f, \"max\": %.1f}, \"timer_misses\": %zu}\n",
      rate, rt50, rt99, rtmax, round_trip.size(), lost, j50, j99, jmax, misses);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5 && argc != 7) {
    std::fprintf(stderr, "usage: %s QOS_FILE DOMAIN RATE_HZ SECONDS [CPU PRIORITY]\n", argv[0]);
    return 2;
  }
  config::ServiceConfig sched;
  if (argc == 7) {
    sched.cpu = std::atoi(argv[5]);
    sched.priority = std::atoi(argv[6]);
  }
  const double rate = std::atof(argv[3]), seconds = std::atof(argv[4]);
  if (!(rate > 0 && rate <= 10000) || !(seconds > 0)) {
    std::fprintf(stderr,
                 "clearance_dds_round_trip: RATE_HZ '%s' and SECONDS '%s': expected a "
                 "rate in (0, 10000] Hz and a duration > 0 s\n",
                 argv[3], argv[4]);
    return 2;
  }
  try {
    return run(argv[1], std::atoi(argv[2]), rate, seconds, sched);
  } catch (const clearance::transport::StartupError& e) {
    std::fprintf(stderr, "clearance_dds_round_trip: %s\n", e.what());
    return 2;
  }
}
