// clearance-robot-state: owns the robot's clock. Publishes the description (transient-local) and
// the state at control.rate_hz, and applies the joint velocity commands it receives to the
// simulated robot (DESIGN.md's default; a hardware bridge replaces this process behind the same
// topics). Without a fresh command the robot coasts to rest at q̈_max, never jumps.
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <iostream>
#include <vector>

#include "clearance/config/error.hpp"
#include "clearance/sequencer/simulated_robot.hpp"
#include "clearance/sequencer/system.hpp"
#include "clearance/transport/clock.hpp"
#include "clearance/transport/convert.hpp"
#include "clearance/transport/error.hpp"
#include "clearance/transport/participant.hpp"
#include "clearance/transport/reader.hpp"
#include "clearance/transport/service.hpp"
#include "clearance/transport/writer.hpp"

namespace ct = clearance::transport;
namespace cs = clearance::sequencer;
namespace msg = clearance::msg;

namespace {

/// A command is fresh when it answers one of the last two states: one period of slack for a
/// command that crosses the tick of the next state.
constexpr std::uint64_t kFreshStates = 2;

/// Latencies of the whole run in 10 µs bins up to 100 ms: no allocation and no sort in the loop
/// (a sort of every sample once a second cost 1 kHz runs a deadline each second).
class LatencyHistogram {
 public:
  void add(double us) {
    const auto bin = static_cast<std::size_t>(std::max(0.0, us) / kBinUs);
    ++bins_[std::min(bin, bins_.size() - 1)];
    ++count_;
    max_ = std::max(max_, us);
  }
  std::uint64_t count() const { return count_; }
  double max() const { return max_; }
  /// The upper edge of the bin holding quantile q.
  double quantile(double q) const {
    const auto target = static_cast<std::uint64_t>(q * static_cast<double>(count_));
    std::uint64_t seen = 0;
    for (std::size_t i = 0; i < bins_.size(); ++i) {
      seen += bins_[i];
      if (seen > target) return static_cast<double>(i + 1) * kBinUs;
    }
    return max_;
  }

 private:
  static constexpr double kBinUs = 10.0;
  std::array<std::uint64_t, 10000> bins_{};
  std::uint64_t count_ = 0;
  double max_ = 0.0;
};

int run(const ct::ServiceArgs& args) {
  const auto deployment = clearance::config::loadDeploymentConfig(args.config);
  const double rate = deployment.control.rate_hz;
  if (rate > 1000.0)
    throw clearance::config::ConfigError(deployment.path + ": control.rate_hz: " +
                                         std::to_string(rate) + ": expected at most 1000 Hz");
  const cs::System system(deployment);
  const auto& model = system.model();
  // Before the participant: Fast DDS's threads (reception, asynchronous send) inherit it.
  ct::applySchedule(deployment.services.robot_state, "clearance-robot-state");
  ct::Participant participant(deployment.dds, args.domain, "clearance_robot_state");
  ct::Writer<msg::RobotDescription> description(participant);
  ct::Writer<msg::RobotState> states(participant);
  // Latency is measured at arrival, not at the next tick: Fast DDS's reception thread stamps each
  // command as it lands (an atomic store, nothing else), and the tick takes it.
  std::atomic<std::int64_t> arrival_ns{0};
  ct::Reader<msg::JointCommand> commands(participant, [&arrival_ns] {
    arrival_ns.store(ct::monotonicNs(), std::memory_order_release);
  });
  ct::HealthReporter health(participant, "robot_state");

  const double dt = 1.0 / rate;
  cs::SimulatedRobot robot(model, system.setup.referenceConfiguration(),
                           deployment.control.max_acceleration);
  description.write(ct::describe(system, rate));

  msg::RobotState state;
  ct::reserveToBounds(state);
  msg::JointCommand incoming, latest;
  ct::reserveToBounds(incoming);
  ct::reserveToBounds(latest);
  bool have_command = false;
  Eigen::VectorXd v(model.nv);
  std::uint64_t seq = 1, deadline_misses = 0, refused = 0, coasting = 0;
  LatencyHistogram latency;
  std::vector<std::int64_t> sent(256, 0);  // stamp of state seq % 256
  ct::CycleStats stats;

  const auto publish = [&]() {
    const std::int64_t now = ct::monotonicNs();
    sent[seq % sent.size()] = now;
    ct::toMessage(seq, now, robot.q(), robot.v(), state);
    states.write(state);
  };
  publish();
  ct::announceReady("robot_state");
  ct::PeriodTimer timer(rate);
  while (!ct::stopRequested()) {
    if (!timer.wait()) ++deadline_misses;
    const std::int64_t t0 = ct::monotonicNs();
    bool took = false;
    const auto takeAll = [&] {
      while (commands.take(incoming)) {
        took = true;
        if (!have_command || incoming.state_seq() >= latest.state_seq()) {
          std::swap(incoming, latest);
          have_command = true;
        }
      }
    };
    takeAll();
    // A controller that answers at all answers within the period; one a little late (a scheduling
    // hiccup) is waited for up to half a period rather than coasting a step, which would make the
    // run differ from `clearance sim`'s lockstep. A controller that is silent is not waited for.
    if (have_command && latest.state_seq() + 1 == seq &&
        commands.waitForData(std::chrono::nanoseconds(timer.periodNs() / 2)))
      takeAll();
    // Latency: the newest command's arrival minus the send of the state it answers (one clock).
    if (took && latest.state_seq() + sent.size() > seq && latest.state_seq() <= seq)
      latency.add(static_cast<double>(arrival_ns.load(std::memory_order_acquire) -
                                      sent[latest.state_seq() % sent.size()]) *
                  1e-3);
    bool fresh = have_command && latest.state_seq() + kFreshStates > seq;
    if (fresh && static_cast<Eigen::Index>(latest.v().size()) != model.nv) fresh = false;
    if (fresh) {
      v = Eigen::Map<const Eigen::VectorXd>(latest.v().data(), model.nv);
      if (!v.allFinite()) fresh = false;
    }
    if (fresh) {
      robot.step(v, dt);
    } else {
      if (have_command && latest.v().size() != static_cast<std::size_t>(model.nv)) ++refused;
      if (have_command) ++coasting;  // states before the first command are not a coast
      robot.coast(dt);
    }
    ++seq;
    publish();
    stats.add(static_cast<double>(ct::monotonicNs() - t0) * 1e-3);
    // The detail is built only when the report is due; tick() then publishes (time only grows,
    // so it is still due): a report never goes out without its latency line.
    if (health.due()) {
      std::string detail;
      if (latency.count() > 0)
        detail = "p50 " + std::to_string(latency.quantile(0.5)) + " p99 " +
                 std::to_string(latency.quantile(0.99)) + " max " + std::to_string(latency.max()) +
                 " n " + std::to_string(latency.count()) + " coast " + std::to_string(coasting);
      health.tick(
          "running", stats, deadline_misses,
          states.incompatibleQos() + commands.incompatibleQos() + description.incompatibleQos(),
          detail);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return ct::serviceMain(argc, argv, "clearance-robot-state", run);
}
