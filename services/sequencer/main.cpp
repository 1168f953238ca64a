// clearance-sequencer: runs the deployment's scenario (or --scenario) on robot-state's clock,
// t = (state seq − start seq)·dt as `clearance sim` counts its steps, once robot-state, proximity
// and the controller are all READY (their health) and a start command came (or --start).
// Task actions go to the controller as task commands, obstacle actions to the obstacle world.
// Takes rt/clearance/sequencer_command: start, pause, event NAME.
//
// The sequencer also keeps the obstacle world: every obstacle another app publishes, it publishes
// again with its own transient-local writer, so the world survives that app's exit and a restart
// of proximity (which gets it back from this writer's history); a disposal is passed on.
#include <chrono>
#include <iostream>
#include <map>
#include <optional>
#include <set>

#include "clearance/config/error.hpp"
#include "clearance/model/kinematics.hpp"
#include "clearance/sequencer/scenario.hpp"
#include "clearance/sequencer/scenario_runner.hpp"
#include "clearance/sequencer/stack_editor.hpp"
#include "clearance/sequencer/system.hpp"
#include "clearance/sequencer/task_factory.hpp"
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

/// The conditions' view over DDS: the controller's status (task errors) and proximity's frames.
class Observer final : public cs::ScenarioObserver {
 public:
  Observer(const cs::System& system, const msg::ControllerStatus& status,
           const msg::ProximityFrame& frame, const bool& have_status)
      : system_(system), status_(status), frame_(frame), have_status_(have_status) {}
  std::optional<double> taskError(const std::string& name) const override {
    if (!have_status_) return std::nullopt;
    for (const msg::TaskState& t : status_.tasks())
      if (t.name().to_string() == name) return t.error();
    return std::nullopt;
  }
  double pairDistance(const cs::PairRef& pair) const override {
    for (const msg::PairDistance& p : frame_.pairs()) {
      if (pair.body_b >= 0) {
        if ((p.body_a() == pair.body_a && p.body_b() == pair.body_b) ||
            (p.body_a() == pair.body_b && p.body_b() == pair.body_a))
          return p.distance();
      } else if (p.body_b() < 0 && p.body_a() == pair.body_a && p.obstacle_slot() >= 0 &&
                 static_cast<std::size_t>(p.obstacle_slot()) < frame_.obstacle_names().size() &&
                 frame_.obstacle_names()[static_cast<std::size_t>(p.obstacle_slot())] ==
                     pair.obstacle) {
        return p.distance();
      }
    }
    return std::numeric_limits<double>::infinity();  // not exact: far
  }

 private:
  const cs::System& system_;
  const msg::ControllerStatus& status_;
  const msg::ProximityFrame& frame_;
  const bool& have_status_;
};

int run(const ct::ServiceArgs& args) {
  const auto deployment = clearance::config::loadDeploymentConfig(args.config);
  const cs::System system(deployment);
  const auto& model = system.model();
  const std::string path = args.scenario.empty() ? deployment.scenario : args.scenario;
  if (path.empty())
    throw clearance::config::ConfigError(deployment.path +
                                         ": scenario: no scenario named (give --scenario or a "
                                         "scenario: section)");
  const cs::Scenario scenario = cs::loadScenario(path, system);
  cs::ScenarioRunner runner(scenario);
  bool needs_frames = false;
  for (const cs::Step& step : scenario.steps)
    needs_frames = needs_frames || step.when.kind == cs::Condition::Kind::DistanceBelow;

  // Before the participant: Fast DDS's threads (reception, asynchronous send) inherit it.
  ct::applySchedule(deployment.services.sequencer, "clearance-sequencer");
  ct::Participant participant(deployment.dds, args.domain, "clearance_sequencer");
  ct::Reader<msg::RobotState> states(participant);
  ct::Reader<msg::ControllerStatus> statuses(participant);
  std::optional<ct::Reader<msg::ProximityFrame>> frames;  // only for distance_below conditions
  if (needs_frames) frames.emplace(participant);
  ct::Reader<msg::SequencerCommand> sequencer_commands(participant);
  ct::Reader<msg::Health> healths(participant);
  ct::Reader<msg::Obstacle> world_in(participant);
  ct::Writer<msg::TaskCommand> task_writer(participant);
  ct::Writer<msg::Obstacle> world_out(participant);
  ct::HealthReporter health(participant, "sequencer");

  const double dt = 1.0 / deployment.control.rate_hz;
  msg::RobotState state;
  ct::reserveToBounds(state);
  msg::ControllerStatus status;
  msg::ProximityFrame frame;
  msg::SequencerCommand seq_command;
  msg::Health h;
  msg::Obstacle obstacle;
  bool have_status = false, have_state = false;
  Observer observer(system, status, frame, have_status);
  std::set<std::string> ready;
  bool start_requested = args.start_now, started = false, paused = false, done = false;
  std::uint64_t start_seq = 0, paused_at = 0, paused_for = 0;
  int request = 0;
  Eigen::VectorXd q(model.nq), v(model.nv);
  clearance::model::Data kinematics(model);
  std::map<std::string, clearance::config::ObstacleConfig> world;  // what this writer holds
  for (const auto& o : deployment.proximity.obstacles)
    world[o.name] = o;

  const auto sendTask = [&](const cs::Action& a, std::uint64_t at) {
    msg::TaskCommand c;
    ct::toMessage(a, system, c);
    c.request_id("sequencer-" + std::to_string(++request));
    c.apply_at_state_seq(at);
    task_writer.write(c);
  };
  const auto writeObstacle = [&](const clearance::config::ObstacleConfig& o) {
    msg::Obstacle m;
    ct::toMessage(o, m);
    world_out.write(m);
  };
  const auto publishObstacle = [&](const clearance::config::ObstacleConfig& o) {
    writeObstacle(o);
    world[o.name] = o;
  };
  const auto apply = [&](const cs::Action& a, double t) {
    using K = cs::Action::Kind;
    if (cs::StackEditor::editsStack(a) && a.kind != K::Walk) {
      sendTask(a, state.seq() + 1);
      return;
    }
    switch (a.kind) {
      case K::AddObstacle:
        publishObstacle(a.obstacle);
        break;
      case K::MoveObstacle: {
        const auto it = world.find(a.name);
        if (it == world.end()) {
          std::cerr << "clearance-sequencer: move_obstacle: no obstacle '" << a.name << "'\n";
          break;
        }
        cs::TaskBuildContext build;
        build.system = &system;
        build.kinematics = &kinematics;
        build.q = &q;
        clearance::config::ObstacleConfig o = it->second;
        o.frame = "world";
        o.pose.head<3>() = cs::targetPoint(*a.target, Eigen::Vector3d::Zero(), build);
        o.pose.tail<4>() << 0, 0, 0, 1;
        publishObstacle(o);
        break;
      }
      case K::RemoveObstacle: {
        const auto it = world.find(a.name);
        if (it != world.end()) {
          msg::Obstacle m;
          ct::toMessage(it->second, m);
          world_out.dispose(m);
          world.erase(it);
        }
        break;
      }
      default:
        std::cerr << "clearance-sequencer: t = " << t << ": the "
                  << (a.kind == K::Walk ? "walk" : "fault")
                  << " action runs in clearance sim only (in the distributed run, faults are "
                     "real: stop a service); skipped\n";
    }
  };

  // The configured obstacles are the world's start.
  for (const auto& o : deployment.proximity.obstacles)
    publishObstacle(o);
  ct::announceReady("sequencer");
  // A reader that joins later (a restarted proximity) gets the world from world_out's
  // transient-local history. An app's obstacle is in that history once this loop has read it:
  // `pub obstacle` waits for this writer's echo before it exits.
  int world_readers = world_out.matchedTotal();
  while (!ct::stopRequested()) {
    // Belt and braces for the transient-local history: a proximity restarted after kill -9
    // still came up without an app's obstacle in 1 run of 10 (3 of 8 under load; cause in Fast
    // DDS 2.9 not found), so the world is written again whenever a reader joins, counted by the
    // matches ever made (the killed reader's lease can expire between two looks at the current
    // count). Rewriting an unchanged keyed sample changes nothing for a reader that has it.
    if (const int readers = world_out.matchedTotal(); readers > world_readers) {
      for (const auto& [name, o] : world)
        writeObstacle(o);
      world_readers = readers;
    }
    const bool got_state = states.waitForData(std::chrono::milliseconds(50));
    while (healths.take(h)) {
      const std::string s = h.state().to_string();
      if (s == "ready" || s == "running" || s == "no_state") ready.insert(h.service().to_string());
    }
    while (sequencer_commands.take(seq_command)) {
      switch (seq_command.op()) {
        case msg::SEQ_START:
          start_requested = true;
          break;
        case msg::SEQ_PAUSE:
          paused = !paused;
          break;
        case msg::SEQ_EVENT:
          runner.raise(seq_command.event_name().to_string());
          std::cerr << "clearance-sequencer: event " << seq_command.event_name().to_string()
                    << "\n";
          break;
        default:
          break;
      }
    }
    // The world keeper: other apps' obstacles, held by this writer too.
    for (ct::Change c; (c = world_in.takeNext(obstacle)) != ct::Change::kNone;) {
      const std::string name = obstacle.name().to_string();
      if (c == ct::Change::kDisposed) {
        if (world.erase(name)) world_out.dispose(obstacle);
        continue;
      }
      try {
        const auto o = ct::fromMessage(obstacle);
        msg::Obstacle mine;
        if (world.count(name)) ct::toMessage(world[name], mine);
        if (!world.count(name) || !(mine == obstacle)) publishObstacle(o);
      } catch (const std::exception& e) {
        std::cerr << "clearance-sequencer: obstacle '" << name << "' refused: " << e.what() << "\n";
      }
    }
    while (statuses.take(status))
      have_status = true;
    // Frames only matter to distance_below conditions; the others never deserialise them.
    if (frames)
      while (frames->take(frame)) {
      }
    if (got_state) {
      while (states.take(state))
        have_state = true;
      if (have_state) ct::fromMessage(state, q, v);
    }
    const bool all_ready =
        ready.count("robot_state") && ready.count("proximity") && ready.count("controller");
    if (!started && start_requested && all_ready && have_state) {
      started = true;
      start_seq = state.seq();
      clearance::model::forwardKinematics(model, kinematics, q);
      std::cerr << "clearance-sequencer: scenario " << scenario.name << " starts at state "
                << start_seq << "\n";
      for (const cs::TaskSpec& spec : scenario.tasks) {
        cs::Action push;
        push.kind = cs::Action::Kind::Push;
        push.task = spec;
        sendTask(push, start_seq);
      }
    }
    if (started && !done && got_state) {
      if (paused) {
        if (!paused_at) paused_at = state.seq();
      } else {
        if (paused_at) paused_for += state.seq() - paused_at, paused_at = 0;
        const double t = static_cast<double>(state.seq() - start_seq - paused_for) * dt;
        clearance::model::forwardKinematics(model, kinematics, q);
        for (const cs::Step* step : runner.advance(t, observer)) {
          std::cerr << "clearance-sequencer: t = " << t << ": step " << step->name << "\n";
          for (const cs::Action& a : step->actions)
            apply(a, t);
        }
        if (t >= scenario.duration) {
          done = true;
          std::cerr << "clearance-sequencer: scenario " << scenario.name << " done at t = " << t
                    << "\n";
        }
      }
    }
    std::string detail;
    if (health.due()) {
      detail = "scenario " + scenario.name + " steps " + std::to_string(runner.reached().size()) +
               "/" + std::to_string(scenario.steps.size());
      if (started) detail += " start_seq " + std::to_string(start_seq);
    }
    ct::CycleStats none;
    health.tick(done      ? "done"
                : started ? "running"
                          : "ready",
                none, 0, task_writer.incompatibleQos() + world_out.incompatibleQos(), detail);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return ct::serviceMain(argc, argv, "clearance-sequencer", run);
}
