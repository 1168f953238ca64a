#include "clearance/transport/convert.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "clearance/config/error.hpp"

namespace clearance::transport {
namespace {

template <typename Array>
Eigen::Vector3d vec3(const Array& a) {
  return {a[0], a[1], a[2]};
}
template <typename Array>
void setVec3(Array& a, const Eigen::Vector3d& v) {
  a[0] = v.x(), a[1] = v.y(), a[2] = v.z();
}
YAML::Node node3(const Eigen::Vector3d& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  n.push_back(v.x());
  n.push_back(v.y());
  n.push_back(v.z());
  return n;
}
template <typename Array>
YAML::Node node3(const Array& a) {
  return node3(vec3(a));
}

std::string linkName(const sequencer::System& s, int link) {
  return link >= 0 ? s.model().links[static_cast<std::size_t>(link)].name : std::string();
}
std::string bodyName(const sequencer::System& s, int body) {
  return s.setup.proximity->bodies()[static_cast<std::size_t>(body)].link;
}

YAML::Node targetNode(const msg::TargetSpec& t) {
  switch (t.kind()) {
    case msg::TARGET_CURRENT:
      // The current position with an orientation of its own ({rpy} or {turn} alone): a map
      // without a place, as the scenario writes it.
      if (!t.has_rotation() && !t.has_turn()) return YAML::Node("current");
      break;
    case msg::TARGET_REFERENCE:
      return YAML::Node("reference");
    default:
      break;
  }
  YAML::Node n(YAML::NodeType::Map);
  switch (t.kind()) {
    case msg::TARGET_CURRENT:
      break;
    case msg::TARGET_ABSOLUTE:
      n["position"] = node3(t.position());
      break;
    case msg::TARGET_OFFSET:
      n["offset"] = node3(t.position());
      break;
    case msg::TARGET_OBSTACLE:
      n["obstacle"] = t.name().to_string();
      break;
    case msg::TARGET_FRAME:
      n["frame"] = t.name().to_string();
      n["offset"] = node3(t.position());
      break;
    default:
      n["unknown_target_kind"] = static_cast<int>(t.kind());  // refused by the schema
  }
  if (t.has_rotation()) n["rpy"] = node3(t.rpy());
  if (t.has_turn()) n["turn"] = node3(t.turn());
  return n;
}

void targetMessage(const sequencer::TargetSpec& t, const sequencer::System& s,
                   msg::TargetSpec& out) {
  using K = sequencer::TargetSpec::Kind;
  out = msg::TargetSpec{};
  setVec3(out.position(), t.position);
  switch (t.kind) {
    case K::Current:
      out.kind(msg::TARGET_CURRENT);
      break;
    case K::Absolute:
      out.kind(msg::TARGET_ABSOLUTE);
      break;
    case K::Offset:
      out.kind(msg::TARGET_OFFSET);
      break;
    case K::Obstacle:
      out.kind(msg::TARGET_OBSTACLE);
      out.name(t.name);
      break;
    case K::Frame:
      out.kind(msg::TARGET_FRAME);
      out.name(linkName(s, t.link));
      break;
    case K::Reference:
      out.kind(msg::TARGET_REFERENCE);
      break;
  }
  if (t.rotation) {
    // rpy with R = Rz(yaw) Ry(pitch) Rx(roll), as the scenario reads it.
    const Eigen::Vector3d ypr = t.rotation->eulerAngles(2, 1, 0);
    out.has_rotation(true);
    setVec3(out.rpy(), Eigen::Vector3d(ypr[2], ypr[1], ypr[0]));
  }
  if (t.turn) {
    out.has_turn(true);
    setVec3(out.turn(), *t.turn);
  }
}

void finite(double v, const std::string& what, const std::string& origin) {
  if (!std::isfinite(v)) throw config::ConfigError(origin + ": " + what + ": not a finite number");
}

}  // namespace

// --- Robot state. ---

void toMessage(std::uint64_t seq, std::int64_t stamp_ns, const Eigen::VectorXd& q,
               const Eigen::VectorXd& v, msg::RobotState& out) {
  out.seq(seq);
  out.stamp_ns(stamp_ns);
  out.q().assign(q.data(), q.data() + q.size());  // capacity kept: no allocation after the first
  out.v().assign(v.data(), v.data() + v.size());
}

bool fromMessage(const msg::RobotState& in, Eigen::VectorXd& q, Eigen::VectorXd& v) {
  if (static_cast<Eigen::Index>(in.q().size()) != q.size() ||
      static_cast<Eigen::Index>(in.v().size()) != v.size())
    return false;
  q = Eigen::Map<const Eigen::VectorXd>(in.q().data(), q.size());
  v = Eigen::Map<const Eigen::VectorXd>(in.v().data(), v.size());
  return true;
}

msg::CommandMode commandMode(control::SafetyState safety, bool no_state) {
  if (no_state) return msg::MODE_NO_STATE;
  switch (safety) {
    case control::SafetyState::Running:
      return msg::MODE_RUNNING;
    case control::SafetyState::Stopping:
      return msg::MODE_STOPPING;
    case control::SafetyState::Holding:
      return msg::MODE_HOLDING;
  }
  return msg::MODE_HOLDING;
}

msg::RobotDescription describe(const sequencer::System& system, double rate_hz) {
  const model::Model& m = system.model();
  msg::RobotDescription d;
  d.robot_name(m.name);
  d.deployment(system.deployment().path.size() < 128 ? system.deployment().path : std::string());
  d.nq(static_cast<std::uint32_t>(m.nq));
  d.nv(static_cast<std::uint32_t>(m.nv));
  d.floating_base(m.floating_base);
  d.rate_hz(rate_hz);
  std::uint64_t hash = 1469598103934665603ull;
  const double scale = system.controller_settings.velocity_limit_scale;
  for (const model::Joint& j : m.joints) {
    if (j.v_index < 0) continue;
    msg::JointInfo info;
    info.name(j.name);
    info.q_index(j.q_index);
    info.v_index(j.v_index);
    info.lower(j.lower);
    info.upper(j.upper);
    info.velocity_limit(j.velocity_limit * scale);
    d.joints().push_back(info);
    for (const char c : j.name)
      hash = (hash ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  }
  d.model_hash(hash);
  return d;
}

// --- Proximity frames. ---

std::uint64_t pairSetHash(const sequencer::System& system) {
  std::uint64_t hash = 1469598103934665603ull;
  for (int k = 0; k < system.layout.self_pairs; ++k)
    for (const char c : system.pairName(system.layout.selfKey(k)))
      hash = (hash ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  return hash;
}

FrameEncoder::FrameEncoder(const sequencer::System& system)
    : system_(system), pair_set_hash_(pairSetHash(system)) {
  const auto n = static_cast<std::size_t>(system.layout.capacity());
  exact_.reserve(n);
  keys_.reserve(n);
  order_.reserve(n);
}

void FrameEncoder::encode(const proximity::ProximityData& data, std::uint64_t state_seq,
                          std::int64_t state_stamp_ns, std::uint64_t seq, std::int64_t stamp_ns,
                          double compute_us, msg::ProximityFrame& out) {
  const sequencer::PairLayout& layout = system_.layout;
  exact_.clear();
  keys_.clear();
  for (std::size_t k = 0; k < data.self_pairs.size(); ++k)
    if (data.self_pairs[k].exact) {
      exact_.push_back(&data.self_pairs[k]);
      keys_.push_back(layout.selfKey(static_cast<int>(k)));
    }
  for (int i = 0; i < data.obstacle_pair_count; ++i) {
    const proximity::PairResult& r = data.obstacle_pairs[static_cast<std::size_t>(i)];
    if (!r.exact) continue;
    exact_.push_back(&r);
    keys_.push_back(layout.obstacleKey(r.obstacle, r.body_a));
  }
  order_.resize(exact_.size());
  for (std::size_t i = 0; i < order_.size(); ++i)
    order_[i] = static_cast<int>(i);
  const auto closer = [&](int a, int b) {
    return exact_[static_cast<std::size_t>(a)]->distance <
           exact_[static_cast<std::size_t>(b)]->distance;
  };
  std::size_t kept = order_.size();
  if (kept > static_cast<std::size_t>(kMaxPairs)) {
    std::nth_element(order_.begin(), order_.begin() + kMaxPairs, order_.end(), closer);
    kept = kMaxPairs;
  }
  out.seq(seq);
  out.stamp_ns(stamp_ns);
  out.state_seq(state_seq);
  out.state_stamp_ns(state_stamp_ns);
  out.compute_us(compute_us);
  out.pair_set_hash(pair_set_hash_);
  out.pair_count(static_cast<std::uint32_t>(data.self_pairs.size()) +
                 static_cast<std::uint32_t>(data.obstacle_pair_count));
  out.exact_count(static_cast<std::uint32_t>(exact_.size()));
  out.dropped(static_cast<std::uint32_t>(exact_.size() - kept));
  out.pairs().resize(kept);
  for (std::size_t i = 0; i < kept; ++i) {
    const auto src = static_cast<std::size_t>(order_[i]);
    const proximity::PairResult& r = *exact_[src];
    msg::PairDistance& p = out.pairs()[i];
    p.key(keys_[src]);
    p.body_a(static_cast<std::int16_t>(r.body_a));
    p.body_b(static_cast<std::int16_t>(r.body_b));
    p.obstacle_slot(static_cast<std::int16_t>(r.obstacle));
    p.distance(r.distance);
    p.activation(r.activation_distance);
    setVec3(p.point_a(), r.point_a);
    setVec3(p.point_b(), r.point_b);
    setVec3(p.normal(), r.normal);
    p.gradient().assign(r.gradient.data(), r.gradient.data() + r.gradient.size());
  }
  const proximity::ObstacleSet& obstacles = *system_.setup.obstacles;
  out.obstacle_names().resize(static_cast<std::size_t>(std::min(obstacles.capacity(), 32)));
  for (std::size_t slot = 0; slot < out.obstacle_names().size(); ++slot) {
    const proximity::Obstacle* o = obstacles.slot(static_cast<int>(slot));
    out.obstacle_names()[slot] = o ? o->name : std::string();
  }
}

FrameSamples::FrameSamples(int capacity)
    : capacity_(capacity), samples_(static_cast<std::size_t>(FrameEncoder::kMaxPairs)) {}

control::ProximityInput FrameSamples::fill(const msg::ProximityFrame& frame, int nv) noexcept {
  control::ProximityInput input;
  input.state_seq = frame.state_seq();
  input.stamp_ns = frame.stamp_ns();
  input.valid = frame.pairs().size() <= samples_.size();
  int n = 0;
  for (const msg::PairDistance& p : frame.pairs()) {
    if (!input.valid) break;
    if (static_cast<int>(p.gradient().size()) != nv || static_cast<int>(p.key()) >= capacity_) {
      input.valid = false;
      break;
    }
    control::DistanceSample& s = samples_[static_cast<std::size_t>(n++)];
    s.pair = p.key();
    s.distance = p.distance();
    s.activation = p.activation();
    s.exact = true;
    s.gradient = p.gradient().data();
  }
  input.samples = samples_.data();
  input.count = input.valid ? n : 0;
  return input;
}

// --- Obstacles. ---

config::ObstacleConfig fromMessage(const msg::Obstacle& in) {
  config::ObstacleConfig o;
  o.name = in.name().to_string();
  const std::string origin = "obstacle '" + o.name + "'";
  if (o.name.empty()) throw config::ConfigError("obstacle: name: expected a non-empty name");
  finite(in.radius(), "radius", origin);
  finite(in.length(), "length", origin);
  for (int i = 0; i < 3; ++i)
    finite(in.half_extents()[static_cast<std::size_t>(i)], "half_extents", origin);
  for (int i = 0; i < 7; ++i)
    finite(in.pose()[static_cast<std::size_t>(i)], "pose", origin);
  finite(in.activation_distance(), "activation_distance", origin);
  switch (in.shape()) {
    case msg::SHAPE_SPHERE:
      o.shape = "sphere";
      if (!(in.radius() > 0)) throw config::ConfigError(origin + ": radius: expected > 0 (m)");
      o.radius = in.radius();
      break;
    case msg::SHAPE_BOX:
      o.shape = "box";
      o.size = 2.0 * vec3(in.half_extents());
      if (!(o.size.minCoeff() > 0))
        throw config::ConfigError(origin + ": half_extents: expected three values > 0 (m)");
      break;
    case msg::SHAPE_CAPSULE:
      o.shape = "capsule";
      if (!(in.radius() > 0) || !(in.length() >= 0))
        throw config::ConfigError(origin + ": radius, length: expected radius > 0, length >= 0");
      o.radius = in.radius();
      o.length = in.length();
      break;
    case msg::SHAPE_CONVEX:
      o.shape = "convex";
      if (in.points().size() % 3 != 0 || in.points().size() < 12)
        throw config::ConfigError(origin + ": points: expected x y z triples, at least 4 points");
      for (std::size_t i = 0; i < in.points().size(); i += 3) {
        for (std::size_t k = 0; k < 3; ++k)
          finite(in.points()[i + k], "points", origin);
        o.points.emplace_back(in.points()[i], in.points()[i + 1], in.points()[i + 2]);
      }
      break;
    default:
      throw config::ConfigError(origin + ": shape: expected sphere, box, capsule or convex");
  }
  o.frame = in.frame().to_string().empty() ? "world" : in.frame().to_string();
  for (int i = 0; i < 7; ++i)
    o.pose[i] = in.pose()[static_cast<std::size_t>(i)];
  const double qn = o.pose.tail<4>().norm();
  if (std::abs(qn - 1.0) > 1e-6) {
    std::ostringstream m;
    m << origin << ": pose: quaternion (qx qy qz qw) of norm " << qn << ", expected 1 within 1e-6";
    throw config::ConfigError(m.str());
  }
  // 0 (the message's default) keeps the deployment's default; a negative one was taken for it.
  if (in.activation_distance() < 0)
    throw config::ConfigError(origin + ": activation_distance: expected >= 0 (m; 0: the default)");
  if (in.activation_distance() > 0) o.activation_distance = in.activation_distance();
  return o;
}

void toMessage(const config::ObstacleConfig& in, msg::Obstacle& out) {
  out = msg::Obstacle{};
  out.name(in.name);
  if (in.shape == "box") {
    out.shape(msg::SHAPE_BOX);
    setVec3(out.half_extents(), 0.5 * in.size);
  } else if (in.shape == "capsule") {
    out.shape(msg::SHAPE_CAPSULE);
    out.radius(in.radius);
    out.length(in.length);
  } else if (in.shape == "convex") {
    out.shape(msg::SHAPE_CONVEX);
    for (const Eigen::Vector3d& p : in.points)
      for (int k = 0; k < 3; ++k)
        out.points().push_back(p[k]);
  } else {
    out.shape(msg::SHAPE_SPHERE);
    out.radius(in.radius);
  }
  out.frame(in.frame);
  for (int i = 0; i < 7; ++i)
    out.pose()[static_cast<std::size_t>(i)] = in.pose[i];
  out.activation_distance(in.activation_distance.value_or(0.0));
}

// --- Task commands. ---

YAML::Node toNode(const msg::TaskCommand& in) {
  YAML::Node root(YAML::NodeType::Map);
  switch (in.op()) {
    case msg::TASK_PUSH: {
      const msg::TaskSpec& s = in.spec();
      YAML::Node t(YAML::NodeType::Map);
      t["name"] = s.name().to_string();
      t["type"] = s.task_type().to_string();
      t["level"] = s.level();
      if (s.has_gain()) t["gain"] = s.gain();
      if (!s.frame().to_string().empty()) t["frame"] = s.frame().to_string();
      if (!s.reference_frame().to_string().empty())
        t["reference_frame"] = s.reference_frame().to_string();
      if (vec3(s.offset()).squaredNorm() > 0 || !std::isfinite(vec3(s.offset()).sum()))
        t["offset"] = node3(s.offset());
      const std::string axes = s.axes().to_string();
      if (!axes.empty()) {
        YAML::Node list(YAML::NodeType::Sequence);
        std::stringstream ss(axes);
        for (std::string a; std::getline(ss, a, ',');)
          list.push_back(a);
        t["axes"] = list;
      }
      if (s.task_type().to_string() == "distance") {
        t["target"] = s.distance_target();
        YAML::Node pair(YAML::NodeType::Sequence);
        pair.push_back(s.pair_a().to_string());
        pair.push_back(s.pair_b().to_string());
        t["pair"] = pair;
      } else if (s.task_type().to_string() != "collision" &&
                 s.task_type().to_string() != "joint_limits") {
        t["target"] = targetNode(s.target());
      }
      if (s.task_type().to_string() == "gaze") t["axis"] = node3(s.axis());
      if (!s.joints().empty()) {
        YAML::Node list(YAML::NodeType::Sequence);
        for (const auto& j : s.joints())
          list.push_back(j.to_string());
        t["joints"] = list;
      }
      if (!s.form().to_string().empty()) t["form"] = s.form().to_string();
      if (s.rows() != 0) t["rows"] = s.rows();
      if (!s.pairs().to_string().empty()) t["pairs"] = s.pairs().to_string();
      if (!s.weights().empty()) {
        YAML::Node list(YAML::NodeType::Sequence);
        for (const msg::PairWeight& w : s.weights()) {
          YAML::Node item(YAML::NodeType::Map), pair(YAML::NodeType::Sequence);
          pair.push_back(w.a().to_string());
          pair.push_back(w.b().to_string());
          item["pair"] = pair;
          item["weight"] = w.weight();
          list.push_back(item);
        }
        t["weights"] = list;
      }
      if (s.has_margin()) t["margin"] = s.margin();
      root["push"] = t;
      break;
    }
    case msg::TASK_REMOVE:
      root["remove"] = in.task_name().to_string();
      break;
    case msg::TASK_UPDATE:
    case msg::TASK_MOVE_TARGET: {
      YAML::Node u(YAML::NodeType::Map);
      u["name"] = in.task_name().to_string();
      if (in.has_gain()) u["gain"] = in.gain();
      if (in.has_target()) u["target"] = targetNode(in.target());
      root[in.op() == msg::TASK_UPDATE ? "update" : "move_target"] = u;
      break;
    }
    case msg::TASK_SET_LEVEL: {
      YAML::Node u(YAML::NodeType::Map);
      u["name"] = in.task_name().to_string();
      u["level"] = in.level();
      root["set_level"] = u;
      break;
    }
    default:
      root["unknown_op"] = static_cast<int>(in.op());  // refused by the schema
  }
  return root;
}

void toMessage(const sequencer::Action& a, const sequencer::System& system, msg::TaskCommand& out) {
  using K = sequencer::Action::Kind;
  out.has_gain(false);
  out.has_target(false);
  out.spec(msg::TaskSpec{});
  switch (a.kind) {
    case K::Push: {
      const sequencer::TaskSpec& t = a.task;
      out.op(msg::TASK_PUSH);
      msg::TaskSpec& s = out.spec();
      s.name(t.name);
      s.task_type(t.type);
      s.level(t.level);
      s.has_gain(t.gain.has_value());
      s.gain(t.gain.value_or(0.0));
      s.frame(linkName(system, t.link));
      s.reference_frame(linkName(system, t.reference_link));
      setVec3(s.offset(), t.offset);
      static const char* names[6] = {"x", "y", "z", "rx", "ry", "rz"};
      std::string axes;
      for (int i = 0; i < 6; ++i)
        if (t.axes[static_cast<std::size_t>(i)])
          axes += std::string(axes.empty() ? "" : ",") + names[i];
      if (t.type == "com") {
        std::string com;
        for (int i = 0; i < 3; ++i)
          if (t.axes[static_cast<std::size_t>(i)])
            com += std::string(com.empty() ? "" : ",") + names[i];
        axes = com;
      }
      // Only the fields the task's type reads: the receiving parser refuses the others.
      if (sequencer::taskTypeReads(t.type, "axes")) s.axes(axes);
      targetMessage(t.target, system, s.target());
      setVec3(s.axis(), t.axis);
      for (const int v : t.joints)
        for (const model::Joint& j : system.model().joints)
          if (j.v_index == v) s.joints().push_back(j.name);
      if (sequencer::taskTypeReads(t.type, "form")) {  // with rows and pairs
        s.form(t.form == control::CollisionTask::Form::Scalar ? "scalar" : "multi");
        s.rows(t.rows.value_or(0));
        s.pairs(t.pairs);
      }
      for (const auto& [pair, weight] : t.weights) {
        msg::PairWeight w;
        w.a(bodyName(system, pair.body_a));
        w.b(bodyName(system, pair.body_b));
        w.weight(weight);
        s.weights().push_back(w);
      }
      if (t.pair) {
        s.pair_a(bodyName(system, t.pair->body_a));
        s.pair_b(t.pair->body_b >= 0 ? bodyName(system, t.pair->body_b) : t.pair->obstacle);
      }
      s.distance_target(t.distance_target);
      s.has_margin(t.margin.has_value());
      s.margin(t.margin.value_or(0.0));
      break;
    }
    case K::Remove:
      out.op(msg::TASK_REMOVE);
      out.task_name(a.name);
      break;
    case K::Update:
    case K::MoveTarget:
      out.op(a.kind == K::Update ? msg::TASK_UPDATE : msg::TASK_MOVE_TARGET);
      out.task_name(a.name);
      out.has_gain(a.gain.has_value());
      out.gain(a.gain.value_or(0.0));
      if (a.target) {
        out.has_target(true);
        targetMessage(*a.target, system, out.target());
      }
      break;
    case K::SetLevel:
      out.op(msg::TASK_SET_LEVEL);
      out.task_name(a.name);
      out.level(a.level);
      break;
    default:
      throw std::invalid_argument("not a task command");
  }
}

}  // namespace clearance::transport
