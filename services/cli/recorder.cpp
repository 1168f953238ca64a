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
#include "clearance/control/controller.hpp"
#include "clearance/sequencer/figures.hpp"
#include "clearance/sequencer/scenario.hpp"
#include "clearance/sequencer/simulation.hpp"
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

  /// sim's per-pair figures (SimResult::PairStats), by pair key, and what the frame said of it.
  struct PairRecord {
    sequencer::SimResult::PairStats stats;
    std::int16_t body_a = -1, body_b = -1;
    std::string obstacle;
    std::uint64_t crossing_seq = 0, previous_seq = 0;
    double previous_distance = 0;
    std::vector<double> previous_gradient;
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
        recordPair(s, p);
        if (p.distance() < 0) collided = true;
        if (p.distance() < min_d) {
          min_d = p.distance();
          if (min_d < min_distance) {
            min_distance = min_d;
            min_a_b = pairLabel(p);
            min_key = p.key();
            min_seq = s;
          }
        }
      }
      if (collided) ++collisions;
      auto& row = rows[s];
      row.min_distance = min_d;
      row.watch.assign(scenario.watch.size(), std::numeric_limits<double>::quiet_NaN());
      for (std::size_t w = 0; w < scenario.watch.size(); ++w)
        for (const msg::PairDistance& p : frame.pairs())
          if (matches(scenario.watch[w], p)) {
            row.watch[w] = p.distance();
            if (w == 0) row.gradient.assign(p.gradient().begin(), p.gradient().end());
          }
      proximity_us.push_back(frame.compute_us());
      ++frame_count;
    }
    while (commands.take(command)) {
      if (command.state_seq() <= last_command_state) continue;
      const Eigen::Map<const Eigen::VectorXd> v(command.v().data(),
                                                static_cast<Eigen::Index>(command.v().size()));
      if (last_v.size() == v.size()) {
        const double step = (v - last_v).lpNorm<Eigen::Infinity>();
        if (step > max_dq_step) {
          max_dq_step = step;
          max_dq_seq = command.state_seq();
        }
      }
      last_v = v;
      last_command_state = command.state_seq();
      rows[command.state_seq()].qdot_norm = v.norm();
    }
    while (statuses.take(status)) {
      const std::uint64_t lag = status.state_seq() - status.proximity_state_seq();
      if (status.proximity_state_seq() > 0) ++lag_histogram[std::min<std::uint64_t>(lag, 10)];
      saturations = status.saturations();
      clamped_steps = status.clamped_steps();
      collision_overflow = status.collision_overflow();
      cap_reached = status.cap_reached();
      acceleration_bound_steps = status.acceleration_bound_steps();
      max_priority_violation = std::max(max_priority_violation, status.priority_violation());
      solver_us.push_back(status.solver_us());
      iterations.push_back(static_cast<double>(status.solver_iterations()));
      active.push_back(static_cast<double>(status.active_constraints()));
      auto& row = rows[status.state_seq()];
      for (const msg::TaskState& t : status.tasks()) {
        const std::string name = t.name().to_string();
        TaskStats& ts = tasks[name];
        if (!ts.seen) {
          ts.seen = true;
          ts.initial = t.error();
          ts.level = t.level();
          task_order.push_back(name);
        }
        ts.final = t.error();
        row.task_error[name] = t.error();
      }
      if (!status.transition().to_string().empty())
        stack_events.push_back({status.state_seq(), status.transition().to_string(),
                                status.dq_jump(), status.plain_jump()});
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
      if (system.model().floating_base && !state.q().empty())
        rows[state.seq()].base_x = state.q()[0];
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
  /// sim's per-pair figures (Run::record), from the frames: the crossing of α (speed and
  /// gradient then), the deepest point after it, the return within 1 mm of α, the largest
  /// change of the gradient between consecutive frames.
  void recordPair(std::uint64_t seq, const msg::PairDistance& p) {
    auto [it, fresh] = pair_records.try_emplace(p.key());
    PairRecord& r = it->second;
    sequencer::SimResult::PairStats& ps = r.stats;
    if (fresh) {
      std::tie(ps.a, ps.b) = system.pairNames(static_cast<control::PairKey>(p.key()));
      r.body_a = p.body_a();
      r.body_b = p.body_b();
      const auto slot = static_cast<std::size_t>(p.obstacle_slot());
      if (p.body_b() < 0 && slot < frame.obstacle_names().size()) {
        r.obstacle = frame.obstacle_names()[slot].to_string();
        ps.b = r.obstacle;
      }
    }
    const double d = p.distance();
    ps.activation = p.activation();
    ps.min_distance = std::min(ps.min_distance, d);
    ps.final_distance = d;
    if (!ps.engaged && d < p.activation()) {
      ps.engaged = true;
      r.crossing_seq = seq;
      if (!fresh && seq > r.previous_seq)
        ps.crossing_speed = std::max(
            0.0, (r.previous_distance - d) / (static_cast<double>(seq - r.previous_seq) * dt));
      double l1 = 0;
      for (const double g : p.gradient())
        l1 += std::abs(g);
      ps.crossing_gradient = l1;
    }
    if (ps.engaged) {
      ps.min_after_crossing = std::min(ps.min_after_crossing, d);
      if (ps.return_time < 0 && d > p.activation() - 1e-3 && seq > r.crossing_seq &&
          ps.min_after_crossing < d)
        ps.return_time = static_cast<double>(seq - r.crossing_seq) * dt;
    }
    if (r.previous_gradient.size() == p.gradient().size()) {
      double step = 0;
      for (std::size_t i = 0; i < p.gradient().size(); ++i)
        step +=
            (p.gradient()[i] - r.previous_gradient[i]) * (p.gradient()[i] - r.previous_gradient[i]);
      ps.max_gradient_step = std::max(ps.max_gradient_step, std::sqrt(step));
    }
    r.previous_gradient.assign(p.gradient().begin(), p.gradient().end());
    r.previous_distance = d;
    r.previous_seq = seq;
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
    const auto scenarioTime = [&](std::uint64_t seq) {
      return (static_cast<double>(seq) - static_cast<double>(start_seq)) * dt;
    };
    // sim's summary (summaryJson), filled from the topics; then the distributed run's own keys.
    sequencer::SimResult r;
    r.scenario = scenario.name;
    r.dt = dt;
    r.steps = rows.empty() ? 0 : static_cast<int>(rows.rbegin()->first - start_seq);
    r.collisions = static_cast<int>(collisions);
    r.min_distance.value = min_distance;
    r.min_distance.t = scenarioTime(min_seq);
    if (const auto it = pair_records.find(min_key); it != pair_records.end()) {
      r.min_distance.a = it->second.stats.a;
      r.min_distance.b = it->second.stats.b;
    }
    for (const auto& [key, rec] : pair_records)
      r.pairs.push_back(rec.stats);
    for (const auto& name : task_order) {
      const TaskStats& t = tasks[name];
      r.tasks.push_back({name, t.level, t.initial, t.final});
    }
    r.steps_reached = steps_reached;
    for (const StackEvent& e : stack_events)
      if (e.state_seq >= start_seq)  // before the scenario: the warm-up (a resumption)
        r.transitions.push_back({scenarioTime(e.state_seq), e.event, e.dq_jump, e.plain_jump});
    r.saturations = saturations;
    r.limited_steps = 0;  // the controller has no output limiter
    r.clamped_steps = clamped_steps;
    r.max_dq_step = max_dq_step;
    r.max_dq_step_t = scenarioTime(max_dq_seq);
    r.max_priority_violation = max_priority_violation;
    r.solver_median_us = sequencer::percentile(solver_us, 0.5);
    r.solver_p99_us = sequencer::percentile(solver_us, 0.99);
    r.proximity_median_us = sequencer::percentile(proximity_us, 0.5);
    r.proximity_p99_us = sequencer::percentile(proximity_us, 0.99);
    r.stop_ramp = control::effectiveStopRamp(system.model(), system.controller_settings);
    for (const auto& [seq, what] : safety_events)
      if (seq >= start_seq) r.safety.push_back({scenarioTime(seq), what});
    r.collision_overflow = collision_overflow;
    r.notes = system.notes;
    // Feet: the distributed run has no scripted walk, so both feet support; the figure is the
    // feet tasks' error as the controller reports it (all their axes), from the start on.
    for (const auto& [seq, row] : rows) {
      if (seq < start_seq) continue;
      for (const char* foot : {"left_foot", "right_foot"})
        if (const auto it = row.task_error.find(foot); it != row.task_error.end())
          r.support_foot_error = std::max(r.support_foot_error, it->second);
    }
    if (system.model().floating_base) {
      const auto first = rows.lower_bound(start_seq);
      double x0 = std::numeric_limits<double>::quiet_NaN(), x1 = x0;
      for (auto it = first; it != rows.end(); ++it)
        if (std::isfinite(it->second.base_x)) {
          if (!std::isfinite(x0)) x0 = it->second.base_x;
          x1 = it->second.base_x;
        }
      if (std::isfinite(x0)) r.base_advance = x1 - x0;
    }
    r.solver.name =
        system.controller_settings.solver == control::SolverKind::Hqp ? "hqp" : "projection";
    r.solver.iterations_median = sequencer::percentile(iterations, 0.5);
    r.solver.iterations_max = sequencer::percentile(iterations, 1.0);
    r.solver.active_median = sequencer::percentile(active, 0.5);
    r.solver.active_max = sequencer::percentile(active, 1.0);
    r.solver.cap_reached = cap_reached;
    r.solver.acceleration_bound_steps = acceleration_bound_steps;
    r.success = successReport(r);
    json out = json::parse(sequencer::summaryJson(r));
    out["min_distance"]["pair"] = min_a_b;  // "a / b", as the log lines print it

    // Every command's reply: accepted ones in `commands`, refused ones with their reason.
    json accepted = json::array(), refused = json::array();
    for (const auto& id : reply_order) {
      const Reply& reply = replies[id];
      if (reply.accepted)
        accepted.push_back({{"t", scenarioTime(reply.state_seq)}, {"request_id", id}});
      else
        refused.push_back(
            {{"t", scenarioTime(reply.state_seq)}, {"request_id", id}, {"reason", reply.reason}});
    }
    out["commands"] = accepted;
    out["refused_commands"] = refused;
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
    out["period_jitter_us"] = {{"median", sequencer::percentile(period_jitter_us, 0.5)},
                               {"p99", sequencer::percentile(period_jitter_us, 0.99)},
                               {"max", sequencer::percentile(period_jitter_us, 1.0)},
                               {"samples", period_jitter_us.size()}};
    json cycle = json::object();
    for (const auto& [service, c] : cycles)
      cycle[service] = {{"p50", c.p50}, {"p99_worst", c.p99}};
    out["cycle_us"] = cycle;  // each service's loop time, from its health reports
    long long misses = 0, incompatible = 0;
    for (const auto& [service, m] : deadline_misses)
      misses += static_cast<long long>(m);
    for (const auto& [service, m] : incompatible_qos)
      incompatible += static_cast<long long>(m);
    out["deadline_misses"] = misses;
    out["incompatible_qos"] = incompatible;
    out["frames"] = frame_count;
    const bool ok = r.success;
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
    writeFigures();
    return ok;
  }

  /// sim's success clauses on what was recorded; fills r.success_report.
  bool successReport(sequencer::SimResult& r) {
    bool ok = done;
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
          double d = 1e9;
          for (const auto& [key, rec] : pair_records)
            if (same(c.pair, rec)) d = rec.stats.min_distance;
          holds = d > c.value;
          line = "distance_above " + c.pair.label + ": min " + std::to_string(d);
          break;
        }
      }
      ok = ok && holds;
      r.success_report.push_back((holds ? "ok   " : "FAIL ") + line);
    }
    return ok;
  }
  static bool same(const sequencer::PairRef& ref, const PairRecord& rec) {
    if (ref.body_b >= 0)
      return (rec.body_a == ref.body_a && rec.body_b == ref.body_b) ||
             (rec.body_a == ref.body_b && rec.body_b == ref.body_a);
    return rec.body_b < 0 && rec.body_a == ref.body_a && rec.obstacle == ref.obstacle;
  }

  /// distances.svg, errors.svg, gradients.csv/.svg, as sim draws them (sequencer::writeFigures).
  void writeFigures() const {
    sequencer::FigureSeries f;
    for (const auto& w : scenario.watch)
      f.watch_names.push_back(w.label);
    f.watch_distance.resize(scenario.watch.size());
    f.task_order = task_order;
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    for (const auto& [seq, row] : rows) {
      if (seq < start_seq) continue;
      f.t.push_back(static_cast<double>(seq - start_seq) * dt);
      f.min_distance.push_back(row.min_distance);
      for (std::size_t w = 0; w < scenario.watch.size(); ++w)
        f.watch_distance[w].push_back(w < row.watch.size() ? row.watch[w] : kNaN);
      f.gradient.push_back(row.gradient);
      for (const auto& name : task_order) {
        const auto it = row.task_error.find(name);
        f.task_error[name].push_back(it != row.task_error.end() ? it->second : kNaN);
      }
    }
    sequencer::writeFigures(out_dir, scenario.name, f);
  }

  /// What the topics said of one robot state.
  struct Row {
    double min_distance = std::numeric_limits<double>::quiet_NaN();
    std::vector<double> watch;
    std::vector<double> gradient;  ///< the first watched pair's ∂δ/∂q
    double qdot_norm = std::numeric_limits<double>::quiet_NaN();
    double base_x = std::numeric_limits<double>::quiet_NaN();  ///< floating base, m
    std::map<std::string, double> task_error;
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
  std::map<std::uint32_t, PairRecord> pair_records;  // by pair key
  std::map<std::string, TaskStats> tasks;
  std::vector<std::string> task_order;
  std::map<std::string, Reply> replies;
  std::vector<std::string> reply_order;
  struct StackEvent {
    std::uint64_t state_seq;
    std::string event;
    double dq_jump, plain_jump;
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
  double max_priority_violation = 0;
  std::uint64_t min_seq = 0, start_seq = 0, last_command_state = 0, max_dq_seq = 0;
  std::uint32_t min_key = 0;
  long long collisions = 0, saturations = 0, frame_count = 0;
  long long clamped_steps = 0, collision_overflow = 0, cap_reached = 0,
            acceleration_bound_steps = 0;
  std::vector<double> proximity_us, solver_us, iterations, active;  // per frame, per cycle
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
