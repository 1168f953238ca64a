#include <nlohmann/json.hpp>

#include "clearance/sequencer/simulation.hpp"

namespace clearance::sequencer {

std::string summaryJson(const SimResult& r, bool with_timing) {
  using nlohmann::json;
  json out;
  out["scenario"] = r.scenario;
  out["steps"] = r.steps;
  out["dt"] = r.dt;
  out["success"] = r.success;
  out["success_report"] = r.success_report;
  out["collisions"] = r.collisions;
  out["min_distance"] = {{"value", r.min_distance.value},
                         {"a", r.min_distance.a},
                         {"b", r.min_distance.b},
                         {"t", r.min_distance.t}};
  json pairs = json::array();
  for (const auto& p : r.pairs)
    pairs.push_back({{"a", p.a},
                     {"b", p.b},
                     {"min_distance", p.min_distance},
                     {"activation", p.activation},
                     {"engaged", p.engaged},
                     {"crossing_speed", p.crossing_speed},
                     {"crossing_gradient_l1", p.crossing_gradient},
                     {"max_gradient_step", p.max_gradient_step},
                     {"min_after_crossing", p.engaged ? json(p.min_after_crossing) : json(nullptr)},
                     {"return_time", p.return_time >= 0 ? json(p.return_time) : json(nullptr)},
                     {"final_distance", p.final_distance}});
  out["pairs"] = pairs;
  json tasks = json::array();
  for (const auto& t : r.tasks)
    tasks.push_back({{"name", t.name},
                     {"level", t.level},
                     {"initial_error", t.initial_error},
                     {"final_error", t.final_error}});
  out["tasks"] = tasks;
  json reached = json::array();
  for (const auto& [name, t] : r.steps_reached)
    reached.push_back({{"name", name}, {"t", t}});
  out["steps_reached"] = reached;
  json transitions = json::array();
  for (const auto& t : r.transitions) {
    json e = {{"t", t.t}, {"event", t.event}, {"dq_jump", t.dq_jump}, {"plain_jump", t.plain_jump}};
    if (t.decay > 0.0) e["decay"] = t.decay;  // only where the blend's μ is known (not over DDS)
    transitions.push_back(e);
  }
  out["transitions"] = transitions;
  out["saturations"] = r.saturations;
  out["limited_steps"] = r.limited_steps;
  out["clamped_steps"] = r.clamped_steps;
  out["max_dq_step"] = r.max_dq_step;
  out["max_dq_step_t"] = r.max_dq_step_t;
  out["max_priority_violation"] = r.max_priority_violation;
  out["stop_ramp"] = r.stop_ramp;
  json safety = json::array();
  for (const auto& s : r.safety)
    safety.push_back({{"t", s.t}, {"what", s.what}});
  out["safety"] = safety;
  out["collision_overflow"] = r.collision_overflow;
  out["base_advance"] = r.base_advance;
  out["support_foot_error"] = r.support_foot_error;
  out["swing_foot_error"] = r.swing_foot_error;
  out["notes"] = r.notes;
  out["solver"] = {
      {"name", r.solver.name},
      {"iterations", {{"median", r.solver.iterations_median}, {"max", r.solver.iterations_max}}},
      {"active_constraints", {{"median", r.solver.active_median}, {"max", r.solver.active_max}}},
      {"cap_reached", r.solver.cap_reached},
      {"acceleration_bound_steps", r.solver.acceleration_bound_steps}};
  if (with_timing) {
    out["solver_time_us"] = {{"median", r.solver_median_us}, {"p99", r.solver_p99_us}};
    out["proximity_time_us"] = {{"median", r.proximity_median_us}, {"p99", r.proximity_p99_us}};
  }
  return out.dump(2);
}

}  // namespace clearance::sequencer
