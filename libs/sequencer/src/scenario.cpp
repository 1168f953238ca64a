#include "clearance/sequencer/scenario.hpp"

#include <Eigen/Geometry>
#include <map>
#include <set>

#include "clearance/config/error.hpp"
#include "clearance/config/yaml_reader.hpp"
#include "clearance/sequencer/stack_editor.hpp"

namespace clearance::sequencer {
namespace {

using config::YamlReader;

/// Each task type and the fields it reads beyond name, type, level and gain. A field another
/// type reads is refused too: a `margin` on a collision task or `axes` on a posture would
/// otherwise be accepted and do nothing.
const std::map<std::string, std::set<std::string>> kTaskFields = {
    {"frame", {"frame", "reference_frame", "offset", "axes", "target"}},
    {"position", {"frame", "reference_frame", "offset", "axes", "target"}},
    {"orientation", {"frame", "reference_frame", "offset", "axes", "target"}},
    {"com", {"axes", "target"}},
    {"posture", {"joints", "target"}},
    {"gaze", {"frame", "axis", "target"}},
    {"joint_limits", {"margin"}},
    {"collision", {"form", "rows", "pairs", "weights"}},
    {"distance", {"pair", "target"}}};

}  // namespace

bool taskTypeReads(const std::string& type, const std::string& field) {
  if (field == "name" || field == "type" || field == "level" || field == "gain") return true;
  const auto fields = kTaskFields.find(type);
  return fields != kTaskFields.end() && fields->second.count(field) > 0;
}

namespace {

class ScenarioReader {
 public:
  ScenarioReader(const YamlReader& in, const System& system) : in_(in), sys_(system) {}

  int frame(const YAML::Node& node, const std::string& key) const {
    const std::string name = in_.text(node, key);
    const int link = sys_.resolveFrame(name);
    if (link < 0)
      in_.fail(
          node, key,
          "'" + name + "' is neither a role (" + sys_.roleList() + ") nor a link of the robot");
    return link;
  }

  /// [A, B]: roles or links with collision bodies, or one obstacle name.
  PairRef pair(const YAML::Node& node, const std::string& key, bool must_be_checked) const {
    const auto names = in_.pattern(node, key);
    PairRef ref;
    ref.label = names.first + " / " + names.second;
    ref.body_a = sys_.resolveBody(names.first);
    const int b = sys_.resolveBody(names.second);
    const auto& obstacles = sys_.deployment().proximity.obstacles;
    const auto isObstacle = [&](const std::string& n) {
      for (const auto& o : obstacles)
        if (o.name == n) return true;
      return false;
    };
    if (ref.body_a < 0)
      in_.fail(node, key, "'" + names.first + "' is not a role or link with a collision body");
    if (b >= 0) {
      ref.body_b = b;
      if (must_be_checked && sys_.selfPair(ref.body_a, b) < 0)
        in_.fail(node, key,
                 "pair [" + names.first + ", " + names.second +
                     "] is not checked by the deployment (add it to proximity.pairs)");
    } else if (isObstacle(names.second)) {
      ref.obstacle = names.second;
    } else {
      in_.fail(node, key,
               "'" + names.second +
                   "' is not a role or link with a collision body, "
                   "nor an obstacle of the deployment");
    }
    return ref;
  }

  TargetSpec target(const YAML::Node& node, const std::string& key) const {
    TargetSpec t;
    if (node.IsScalar()) {
      const std::string v = in_.text(node, key);
      if (v == "current") return t;
      if (v == "reference") {
        t.kind = TargetSpec::Kind::Reference;
        return t;
      }
      in_.fail(node, key, "'" + v + "'; expected current, reference or a mapping");
    }
    in_.onlyKeys(node, key, {"position", "rpy", "turn", "offset", "obstacle", "frame"});
    if (node["rpy"] && node["turn"])
      in_.fail(node["turn"], key + ".turn",
               "a target's orientation is rpy (absolute) or turn (relative), not both");
    // One place: an absolute position, or an offset from the current point, a frame or an
    // obstacle. A second one would be ignored.
    if (node["position"] && (node["offset"] || node["frame"] || node["obstacle"]))
      in_.fail(node["position"], key + ".position",
               "an absolute position takes no offset, frame or obstacle");
    if (node["frame"] && node["obstacle"])
      in_.fail(node["obstacle"], key + ".obstacle", "a target is a frame or an obstacle, not both");
    if (node["offset"]) {
      t.kind = TargetSpec::Kind::Offset;
      t.position = in_.vector3(node["offset"], key + ".offset");
    }
    if (node["frame"]) {
      // A frame's position, plus `offset` (world axes) when given.
      t.kind = TargetSpec::Kind::Frame;
      t.link = frame(node["frame"], key + ".frame");
    } else if (node["obstacle"]) {
      // An obstacle's centre, plus `offset` (world axes) when given.
      t.kind = TargetSpec::Kind::Obstacle;
      t.name = in_.text(node["obstacle"], key + ".obstacle");
      bool known = false;
      for (const auto& o : sys_.deployment().proximity.obstacles)
        known = known || o.name == t.name;
      if (!known) in_.fail(node["obstacle"], key + ".obstacle", "no obstacle '" + t.name + "'");
    } else if (node["offset"]) {
    } else if (node["position"]) {
      t.kind = TargetSpec::Kind::Absolute;
      t.position = in_.vector3(node["position"], key + ".position");
    }
    if (node["rpy"]) {
      const Eigen::Vector3d rpy = in_.vector3(node["rpy"], key + ".rpy");
      t.rotation = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                    Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                       .toRotationMatrix();
    }
    if (node["turn"]) t.turn = in_.vector3(node["turn"], key + ".turn");
    return t;
  }

  TaskSpec task(const YAML::Node& node, const std::string& key) const {
    in_.onlyKeys(
        node, key,
        {"name", "type", "level", "gain", "frame", "reference_frame", "offset", "axes", "target",
         "axis", "joints", "form", "rows", "pairs", "pair", "margin", "weights"});
    TaskSpec t;
    t.line = node.Mark().line + 1;
    t.name = in_.text(in_.require(node, "name", key + ".name", "a task name"), key + ".name");
    const YAML::Node type = in_.require(node, "type", key + ".type", "a task type");
    t.type = in_.text(type, key + ".type");
    const auto fields = kTaskFields.find(t.type);
    if (fields == kTaskFields.end()) {
      std::string list;
      for (const auto& [k, unused] : kTaskFields)
        list += (list.empty() ? "" : ", ") + k;
      in_.fail(type, key + ".type", "unknown task type '" + t.type + "'; expected one of " + list);
    }
    for (const auto& field : node) {
      const std::string f = field.first.as<std::string>();
      if (taskTypeReads(t.type, f)) continue;
      std::string list = "name, type, level, gain";
      for (const auto& k : fields->second)
        list += ", " + k;
      in_.fail(field.second, key + "." + f,
               "not used by a " + t.type + " task (its fields: " + list + ")");
    }
    if (node["level"])
      t.level = static_cast<int>(in_.integer(node["level"], key + ".level", 0, 63));
    if (node["gain"]) t.gain = in_.nonNegative(node["gain"], key + ".gain");
    const bool framed =
        t.type == "frame" || t.type == "position" || t.type == "orientation" || t.type == "gaze";
    if (framed)
      t.link = frame(in_.require(node, "frame", key + ".frame", "a role or link"), key + ".frame");
    if (node["reference_frame"])
      t.reference_link = frame(node["reference_frame"], key + ".reference_frame");
    if (node["offset"]) t.offset = in_.vector3(node["offset"], key + ".offset");
    if (t.type == "position") t.axes = control::kPositionAxes;
    if (t.type == "orientation") t.axes = control::kOrientationAxes;
    if (const auto a = node["axes"]) {
      if (!a.IsSequence()) in_.fail(a, key + ".axes", "expected a list of x, y, z, rx, ry, rz");
      t.axes = {false, false, false, false, false, false};
      const std::vector<std::string> names = {"x", "y", "z", "rx", "ry", "rz"};
      for (const auto& item : a) {
        const std::string v = in_.text(item, key + ".axes");
        const auto it = std::find(names.begin(), names.end(), v);
        if (it == names.end() || (t.type == "com" && it - names.begin() >= 3))
          in_.fail(item, key + ".axes",
                   "'" + v + "'; expected x, y, z" + (t.type == "com" ? "" : ", rx, ry or rz"));
        t.axes[static_cast<std::size_t>(it - names.begin())] = true;
      }
    }
    if (t.type == "posture") t.target.kind = TargetSpec::Kind::Reference;
    if (node["target"]) {
      if (t.type == "distance") {
        t.distance_target = in_.number(node["target"], key + ".target");  // signed: < 0 presses in
      } else {
        t.target = target(node["target"], key + ".target");
      }
    }
    if (t.type == "gaze" && t.target.kind == TargetSpec::Kind::Current)
      in_.fail(node, key + ".target", "a gaze task needs a target point, obstacle or frame");
    if (t.type == "posture" && node["target"] && !node["target"].IsScalar())
      in_.fail(node["target"], key + ".target", "a posture's target is current or reference");
    if ((t.type == "com" || t.type == "gaze") && (t.target.rotation || t.target.turn))
      in_.fail(node["target"][t.target.turn ? "turn" : "rpy"],
               key + (t.target.turn ? ".target.turn" : ".target.rpy"),
               "a " + t.type + " target is a point: it has no rotation");
    if (node["axis"]) t.axis = in_.vector3(node["axis"], key + ".axis");
    if (!(t.axis.norm() > 0)) in_.fail(node["axis"], key + ".axis", "expected a non-zero vector");
    if (const auto j = node["joints"]) {
      if (!j.IsSequence()) in_.fail(j, key + ".joints", "expected a list of joint names");
      for (const auto& item : j) {
        const std::string name = in_.text(item, key + ".joints");
        const int index = sys_.model().jointIndex(name);
        if (index < 0 || sys_.model().joints[static_cast<std::size_t>(index)].v_index < 0)
          in_.fail(item, key + ".joints", "no actuated joint '" + name + "'");
        t.joints.push_back(sys_.model().joints[static_cast<std::size_t>(index)].v_index);
      }
    }
    if (const auto f = node["form"]) {
      const std::string v = in_.text(f, key + ".form");
      if (v == "scalar")
        t.form = control::CollisionTask::Form::Scalar;
      else if (v == "multi")
        t.form = control::CollisionTask::Form::Multi;
      else
        in_.fail(f, key + ".form", "'" + v + "'; expected scalar or multi");
    }
    if (node["rows"]) t.rows = static_cast<int>(in_.integer(node["rows"], key + ".rows", 1, 64));
    if (const auto p = node["pairs"]) {
      t.pairs = in_.text(p, key + ".pairs");
      if (t.pairs != "self" && t.pairs != "obstacles" && t.pairs != "all")
        in_.fail(p, key + ".pairs", "'" + t.pairs + "'; expected self, obstacles or all");
    }
    if (t.type == "distance")
      t.pair = pair(in_.require(node, "pair", key + ".pair", "[A, B]"), key + ".pair", true);
    if (node["margin"]) t.margin = in_.nonNegative(node["margin"], key + ".margin");
    if (const auto w = node["weights"]) {
      if (!w.IsSequence())
        in_.fail(w, key + ".weights", "expected a list of {pair: [A, B], weight: W}");
      for (const auto& item : w) {
        in_.onlyKeys(item, key + ".weights[]", {"pair", "weight"});
        t.weights.emplace_back(
            pair(in_.require(item, "pair", key + ".weights[].pair", "[A, B]"),
                 key + ".weights[].pair", true),
            in_.positive(in_.require(item, "weight", key + ".weights[].weight", "a weight"),
                         key + ".weights[].weight", "weight"));
        if (t.weights.back().first.body_b < 0)
          in_.fail(item, key + ".weights[].pair", "weights apply to body pairs");
      }
    }
    return t;
  }

  Condition condition(const YAML::Node& node, const std::string& key) const {
    in_.onlyKeys(node, key, {"time", "after", "delay", "error_below", "distance_below", "event"});
    Condition c;
    if (node["time"]) {
      c.kind = Condition::Kind::Time;
      c.value = in_.nonNegative(node["time"], key + ".time");
    } else if (node["after"]) {
      c.kind = Condition::Kind::After;
      c.name = in_.text(node["after"], key + ".after");
      if (node["delay"]) c.value = in_.nonNegative(node["delay"], key + ".delay");
    } else if (const auto e = node["error_below"]) {
      c.kind = Condition::Kind::ErrorBelow;
      in_.onlyKeys(e, key + ".error_below", {"task", "value"});
      c.name = in_.text(in_.require(e, "task", key + ".error_below.task", "a task name"),
                        key + ".error_below.task");
      c.value = in_.nonNegative(in_.require(e, "value", key + ".error_below.value", "a number"),
                                key + ".error_below.value");
    } else if (const auto d = node["distance_below"]) {
      c.kind = Condition::Kind::DistanceBelow;
      in_.onlyKeys(d, key + ".distance_below", {"pair", "value"});
      c.pair = pair(in_.require(d, "pair", key + ".distance_below.pair", "[A, B]"),
                    key + ".distance_below.pair", true);
      c.value = in_.number(in_.require(d, "value", key + ".distance_below.value", "a number"),
                           key + ".distance_below.value");
    } else if (node["event"]) {
      c.kind = Condition::Kind::Event;
      c.name = in_.text(node["event"], key + ".event");
    } else {
      in_.fail(node, key, "expected time, after, error_below, distance_below or event");
    }
    return c;
  }

  Action action(const YAML::Node& node, const std::string& key) const {
    if (node.IsScalar() && node.Scalar() == "walk") {
      Action a;
      a.kind = Action::Kind::Walk;
      return a;
    }
    if (!node.IsMap() || node.size() != 1)
      in_.fail(node, key,
               "expected one of push, remove, update, move_target, set_level, "
               "add_obstacle, move_obstacle, remove_obstacle, fault, walk");
    const std::string verb = node.begin()->first.as<std::string>();
    const YAML::Node v = node.begin()->second;
    const std::string k = key + "." + verb;
    Action a;
    a.line = node.Mark().line + 1;
    if (verb == "push") {
      a.kind = Action::Kind::Push;
      a.task = task(v, k);
    } else if (verb == "remove") {
      a.kind = Action::Kind::Remove;
      a.name = in_.text(v, k);
    } else if (verb == "update" || verb == "move_target") {
      a.kind = verb == "update" ? Action::Kind::Update : Action::Kind::MoveTarget;
      in_.onlyKeys(v, k, {"name", "gain", "target"});
      a.name = in_.text(in_.require(v, "name", k + ".name", "a task name"), k + ".name");
      if (v["gain"]) a.gain = in_.nonNegative(v["gain"], k + ".gain");
      if (v["target"]) a.target = target(v["target"], k + ".target");
    } else if (verb == "set_level") {
      a.kind = Action::Kind::SetLevel;
      in_.onlyKeys(v, k, {"name", "level"});
      a.name = in_.text(in_.require(v, "name", k + ".name", "a task name"), k + ".name");
      a.level = static_cast<int>(
          in_.integer(in_.require(v, "level", k + ".level", "a level"), k + ".level", 0, 63));
    } else if (verb == "add_obstacle") {
      a.kind = Action::Kind::AddObstacle;
      // Same fields as proximity.obstacles entries; read through a one-entry deployment section.
      in_.onlyKeys(v, k,
                   {"name", "shape", "radius", "length", "size", "points", "frame", "pose",
                    "activation_distance"});
      a.obstacle.name = in_.text(in_.require(v, "name", k + ".name", "a name"), k + ".name");
      a.obstacle.shape = "sphere";
      a.obstacle.radius =
          in_.positive(in_.require(v, "radius", k + ".radius", "a radius (m)"), k + ".radius", "m");
      if (v["shape"] && in_.text(v["shape"], k + ".shape") != "sphere")
        in_.fail(v["shape"], k + ".shape",
                 "scenarios add spheres; declare other shapes in the "
                 "deployment's proximity.obstacles");
      a.obstacle.pose << 0, 0, 0, 0, 0, 0, 1;
      if (v["pose"]) a.obstacle.pose.head<3>() = in_.vector3(v["pose"], k + ".pose");
      if (v["activation_distance"])
        a.obstacle.activation_distance =
            in_.nonNegative(v["activation_distance"], k + ".activation_distance");
    } else if (verb == "move_obstacle") {
      a.kind = Action::Kind::MoveObstacle;
      in_.onlyKeys(v, k, {"name", "position", "frame", "offset"});
      a.name = in_.text(in_.require(v, "name", k + ".name", "a name"), k + ".name");
      a.target = TargetSpec{};
      if (v["frame"]) {
        // At a frame's position when the step fires, plus `offset` (world axes).
        a.target->kind = TargetSpec::Kind::Frame;
        a.target->link = frame(v["frame"], k + ".frame");
        if (v["offset"]) a.target->position = in_.vector3(v["offset"], k + ".offset");
      } else {
        a.target->kind = TargetSpec::Kind::Absolute;
        a.target->position =
            in_.vector3(in_.require(v, "position", k + ".position", "[x, y, z] or frame + offset"),
                        k + ".position");
      }
    } else if (verb == "remove_obstacle") {
      a.kind = Action::Kind::RemoveObstacle;
      a.name = in_.text(v, k);
    } else if (verb == "fault") {
      a.kind = Action::Kind::Fault;
      in_.onlyKeys(v, k, {"input", "kind", "for"});
      const std::string input =
          in_.text(in_.require(v, "input", k + ".input", "proximity or state"), k + ".input");
      if (input == "proximity")
        a.fault.input = FaultSpec::Input::Proximity;
      else if (input == "state")
        a.fault.input = FaultSpec::Input::State;
      else
        in_.fail(v["input"], k + ".input", "'" + input + "'; expected proximity or state");
      const std::string kind =
          in_.text(in_.require(v, "kind", k + ".kind", "stale or nan"), k + ".kind");
      if (kind == "stale")
        a.fault.kind = FaultSpec::Kind::Stale;
      else if (kind == "nan")
        a.fault.kind = FaultSpec::Kind::NaN;
      else
        in_.fail(v["kind"], k + ".kind", "'" + kind + "'; expected stale or nan");
      if (v["for"]) a.fault.duration = in_.positive(v["for"], k + ".for", "s");
    } else if (verb == "walk") {
      a.kind = Action::Kind::Walk;
      in_.onlyKeys(v, k,
                   {"steps", "length", "duration", "height", "left_foot", "right_foot", "com"});
      if (v["steps"])
        a.walk.steps = static_cast<int>(in_.integer(v["steps"], k + ".steps", 1, 100));
      if (v["length"]) a.walk.length = in_.number(v["length"], k + ".length");
      if (v["duration"]) a.walk.duration = in_.positive(v["duration"], k + ".duration", "s");
      if (v["height"]) a.walk.height = in_.nonNegative(v["height"], k + ".height");
      if (v["left_foot"]) a.walk.left_foot = in_.text(v["left_foot"], k + ".left_foot");
      if (v["right_foot"]) a.walk.right_foot = in_.text(v["right_foot"], k + ".right_foot");
      if (v["com"]) a.walk.com = in_.text(v["com"], k + ".com");
    } else {
      in_.fail(node, key,
               "unknown action '" + verb +
                   "'; expected push, remove, update, "
                   "move_target, set_level, add_obstacle, move_obstacle, remove_obstacle, "
                   "fault or walk");
    }
    return a;
  }

 private:
  const YamlReader& in_;
  const System& sys_;
};

}  // namespace

Action parseCommand(const YAML::Node& node, const System& system, const std::string& origin) {
  const YamlReader in(origin);
  const ScenarioReader read(in, system);
  Action a = read.action(node, "command");
  if (!StackEditor::editsStack(a) || a.kind == Action::Kind::Walk)
    in.fail(node, "command",
            "task commands push, remove, update, move_target or set_level; obstacles have "
            "their own topic, faults and walks belong to scenarios");
  return a;
}

Scenario loadScenario(const std::string& path, const System& system) {
  const YAML::Node root = YamlReader::loadFile(path, "scenario file");
  const YamlReader in(path);
  in.onlyKeys(root, "", {"name", "description", "duration", "tasks", "steps", "success", "watch"});
  const ScenarioReader read(in, system);
  Scenario s;
  s.path = path;
  s.name = root["name"] ? in.text(root["name"], "name") : path;
  if (root["duration"]) s.duration = in.positive(root["duration"], "duration", "s");
  std::set<std::string> names;  // every task name the file defines
  if (const auto t = root["tasks"]) {
    if (!t.IsSequence()) in.fail(t, "tasks", "expected a list of tasks");
    int i = 0;
    for (const auto& item : t) {
      s.tasks.push_back(read.task(item, "tasks[" + std::to_string(i++) + "]"));
      if (!names.insert(s.tasks.back().name).second)
        in.fail(item, "tasks", "task name '" + s.tasks.back().name + "' used twice");
    }
  }
  std::set<std::string> step_names;
  if (const auto st = root["steps"]) {
    if (!st.IsSequence()) in.fail(st, "steps", "expected a list of steps");
    int i = 0;
    for (const auto& item : st) {
      const std::string key = "steps[" + std::to_string(i++) + "]";
      in.onlyKeys(item, key, {"name", "when", "do"});
      Step step;
      step.line = item.Mark().line + 1;
      step.name = item["name"] ? in.text(item["name"], key + ".name") : key;
      // `after` and `reached` name steps, and steps_reached reports them by name.
      if (step_names.count(step.name))
        in.fail(item["name"] ? item["name"] : item, key + ".name",
                "step name '" + step.name + "' used twice");
      step.when =
          read.condition(in.require(item, "when", key + ".when", "a condition"), key + ".when");
      if (step.when.kind == Condition::Kind::After && !step_names.count(step.when.name))
        in.fail(item["when"], key + ".when.after", "no earlier step '" + step.when.name + "'");
      const YAML::Node actions = in.require(item, "do", key + ".do", "a list of actions");
      if (!actions.IsSequence()) in.fail(actions, key + ".do", "expected a list of actions");
      int j = 0;
      for (const auto& a : actions) {
        step.actions.push_back(read.action(a, key + ".do[" + std::to_string(j++) + "]"));
        const Action& act = step.actions.back();
        if (act.kind == Action::Kind::Push) names.insert(act.task.name);
        const bool names_task =
            act.kind == Action::Kind::Remove || act.kind == Action::Kind::Update ||
            act.kind == Action::Kind::MoveTarget || act.kind == Action::Kind::SetLevel;
        if (names_task && !names.count(act.name))
          in.fail(a, key + ".do", "no task '" + act.name + "' defined before this step");
      }
      if (step.when.kind == Condition::Kind::ErrorBelow && !names.count(step.when.name))
        in.fail(item["when"], key + ".when.error_below.task", "no task '" + step.when.name + "'");
      step_names.insert(step.name);
      s.steps.push_back(std::move(step));
    }
  }
  if (const auto su = root["success"]) {
    if (!su.IsSequence()) in.fail(su, "success", "expected a list of clauses");
    for (const auto& item : su) {
      SuccessClause c;
      if (item.IsScalar() && item.Scalar() == "no_collision") {
        c.kind = SuccessClause::Kind::NoCollision;
      } else if (item.IsMap() && item["error_below"]) {
        c.kind = SuccessClause::Kind::ErrorBelow;
        const auto e = item["error_below"];
        c.name = in.text(in.require(e, "task", "success.error_below.task", "a task"),
                         "success.error_below.task");
        if (!names.count(c.name))
          in.fail(e, "success.error_below.task", "no task '" + c.name + "'");
        c.value = in.nonNegative(in.require(e, "value", "success.error_below.value", "a number"),
                                 "success.error_below.value");
      } else if (item.IsMap() && item["reached"]) {
        c.kind = SuccessClause::Kind::Reached;
        c.name = in.text(item["reached"], "success.reached");
        if (!step_names.count(c.name)) in.fail(item, "success.reached", "no step '" + c.name + "'");
      } else if (item.IsMap() && item["distance_above"]) {
        c.kind = SuccessClause::Kind::DistanceAbove;
        const auto d = item["distance_above"];
        c.pair = read.pair(in.require(d, "pair", "success.distance_above.pair", "[A, B]"),
                           "success.distance_above.pair", true);
        c.value = in.number(in.require(d, "value", "success.distance_above.value", "a number"),
                            "success.distance_above.value");
      } else {
        in.fail(item, "success", "expected no_collision, error_below, reached or distance_above");
      }
      s.success.push_back(c);
    }
  }
  if (const auto w = root["watch"]) {
    if (!w.IsSequence()) in.fail(w, "watch", "expected a list of pairs [A, B]");
    for (const auto& item : w)
      s.watch.push_back(read.pair(item, "watch", true));
  }
  return s;
}

}  // namespace clearance::sequencer
