#include "recorder.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <regex>
#include <sstream>

#include "clearance/config/deployment.hpp"
#include "clearance/sequencer/scenario.hpp"
#include "clearance/sequencer/system.hpp"
#include "clearance/transport/messages.hpp"
#include "clearance/transport/participant.hpp"
#include "clearance/transport/reader.hpp"

namespace clearance::cli {

namespace msg = clearance::msg;
namespace ct = clearance::transport;

struct Recorder::Impl {
  Impl(const LaunchOptions& options, const std::string& out)
      : out_dir(out),
        deployment(config::loadDeploymentConfig(options.config)),
        system(deployment),
        scenario(sequencer::loadScenario(
            options.scenario.empty() ? deployment.scenario : options.scenario, system)),
        participant(deployment.dds, options.domain, "clearance_recorder"),
        states(participant),
        frames(participant),
        commands(participant),
        statuses(participant),
        healths(participant) {
    ct::reserveToBounds(state);
    ct::reserveToBounds(command);
    dt = 1.0 / deployment.control.rate_hz;
  }

  struct PairStats {
    double min = std::numeric_limits<double>::infinity(), activation = 0, final = 0;
    bool engaged = false;
  };
  struct TaskStats {
    int level = 0;
    double initial = 0, final = 0;
    bool seen = false;
  };

  void poll() {
    // Woken by each proximity frame (200 Hz), so the recorder never spins a core.
    frames.waitForData(std::chrono::milliseconds(20));
    while (frames.take(frame)) {
      const std::uint64_t s = frame.state_seq();
      double min_d = std::numeric_limits<double>::infinity();
      bool collided = false;
      for (const msg::PairDistance& p : frame.pairs()) {
        const auto key = static_cast<control::PairKey>(p.key());
        PairStats& ps = pairs[pairLabel(p)];
        ps.min = std::min(ps.min, p.distance());
        ps.activation = p.activation();
        ps.final = p.distance();
        ps.engaged = ps.engaged || p.distance() < p.activation();
        if (p.distance() < 0) collided = true;
        if (p.distance() < min_d) {
          min_d = p.distance();
          if (min_d < min_distance) {
            min_distance = min_d;
            min_a_b = pairLabel(p);
            min_seq = s;
          }
        }
        (void)key;
      }
      if (collided) ++collisions;
      auto& row = rows[s];
      row.min_distance = min_d;
      for (std::size_t w = 0; w < scenario.watch.size(); ++w) {
        row.watch.resize(scenario.watch.size(), std::numeric_limits<double>::quiet_NaN());
        for (const msg::PairDistance& p : frame.pairs())
          if (matches(scenario.watch[w], p)) row.watch[w] = p.distance();
      }
      ++frame_count;
    }
    while (commands.take(command)) {
      if (command.state_seq() <= last_command_state) continue;
      const Eigen::Map<const Eigen::VectorXd> v(command.v().data(),
                                                static_cast<Eigen::Index>(command.v().size()));
      if (last_v.size() == v.size())
        max_dq_step = std::max(max_dq_step, (v - last_v).lpNorm<Eigen::Infinity>());
      last_v = v;
      last_command_state = command.state_seq();
      rows[command.state_seq()].qdot_norm = v.norm();
    }
    while (statuses.take(status)) {
      const std::uint64_t lag = status.state_seq() - status.proximity_state_seq();
      if (status.proximity_state_seq() > 0) ++lag_histogram[std::min<std::uint64_t>(lag, 10)];
      saturations = status.saturations();
      for (const msg::TaskState& t : status.tasks()) {
        TaskStats& ts = tasks[t.name().to_string()];
        if (!ts.seen) {
          ts.seen = true;
          ts.initial = t.error();
          ts.level = t.level();
          task_order.push_back(t.name().to_string());
        }
        ts.final = t.error();
      }
      if (!status.transition().to_string().empty())
        stack_events.push_back(
            {status.state_seq(), status.transition().to_string(), status.dq_jump()});
      for (const msg::CommandReply& r : status.replies()) {
        const std::string id = r.request_id().to_string();
        if (replies.count(id)) continue;
        replies[id] = {status.state_seq(), r.accepted(), r.reason().to_string()};
        reply_order.push_back(id);
      }
      if (status.safety().to_string() != safety) {
        safety = status.safety().to_string();
        safety_events.push_back(
            {status.state_seq(), safety + (status.fault().to_string() != "none"
                                               ? " (" + status.fault().to_string() + ")"
                                               : "")});
      }
    }
    // robot-state's clock: the period between consecutive states' send stamps.
    while (states.take(state)) {
      if (last_state_seq && state.seq() == last_state_seq + 1)
        period_jitter_us.push_back(
            std::abs(static_cast<double>(state.stamp_ns() - last_state_stamp) * 1e-3 - dt * 1e6));
      last_state_seq = state.seq();
      last_state_stamp = state.stamp_ns();
    }
    while (healths.take(health)) {
      const std::string service = health.service().to_string();
      if (health.cycle_p99_us() > 0) {
        CycleFigures& c = cycles[service];
        c.p50 = health.cycle_p50_us();
        c.p99 = std::max(c.p99, health.cycle_p99_us());
      }
      if (service == "sequencer" && health.state().to_string() == "done") done = true;
      deadline_misses[service] = health.deadline_misses();
      incompatible_qos[service] = health.incompatible_qos();
      if (service == "robot_state" && !health.detail().to_string().empty())
        latency_detail = health.detail().to_string();
    }
  }

  std::string pairLabel(const msg::PairDistance& p) const {
    const auto& bodies = system.setup.proximity->bodies();
    const std::string a = bodies[static_cast<std::size_t>(p.body_a())].link;
    if (p.body_b() >= 0) return a + " / " + bodies[static_cast<std::size_t>(p.body_b())].link;
    const auto slot = static_cast<std::size_t>(p.obstacle_slot());
    return a + " / " +
           (slot < frame.obstacle_names().size() ? frame.obstacle_names()[slot].to_string()
                                                 : "obstacle " + std::to_string(slot));
  }
  bool matches(const sequencer::PairRef& ref, const msg::PairDistance& p) const {
    if (ref.body_b >= 0)
      return (p.body_a() == ref.body_a && p.body_b() == ref.body_b) ||
             (p.body_a() == ref.body_b && p.body_b() == ref.body_a);
    const auto slot = static_cast<std::size_t>(p.obstacle_slot());
    return p.body_b() < 0 && p.body_a() == ref.body_a && slot < frame.obstacle_names().size() &&
           frame.obstacle_names()[slot] == ref.obstacle;
  }

  bool finish(const std::string& sequencer_log) {
    // The sequencer's log names its start state and each step it fired (t = scenario time).
    std::ifstream in(sequencer_log);
    const std::regex start_re("starts at state ([0-9]+)");
    const std::regex step_re("t = ([-0-9.e]+): step (.+)$");
    for (std::string line; std::getline(in, line);) {
      std::smatch m;
      if (std::regex_search(line, m, start_re)) start_seq = std::stoull(m[1]);
      if (std::regex_search(line, m, step_re)) steps_reached.emplace_back(m[2], std::stod(m[1]));
    }
    using nlohmann::json;
    json out;
    out["scenario"] = scenario.name;
    out["dt"] = dt;
    out["steps"] = rows.empty() ? 0 : static_cast<long long>(rows.rbegin()->first - start_seq);
    out["collisions"] = collisions;
    out["min_distance"] = {
        {"value", min_distance},
        {"pair", min_a_b},
        {"t", (static_cast<double>(min_seq) - static_cast<double>(start_seq)) * dt}};
    json p = json::array();
    for (const auto& [label, s] : pairs)
      if (s.min < 0.1)
        p.push_back({{"pair", label},
                     {"min_distance", s.min},
                     {"activation", s.activation},
                     {"engaged", s.engaged},
                     {"final_distance", s.final}});
    out["pairs"] = p;
    json t = json::array();
    for (const auto& name : task_order) {
      const TaskStats& s = tasks[name];
      t.push_back({{"name", name},
                   {"level", s.level},
                   {"initial_error", s.initial},
                   {"final_error", s.final}});
    }
    out["tasks"] = t;
    json reached = json::array();
    for (const auto& [name, at] : steps_reached)
      reached.push_back({{"name", name}, {"t", at}});
    out["steps_reached"] = reached;
    // Stack events as the controller reported them (sim's `transitions`), and every command's
    // reply: accepted ones in `commands`, refused ones with their reason.
    const auto scenarioTime = [&](std::uint64_t seq) {
      return (static_cast<double>(seq) - static_cast<double>(start_seq)) * dt;
    };
    json transitions = json::array(), accepted = json::array(), refused = json::array();
    for (const StackEvent& e : stack_events)
      if (e.state_seq >=
          start_seq)  // before the scenario: the warm-up (a resumption once frames flow)
        transitions.push_back(
            {{"t", scenarioTime(e.state_seq)}, {"event", e.event}, {"dq_jump", e.dq_jump}});
    for (const auto& id : reply_order) {
      const Reply& r = replies[id];
      if (r.accepted)
        accepted.push_back({{"t", scenarioTime(r.state_seq)}, {"request_id", id}});
      else
        refused.push_back(
            {{"t", scenarioTime(r.state_seq)}, {"request_id", id}, {"reason", r.reason}});
    }
    out["transitions"] = transitions;
    // The controller's safety changes, as sim's `safety` [{t, what}].
    json safety_changes = json::array();
    for (const auto& [seq, what] : safety_events)
      if (seq >= start_seq) safety_changes.push_back({{"t", scenarioTime(seq)}, {"what", what}});
    out["safety"] = safety_changes;
    out["commands"] = accepted;
    out["refused_commands"] = refused;
    out["saturations"] = saturations;
    out["limited_steps"] = 0;
    out["max_dq_step"] = max_dq_step;
    json lag = json::object();
    for (const auto& [n, count] : lag_histogram)
      lag[std::to_string(n)] = count;
    out["proximity_lag_histogram"] = lag;
    // robot-state's health detail: "p50 X p99 Y max Z n N coast C" (µs, state -> command).
    std::istringstream d(latency_detail);
    json latency = json::object();
    for (std::string key; d >> key;) {
      std::string value;
      if (!(d >> value)) break;
      if (key == "p50") latency["median"] = std::stod(value);
      if (key == "p99") latency["p99"] = std::stod(value);
      if (key == "max") latency["max"] = std::stod(value);
      if (key == "n") latency["samples"] = std::stoll(value);
      if (key == "coast") out["coasted_states"] = std::stoll(value);  // no fresh command
    }
    out["latency_us"] = latency;
    std::vector<double> jitter = period_jitter_us;
    std::sort(jitter.begin(), jitter.end());
    const auto jitterAt = [&](double fraction) {
      return jitter.empty() ? 0.0
                            : jitter[static_cast<std::size_t>(
                                  fraction * static_cast<double>(jitter.size() - 1))];
    };
    out["period_jitter_us"] = {{"median", jitterAt(0.5)},
                               {"p99", jitterAt(0.99)},
                               {"max", jitterAt(1.0)},
                               {"samples", jitter.size()}};
    json cycle = json::object();
    for (const auto& [service, c] : cycles)
      cycle[service] = {{"p50", c.p50}, {"p99_worst", c.p99}};
    out["cycle_us"] = cycle;  // each service's loop time, from its health reports
    long long misses = 0, incompatible = 0;
    for (const auto& [s, m] : deadline_misses)
      misses += static_cast<long long>(m);
    for (const auto& [s, m] : incompatible_qos)
      incompatible += static_cast<long long>(m);
    out["deadline_misses"] = misses;
    out["incompatible_qos"] = incompatible;
    out["frames"] = frame_count;
    // Success, as sim decides it.
    bool ok = done;
    json report = json::array();
    for (const sequencer::SuccessClause& c : scenario.success) {
      bool holds = false;
      std::string line;
      switch (c.kind) {
        case sequencer::SuccessClause::Kind::NoCollision:
          holds = collisions == 0;
          line = "no_collision: " + std::to_string(collisions) + " colliding frames";
          break;
        case sequencer::SuccessClause::Kind::ErrorBelow:
          holds = tasks.count(c.name) && tasks[c.name].final < c.value;
          line = "error_below " + c.name + ": final " +
                 (tasks.count(c.name) ? std::to_string(tasks[c.name].final) : "never pushed");
          break;
        case sequencer::SuccessClause::Kind::Reached:
          for (const auto& [name, at] : steps_reached)
            holds = holds || name == c.name;
          line = "reached " + c.name + ": " + (holds ? "yes" : "no");
          break;
        case sequencer::SuccessClause::Kind::DistanceAbove: {
          const auto it = pairs.find(c.pair.label);
          holds = it == pairs.end() || it->second.min > c.value;
          line = "distance_above " + c.pair.label;
          break;
        }
      }
      ok = ok && holds;
      report.push_back((holds ? "ok   " : "FAIL ") + line);
    }
    out["success"] = ok;
    out["success_report"] = report;
    summary = out.dump(2);
    std::filesystem::create_directories(out_dir);
    std::ofstream(std::filesystem::path(out_dir) / "summary.json") << summary << "\n";
    std::ofstream csv(std::filesystem::path(out_dir) / "timeseries.csv");
    csv << "time,state_seq,min_distance";
    for (const auto& w : scenario.watch)
      csv << ",distance:" << w.label;
    csv << ",qdot_norm\n";
    for (const auto& [s, row] : rows) {
      if (s < start_seq) continue;
      csv << (static_cast<double>(s - start_seq)) * dt << "," << s << "," << row.min_distance;
      for (std::size_t w = 0; w < scenario.watch.size(); ++w)
        csv << "," << (w < row.watch.size() ? row.watch[w] : std::nan(""));
      csv << "," << row.qdot_norm << "\n";
    }
    return ok;
  }

  struct Row {
    double min_distance = std::numeric_limits<double>::quiet_NaN();
    std::vector<double> watch;
    double qdot_norm = std::numeric_limits<double>::quiet_NaN();
  };
  struct Reply {
    std::uint64_t state_seq = 0;
    bool accepted = false;
    std::string reason;
  };

  std::string out_dir;
  config::DeploymentConfig deployment;
  sequencer::System system;
  sequencer::Scenario scenario;
  ct::Participant participant;
  ct::Reader<msg::RobotState> states;
  ct::Reader<msg::ProximityFrame> frames;
  ct::Reader<msg::JointCommand> commands;
  ct::Reader<msg::ControllerStatus> statuses;
  ct::Reader<msg::Health> healths;
  msg::RobotState state;
  msg::ProximityFrame frame;
  msg::JointCommand command;
  msg::ControllerStatus status;
  msg::Health health;
  double dt = 0.005;
  std::map<std::uint64_t, Row> rows;
  std::map<std::string, PairStats> pairs;
  std::map<std::string, TaskStats> tasks;
  std::vector<std::string> task_order;
  std::map<std::string, Reply> replies;
  std::vector<std::string> reply_order;
  struct StackEvent {
    std::uint64_t state_seq;
    std::string event;
    double dq_jump;
  };
  std::vector<StackEvent> stack_events;
  std::vector<std::pair<std::uint64_t, std::string>> safety_events;  // state seq, new state
  std::uint64_t last_state_seq = 0;
  std::int64_t last_state_stamp = 0;
  std::vector<double> period_jitter_us;
  struct CycleFigures {
    double p50 = 0, p99 = 0;
  };
  std::map<std::string, CycleFigures> cycles;
  std::vector<std::pair<std::string, double>> steps_reached;
  std::map<std::uint64_t, long long> lag_histogram;
  std::map<std::string, std::uint64_t> deadline_misses, incompatible_qos;
  std::string latency_detail, safety, min_a_b, summary;
  double min_distance = std::numeric_limits<double>::infinity(), max_dq_step = 0;
  std::uint64_t min_seq = 0, start_seq = 0, last_command_state = 0;
  long long collisions = 0, saturations = 0, frame_count = 0;
  Eigen::VectorXd last_v;
  bool done = false;
};

Recorder::Recorder(const LaunchOptions& options, const std::string& out_dir)
    : impl_(std::make_unique<Impl>(options, out_dir)) {}
Recorder::~Recorder() = default;
void Recorder::poll() {
  impl_->poll();
}
bool Recorder::scenarioDone() const {
  return impl_->done;
}
bool Recorder::finish(const std::string& sequencer_log) {
  return impl_->finish(sequencer_log);
}
std::string Recorder::summaryText() const {
  return impl_->summary;
}

}  // namespace clearance::cli
