#include "dds_json.hpp"

#include <set>
#include <stdexcept>

namespace clearance::cli {
namespace {

using nlohmann::json;

template <typename A>
json arr(const A& a) {
  return json(std::vector<double>(a.begin(), a.end()));
}

void vec3(const json& j, const std::string& key, std::array<double, 3>& out) {
  if (!j.is_array() || j.size() != 3)
    throw std::invalid_argument(key + ": expected [x, y, z], got " + j.dump());
  for (std::size_t i = 0; i < 3; ++i) {
    if (!j[i].is_number()) throw std::invalid_argument(key + ": expected numbers, got " + j.dump());
    out[i] = j[i].get<double>();
  }
}

void only(const json& j, const std::string& where, const std::set<std::string>& keys) {
  if (!j.is_object()) throw std::invalid_argument(where + ": expected an object, got " + j.dump());
  for (const auto& [k, v] : j.items())
    if (!keys.count(k)) {
      std::string list;
      for (const auto& x : keys)
        list += (list.empty() ? "" : ", ") + x;
      throw std::invalid_argument(where + ": unknown field '" + k + "'; expected one of " + list);
    }
}

void target(const json& j, msg::TargetSpec& t) {
  t = msg::TargetSpec{};
  if (j.is_string()) {
    const std::string v = j.get<std::string>();
    if (v == "current") return t.kind(msg::TARGET_CURRENT);
    if (v == "reference") return t.kind(msg::TARGET_REFERENCE);
    throw std::invalid_argument("target: '" + v + "'; expected current, reference or an object");
  }
  only(j, "target", {"position", "rpy", "turn", "offset", "obstacle", "frame"});
  if (j.contains("frame")) {
    t.kind(msg::TARGET_FRAME);
    t.name(j["frame"].get<std::string>());
    if (j.contains("offset")) vec3(j["offset"], "target.offset", t.position());
  } else if (j.contains("offset")) {
    t.kind(msg::TARGET_OFFSET);
    vec3(j["offset"], "target.offset", t.position());
  } else if (j.contains("position")) {
    t.kind(msg::TARGET_ABSOLUTE);
    vec3(j["position"], "target.position", t.position());
  } else if (j.contains("obstacle")) {
    t.kind(msg::TARGET_OBSTACLE);
    t.name(j["obstacle"].get<std::string>());
  } else if (j.contains("rpy") || j.contains("turn")) {
    t.kind(msg::TARGET_CURRENT);  // the orientation alone: the position stays where it is
  } else {
    throw std::invalid_argument("target: expected position, offset, obstacle, frame, rpy or turn");
  }
  if (j.contains("rpy")) {
    t.has_rotation(true);
    vec3(j["rpy"], "target.rpy", t.rpy());
  }
  if (j.contains("turn")) {
    t.has_turn(true);
    vec3(j["turn"], "target.turn", t.turn());
  }
}

double number(const json& j, const std::string& key) {
  if (!j.is_number()) throw std::invalid_argument(key + ": expected a number, got " + j.dump());
  return j.get<double>();
}
std::string text(const json& j, const std::string& key) {
  if (!j.is_string()) throw std::invalid_argument(key + ": expected a string, got " + j.dump());
  return j.get<std::string>();
}

}  // namespace

json toJson(const msg::RobotDescription& m) {
  json joints = json::array();
  for (const auto& j : m.joints())
    joints.push_back({{"name", j.name().to_string()},
                      {"q_index", j.q_index()},
                      {"v_index", j.v_index()},
                      {"lower", j.lower()},
                      {"upper", j.upper()},
                      {"velocity_limit", j.velocity_limit()}});
  return {{"robot_name", m.robot_name().to_string()},
          {"deployment", m.deployment().to_string()},
          {"nq", m.nq()},
          {"nv", m.nv()},
          {"floating_base", m.floating_base()},
          {"rate_hz", m.rate_hz()},
          {"model_hash", m.model_hash()},
          {"joints", joints}};
}

json toJson(const msg::RobotState& m) {
  return {{"seq", m.seq()}, {"stamp_ns", m.stamp_ns()}, {"q", m.q()}, {"v", m.v()}};
}

json toJson(const msg::JointCommand& m) {
  static const char* modes[] = {"running", "stopping", "holding", "no_state"};
  return {{"seq", m.seq()},
          {"stamp_ns", m.stamp_ns()},
          {"state_seq", m.state_seq()},
          {"state_stamp_ns", m.state_stamp_ns()},
          {"mode", m.mode() <= msg::MODE_NO_STATE ? modes[m.mode()] : "?"},
          {"v", m.v()}};
}

json toJson(const msg::ProximityFrame& m) {
  json pairs = json::array();
  for (const auto& p : m.pairs())
    pairs.push_back({{"key", p.key()},
                     {"body_a", p.body_a()},
                     {"body_b", p.body_b()},
                     {"obstacle_slot", p.obstacle_slot()},
                     {"distance", p.distance()},
                     {"activation", p.activation()},
                     {"point_a", arr(p.point_a())},
                     {"point_b", arr(p.point_b())},
                     {"normal", arr(p.normal())}});
  json names = json::array();
  for (const auto& n : m.obstacle_names())
    names.push_back(n.to_string());
  return {{"seq", m.seq()},
          {"stamp_ns", m.stamp_ns()},
          {"state_seq", m.state_seq()},
          {"state_stamp_ns", m.state_stamp_ns()},
          {"compute_us", m.compute_us()},
          {"pair_set_hash", m.pair_set_hash()},
          {"pair_count", m.pair_count()},
          {"exact_count", m.exact_count()},
          {"dropped", m.dropped()},
          {"pairs", pairs},
          {"obstacle_names", names}};
}

json toJson(const msg::Obstacle& m) {
  static const char* shapes[] = {"sphere", "box", "capsule", "convex"};
  return {{"name", m.name().to_string()},
          {"shape", m.shape() <= msg::SHAPE_CONVEX ? shapes[m.shape()] : "?"},
          {"radius", m.radius()},
          {"length", m.length()},
          {"half_extents", arr(m.half_extents())},
          {"points", m.points()},
          {"frame", m.frame().to_string()},
          {"pose", arr(m.pose())},
          {"activation_distance", m.activation_distance()}};
}

json toJson(const msg::TaskCommand& m) {
  static const char* ops[] = {"push", "remove", "update", "move_target", "set_level"};
  json j = {{"request_id", m.request_id().to_string()},
            {"apply_at_state_seq", m.apply_at_state_seq()},
            {"op", m.op() <= msg::TASK_SET_LEVEL ? ops[m.op()] : "?"},
            {"task_name", m.task_name().to_string()}};
  if (m.op() == msg::TASK_PUSH)
    j["spec"] = {{"name", m.spec().name().to_string()},
                 {"type", m.spec().task_type().to_string()},
                 {"level", m.spec().level()},
                 {"frame", m.spec().frame().to_string()}};
  return j;
}

json toJson(const msg::ControllerStatus& m) {
  json tasks = json::array(), replies = json::array();
  for (const auto& t : m.tasks())
    tasks.push_back({{"name", t.name().to_string()},
                     {"type", t.task_type().to_string()},
                     {"level", t.level()},
                     {"error", t.error()}});
  for (const auto& r : m.replies())
    replies.push_back({{"request_id", r.request_id().to_string()},
                       {"accepted", r.accepted()},
                       {"reason", r.reason().to_string()}});
  return {{"seq", m.seq()},
          {"stamp_ns", m.stamp_ns()},
          {"state_seq", m.state_seq()},
          {"proximity_state_seq", m.proximity_state_seq()},
          {"corrected", m.corrected()},
          {"safety", m.safety().to_string()},
          {"fault", m.fault().to_string()},
          {"min_distance", m.min_distance()},
          {"solver_us", m.solver_us()},
          {"saturations", m.saturations()},
          {"tasks", tasks},
          {"replies", replies},
          {"exact_pairs", m.exact_pairs()},
          {"transition", m.transition().to_string()},
          {"dq_jump", m.dq_jump()},
          {"plain_jump", m.plain_jump()},
          {"priority_violation", m.priority_violation()},
          {"clamped_steps", m.clamped_steps()},
          {"collision_overflow", m.collision_overflow()},
          {"solver_iterations", m.solver_iterations()},
          {"active_constraints", m.active_constraints()},
          {"cap_reached", m.cap_reached()},
          {"acceleration_bound_steps", m.acceleration_bound_steps()}};
}

json toJson(const msg::Health& m) {
  return {{"service", m.service().to_string()},
          {"seq", m.seq()},
          {"stamp_ns", m.stamp_ns()},
          {"state", m.state().to_string()},
          {"rate_hz", m.rate_hz()},
          {"cycle_p50_us", m.cycle_p50_us()},
          {"cycle_p99_us", m.cycle_p99_us()},
          {"deadline_misses", m.deadline_misses()},
          {"incompatible_qos", m.incompatible_qos()},
          {"detail", m.detail().to_string()}};
}

json toJson(const msg::SequencerCommand& m) {
  static const char* ops[] = {"start", "pause", "event"};
  return {{"op", m.op() <= msg::SEQ_EVENT ? ops[m.op()] : "?"},
          {"event_name", m.event_name().to_string()}};
}

msg::TaskCommand taskCommandFromJson(const std::string& op, const json& j,
                                     const std::string& request_id) {
  msg::TaskCommand c;
  c.request_id(request_id);
  if (op == "push") {
    c.op(msg::TASK_PUSH);
    only(j, "spec",
         {"name", "type", "level", "gain", "frame", "reference_frame", "offset", "axes", "target",
          "axis", "joints", "form", "rows", "pairs", "pair", "margin", "weights"});
    msg::TaskSpec& s = c.spec();
    if (j.contains("name")) s.name(text(j["name"], "name"));
    if (j.contains("type")) s.task_type(text(j["type"], "type"));
    if (j.contains("level")) {
      const double l = number(j["level"], "level");
      if (l != static_cast<int>(l)) throw std::invalid_argument("level: expected an integer");
      s.level(static_cast<int>(l));
    }
    if (j.contains("gain")) {
      s.has_gain(true);
      s.gain(number(j["gain"], "gain"));
    }
    if (j.contains("frame")) s.frame(text(j["frame"], "frame"));
    if (j.contains("reference_frame"))
      s.reference_frame(text(j["reference_frame"], "reference_frame"));
    if (j.contains("offset")) vec3(j["offset"], "offset", s.offset());
    if (j.contains("axes")) {
      std::string axes;
      for (const auto& a : j["axes"])
        axes += (axes.empty() ? "" : ",") + text(a, "axes");
      s.axes(axes);
    }
    const std::string type = s.task_type().to_string();
    if (j.contains("target")) {
      if (type == "distance")
        s.distance_target(number(j["target"], "target"));
      else
        target(j["target"], s.target());
    } else if (type == "posture") {
      s.target().kind(msg::TARGET_REFERENCE);
    }
    s.axis({1, 0, 0});
    if (j.contains("axis")) vec3(j["axis"], "axis", s.axis());
    if (j.contains("joints"))
      for (const auto& n : j["joints"])
        s.joints().push_back(text(n, "joints"));
    if (j.contains("form")) s.form(text(j["form"], "form"));
    if (j.contains("rows")) s.rows(static_cast<int>(number(j["rows"], "rows")));
    if (j.contains("pairs")) s.pairs(text(j["pairs"], "pairs"));
    if (j.contains("pair")) {
      if (!j["pair"].is_array() || j["pair"].size() != 2)
        throw std::invalid_argument("pair: expected [A, B]");
      s.pair_a(text(j["pair"][0], "pair"));
      s.pair_b(text(j["pair"][1], "pair"));
    }
    if (j.contains("margin")) {
      s.has_margin(true);
      s.margin(number(j["margin"], "margin"));
    }
    if (j.contains("weights"))
      for (const auto& w : j["weights"]) {
        only(w, "weights[]", {"pair", "weight"});
        msg::PairWeight pw;
        pw.a(text(w.at("pair").at(0), "weights[].pair"));
        pw.b(text(w.at("pair").at(1), "weights[].pair"));
        pw.weight(number(w.at("weight"), "weights[].weight"));
        s.weights().push_back(pw);
      }
    return c;
  }
  if (op == "remove") {
    c.op(msg::TASK_REMOVE);
    if (j.is_string()) {
      c.task_name(j.get<std::string>());
    } else {
      only(j, "spec", {"name"});
      c.task_name(text(j.at("name"), "name"));
    }
    return c;
  }
  if (op == "update" || op == "move_target") {
    c.op(op == "update" ? msg::TASK_UPDATE : msg::TASK_MOVE_TARGET);
    only(j, "spec", {"name", "gain", "target"});
    c.task_name(text(j.at("name"), "name"));
    if (j.contains("gain")) {
      c.has_gain(true);
      c.gain(number(j["gain"], "gain"));
    }
    if (j.contains("target")) {
      c.has_target(true);
      target(j["target"], c.target());
    }
    return c;
  }
  if (op == "set_level") {
    c.op(msg::TASK_SET_LEVEL);
    only(j, "spec", {"name", "level"});
    c.task_name(text(j.at("name"), "name"));
    c.level(static_cast<int>(number(j.at("level"), "level")));
    return c;
  }
  throw std::invalid_argument("'" + op +
                              "': expected push, remove, update, move_target or set_level");
}

}  // namespace clearance::cli
