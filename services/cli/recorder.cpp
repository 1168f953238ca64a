#include "recorder.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <tuple>

#include "recorder_impl.hpp"

namespace clearance::cli {

void Recorder::Impl::poll() {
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
        ts.level = t.level();
        task_order.push_back(name);
      }
      // A task whose data come after it (a distance task's pair) reports NaN until then.
      if (std::isnan(ts.initial) && std::isfinite(t.error())) ts.initial = t.error();
      ts.final = t.error();
      row.task_error[name] = t.error();
    }
    if (!status.transition().to_string().empty())
      stack_events.push_back({status.state_seq(), status.transition().to_string(), status.dq_jump(),
                              status.plain_jump()});
    for (const msg::CommandReply& r : status.replies()) {
      const std::string id = r.request_id().to_string();
      if (replies.count(id)) continue;
      replies[id] = {status.state_seq(), r.accepted(), r.reason().to_string()};
      reply_order.push_back(id);
    }
    if (status.safety().to_string() != safety) {
      safety = status.safety().to_string();
      safety_events.push_back(
          {status.state_seq(),
           safety + (status.fault().to_string() != "none" ? " (" + status.fault().to_string() + ")"
                                                          : "")});
    }
  }
  // robot-state's clock: the period between consecutive states' send stamps.
  while (states.take(state)) {
    if (system.model().floating_base && !state.q().empty()) rows[state.seq()].base_x = state.q()[0];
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

std::string Recorder::Impl::pairLabel(const msg::PairDistance& p) const {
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
void Recorder::Impl::recordPair(std::uint64_t seq, const msg::PairDistance& p) {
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

bool Recorder::Impl::matches(const sequencer::PairRef& ref, const msg::PairDistance& p) const {
  if (ref.body_b >= 0)
    return (p.body_a() == ref.body_a && p.body_b() == ref.body_b) ||
           (p.body_a() == ref.body_b && p.body_b() == ref.body_a);
  const auto slot = static_cast<std::size_t>(p.obstacle_slot());
  return p.body_b() < 0 && p.body_a() == ref.body_a && slot < frame.obstacle_names().size() &&
         frame.obstacle_names()[slot] == ref.obstacle;
}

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
