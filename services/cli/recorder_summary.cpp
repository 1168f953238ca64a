#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>

#include "clearance/control/controller.hpp"
#include "clearance/sequencer/figures.hpp"
#include "recorder_impl.hpp"

namespace clearance::cli {

bool Recorder::Impl::finish(const std::string& sequencer_log) {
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
bool Recorder::Impl::successReport(sequencer::SimResult& r) {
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

bool Recorder::Impl::same(const sequencer::PairRef& ref, const PairRecord& rec) {
  if (ref.body_b >= 0)
    return (rec.body_a == ref.body_a && rec.body_b == ref.body_b) ||
           (rec.body_a == ref.body_b && rec.body_b == ref.body_a);
  return rec.body_b < 0 && rec.body_a == ref.body_a && rec.obstacle == ref.obstacle;
}

/// distances.svg, errors.svg, gradients.csv/.svg, as sim draws them (sequencer::writeFigures).
void Recorder::Impl::writeFigures() const {
  sequencer::FigureSeries f;
  f.velocity_names = system.model().velocityNames();
  for (const auto& w : scenario.watch) {
    f.watch_names.push_back(w.label);
    double activation = std::numeric_limits<double>::quiet_NaN();
    for (const auto& [key, rec] : pair_records)
      if (same(w, rec)) activation = rec.stats.activation;
    f.watch_activation.push_back(activation);
  }
  f.watch_distance.resize(scenario.watch.size());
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
  sequencer::writeFigures(out_dir, scenario.name, f, task_order);
}

}  // namespace clearance::cli
