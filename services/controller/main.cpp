// clearance-controller: on each robot state, one cycle of the stack of tasks (libs/control, the
// code of `clearance sim`) with the freshest proximity frame. When that frame belongs to an
// earlier state, the controller's first-order correction (δ + ∇δ·Δq) brings it to the current
// one, and the status says so. Task commands edit the stack between cycles, each answered on the
// status with accepted or the reason it was refused. No state for 3 of its own timer's periods:
// safety state no_state, the stack kept; states back: resumption from rest.
#include <chrono>
#include <deque>
#include <iostream>
#include <limits>

#include "clearance/config/error.hpp"
#include "clearance/control/controller.hpp"
#include "clearance/control/tasks.hpp"
#include "clearance/sequencer/scenario.hpp"
#include "clearance/sequencer/stack_editor.hpp"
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
namespace cc = clearance::control;
namespace msg = clearance::msg;

namespace {

constexpr int kNoStatePeriods = 3;
constexpr std::size_t kReplies = 16;

struct Pending {
  msg::TaskCommand command;
  cs::Action action;
};

int run(const ct::ServiceArgs& args) {
  const auto deployment = clearance::config::loadDeploymentConfig(args.config);
  const cs::System system(deployment);
  const auto& model = system.model();
  cc::Controller controller(model, system.controller_settings, system.layout.capacity());
  cs::StackEditor editor(system, controller);

  // Before the participant: Fast DDS's threads (reception, asynchronous send) inherit it.
  ct::applySchedule(deployment.services.controller, "clearance-controller");
  ct::Participant participant(deployment.dds, args.domain, "clearance_controller");
  ct::Reader<msg::RobotState> states(participant);
  ct::Reader<msg::ProximityFrame> frames(participant);
  ct::Reader<msg::TaskCommand> commands(participant);
  ct::Writer<msg::JointCommand> command_writer(participant);
  ct::Writer<msg::ControllerStatus> status_writer(participant);
  ct::HealthReporter health(participant, "controller");

  const double rate = deployment.control.rate_hz;
  const auto period = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / rate));
  msg::RobotState state, incoming_state;
  ct::reserveToBounds(state);
  ct::reserveToBounds(incoming_state);
  msg::ProximityFrame frame, incoming_frame;
  bool have_state = false, have_frame = false;
  ct::FrameSamples samples(system.layout.capacity());
  msg::JointCommand out;
  ct::reserveToBounds(out);
  msg::ControllerStatus status;
  msg::TaskCommand incoming_command;
  std::deque<Pending> pending;
  std::deque<msg::CommandReply> replies;
  Eigen::VectorXd q(model.nq), v(model.nv);
  std::uint64_t seq = 0, deadline_misses = 0, corrected = 0;
  long long cap_reached = 0;  // hqp: cycles with a level at its iteration cap
  int silent_periods = 0;
  const std::uint64_t pair_set_hash = ct::pairSetHash(system);
  bool hash_reported = false;
  ct::CycleStats stats;
  const double period_us = 1e6 / rate;

  const auto reply = [&](const msg::TaskCommand& c, bool accepted, const std::string& reason) {
    msg::CommandReply r;
    r.request_id(c.request_id());
    r.accepted(accepted);
    r.reason(reason.substr(0, 255));
    replies.push_back(r);
    if (replies.size() > kReplies) replies.pop_front();
    std::cerr << "clearance-controller: command '" << c.request_id().to_string() << "' "
              << (accepted ? "accepted" : "refused: " + reason) << "\n";
  };
  std::string applied;  // this cycle's stack events, as `sim` names them
  applied.reserve(1024);
  const auto applyNow = [&](const Pending& p) {
    try {
      const std::string event =
          editor.apply(p.action, controller.time(), q, controller.kinematics());
      if (!event.empty()) applied += (applied.empty() ? "" : "; ") + event;
      reply(p.command, true, "");
    } catch (const std::exception& e) {
      reply(p.command, false, e.what());
    }
  };

  ct::announceReady("controller");
  while (!ct::stopRequested()) {
    const bool arrived = states.waitForData(period);
    const std::int64_t t0 = ct::monotonicNs();
    bool fresh = false;
    while (states.take(incoming_state)) {
      if (!have_state || incoming_state.seq() > state.seq()) {
        std::swap(state, incoming_state);
        fresh = true;
      }
    }
    while (frames.take(incoming_frame))
      if (!have_frame || incoming_frame.state_seq() >= frame.state_seq()) {
        std::swap(frame, incoming_frame);
        have_frame = true;
      }
    silent_periods = fresh ? 0 : silent_periods + 1;
    if (fresh) have_state = ct::fromMessage(state, q, v) || have_state;
    (void)arrived;
    // Task commands, off the cycle: each is parsed with the scenario's schema and applied at its
    // state (or at once).
    while (commands.take(incoming_command)) {
      const std::string origin = "task_command '" + incoming_command.request_id().to_string() + "'";
      try {
        Pending p{incoming_command, cs::parseCommand(ct::toNode(incoming_command), system, origin)};
        pending.push_back(std::move(p));
      } catch (const std::exception& e) {
        reply(incoming_command, false, e.what());
      }
    }
    if (!have_state) {
      health.tick("ready", stats, deadline_misses, command_writer.incompatibleQos());
      continue;
    }
    while (!pending.empty() && pending.front().command.apply_at_state_seq() <= state.seq()) {
      applyNow(pending.front());
      pending.pop_front();
    }

    // The cycle. A repeated state (none arrived this period) counts toward the controller's own
    // staleness bound, so it ramps down and holds; NO_STATE is reported after 3 periods.
    cc::StateInput in_state;
    in_state.seq = state.seq();
    in_state.q = &q;
    cc::ProximityInput in_frame;
    if (have_frame) in_frame = samples.fill(frame, model.nv);
    // A proximity started from another deployment numbers its pairs differently: its frames are
    // invalid here (the controller stops safely), and the status says why.
    if (have_frame && frame.pair_set_hash() != pair_set_hash) {
      in_frame.valid = false;
      if (!hash_reported)
        std::cerr << "clearance-controller: proximity frames have pair-set hash "
                  << frame.pair_set_hash() << ", this deployment's is " << pair_set_hash
                  << ": proximity runs another deployment; stopping\n";
      hash_reported = true;
    }
    editor.update(controller.time());
    const Eigen::VectorXd& command = controller.step(in_state, in_frame);
    if (have_frame && frame.state_seq() < state.seq()) ++corrected;
    const bool no_state = silent_periods >= kNoStatePeriods;

    out.seq(++seq);
    out.stamp_ns(ct::monotonicNs());
    out.state_seq(state.seq());
    out.state_stamp_ns(state.stamp_ns());
    out.mode(ct::commandMode(controller.safety(), no_state));
    out.v().assign(command.data(), command.data() + command.size());
    command_writer.write(out);

    // Status, every cycle.
    status.seq(seq);
    status.stamp_ns(ct::monotonicNs());
    status.state_seq(state.seq());
    status.proximity_state_seq(have_frame ? frame.state_seq() : 0);
    status.corrected(have_frame && frame.state_seq() < state.seq());
    status.safety(no_state ? "no_state" : cc::safetyStateName(controller.safety()));
    status.fault(cc::faultName(controller.lastFault()));
    double min_distance = std::numeric_limits<double>::infinity();
    if (have_frame)
      for (const msg::PairDistance& p : frame.pairs())
        min_distance = std::min(min_distance, p.distance());
    status.min_distance(min_distance);
    status.solver_us(controller.report().solver_time_us);
    status.saturations(controller.saturations());
    status.tasks().resize(static_cast<std::size_t>(std::min(controller.taskCount(), 32)));
    for (std::size_t i = 0; i < status.tasks().size(); ++i) {
      const cc::Task& task = controller.task(static_cast<int>(i));
      msg::TaskState& ts = status.tasks()[i];
      ts.name(task.name());
      ts.task_type(task.type());
      ts.level(controller.taskLevel(static_cast<int>(i)));
      ts.error(task.errorNorm());
    }
    status.replies().assign(replies.begin(), replies.end());
    status.exact_pairs().clear();
    for (const cc::PairKey key : editor.exactPairs())
      status.exact_pairs().push_back(key);
    const cc::StepReport& step = controller.report();
    status.transition(!step.stack_changed ? std::string()
                      : !applied.empty()  ? applied.substr(0, 255)
                      : step.rows_changed ? std::string("constraint row")
                      : step.data_changed ? std::string("task data")
                                          : std::string("resume"));
    status.dq_jump(step.stack_changed ? step.dq_jump : 0.0);
    status.plain_jump(step.stack_changed ? step.plain_jump : 0.0);
    status.priority_violation(step.priority_violation);
    status.clamped_steps(controller.clampedSteps());
    status.collision_overflow(cc::collisionOverflow(controller));
    const cc::SolveReport& solve = controller.solveReport();
    if (solve.cap_reached) ++cap_reached;
    status.solver_iterations(solve.iterations);
    status.active_constraints(solve.active);
    status.cap_reached(cap_reached);
    status.acceleration_bound_steps(controller.accelerationBoundSteps());
    applied.clear();
    status_writer.write(status);

    const double cycle_us = static_cast<double>(ct::monotonicNs() - t0) * 1e-3;
    if (cycle_us > period_us) ++deadline_misses;
    stats.add(cycle_us);
    if (health.due())
      health.tick(no_state ? "no_state" : "running", stats, deadline_misses,
                  command_writer.incompatibleQos() + status_writer.incompatibleQos() +
                      states.incompatibleQos() + frames.incompatibleQos(),
                  "corrected frames " + std::to_string(corrected));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return ct::serviceMain(argc, argv, "clearance-controller", run);
}
