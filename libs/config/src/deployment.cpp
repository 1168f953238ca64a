#include "clearance/config/deployment.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "clearance/config/error.hpp"
#include "clearance/config/yaml_reader.hpp"

namespace clearance::config {
namespace fs = std::filesystem;

namespace {

void readRobot(const YamlReader& in, const YAML::Node& node, RobotConfig& out) {
  in.onlyKeys(node, "robot",
              {"urdf", "package_paths", "floating_base", "reference_posture", "frames"});
  if (!node["urdf"]) in.fail(node, "robot.urdf", "missing; expected the path of the robot's URDF");
  out.urdf = in.pathValue(node["urdf"], "robot.urdf");
  if (const auto p = node["package_paths"]) {
    if (!p.IsMap()) in.fail(p, "robot.package_paths", "expected a mapping NAME: DIR");
    in.distinctKeys(p, "robot.package_paths");
    for (const auto& kv : p)
      out.package_paths[kv.first.as<std::string>()] =
          in.pathValue(kv.second, "robot.package_paths." + kv.first.as<std::string>());
  }
  if (const auto f = node["floating_base"])
    out.floating_base = in.boolean(f, "robot.floating_base");
  if (const auto r = node["reference_posture"]) {
    if (!r.IsMap()) in.fail(r, "robot.reference_posture", "expected a mapping JOINT: VALUE");
    in.distinctKeys(r, "robot.reference_posture");
    for (const auto& kv : r)
      out.reference_posture[kv.first.as<std::string>()] =
          in.number(kv.second, "robot.reference_posture." + kv.first.as<std::string>());
  }
  if (const auto f = node["frames"]) {
    if (!f.IsMap()) in.fail(f, "robot.frames", "expected a mapping ROLE: LINK");
    in.distinctKeys(f, "robot.frames");
    for (const auto& kv : f)
      out.frames[kv.first.as<std::string>()] =
          in.text(kv.second, "robot.frames." + kv.first.as<std::string>());
  }
}

void readControl(const YamlReader& in, const YAML::Node& node, ControlConfig& out) {
  in.onlyKeys(node, "control",
              {"rate_hz",
               "lambda",
               "mu",
               "kappa",
               "collision_rows",
               "damping",
               "damping_threshold",
               "max_acceleration",
               "staleness_states",
               "stop_ramp",
               "max_levels",
               "max_rows",
               "velocity_limit_scale",
               "joint_limit_margin",
               "collision_gain",
               "transition",
               "trust_radius",
               "goal_damping",
               "goal_step_memory",
               "solver",
               "hqp_max_iterations",
               "acceleration_bounds",
               "position_bound_gain",
               "joint_clamping",
               "clamp_deceleration",
               "damper_damping",
               "damper_security",
               "damper_rows",
               "damper_overrides",
               "damper_influence"});
  const auto positive = [&](const char* key, double& value, const char* unit) {
    if (const auto n = node[key]) value = in.positive(n, std::string("control.") + key, unit);
  };
  const auto boolean = [&](const char* key, bool& value) {
    if (const auto n = node[key]) {
      const std::string name = std::string("control.") + key, v = in.text(n, name);
      if (v != "true" && v != "false") in.fail(n, name, "'" + v + "'; expected true or false");
      value = v == "true";
    }
  };
  positive("rate_hz", out.rate_hz, "Hz");
  positive("lambda", out.lambda, "1/s");
  positive("mu", out.mu, "1/s");
  positive("collision_gain", out.collision_gain, "1/s");
  positive("max_acceleration", out.max_acceleration, "rad/s^2");
  positive("stop_ramp", out.stop_ramp, "s");
  positive("velocity_limit_scale", out.velocity_limit_scale, "fraction of the URDF limits");
  positive("damping", out.damping, "damping factor");
  positive("damping_threshold", out.damping_threshold, "singular value");
  positive("trust_radius", out.trust_radius, "rad/s");
  if (const auto n = node["goal_damping"])
    out.goal_damping = in.nonNegative(n, "control.goal_damping");
  if (const auto n = node["goal_step_memory"])
    out.goal_step_memory = in.nonNegative(n, "control.goal_step_memory");
  if (const auto n = node["kappa"]) out.kappa = in.nonNegative(n, "control.kappa");
  if (const auto n = node["joint_limit_margin"]) {
    out.joint_limit_margin = in.nonNegative(n, "control.joint_limit_margin");
    if (out.joint_limit_margin >= 0.5)
      in.fail(n, "control.joint_limit_margin", "expected a fraction of the range below 0.5");
  }
  if (const auto n = node["collision_rows"])
    out.collision_rows = static_cast<int>(in.integer(n, "control.collision_rows", 1, 64));
  if (const auto n = node["staleness_states"])
    out.staleness_states = static_cast<int>(in.integer(n, "control.staleness_states", 3, 1000));
  if (const auto n = node["max_levels"])
    out.max_levels = static_cast<int>(in.integer(n, "control.max_levels", 1, 64));
  if (const auto n = node["max_rows"])
    out.max_rows = static_cast<int>(in.integer(n, "control.max_rows", 1, 1024));
  if (const auto n = node["transition"]) {
    out.transition = in.text(n, "control.transition");
    if (out.transition != "task" && out.transition != "joint" && out.transition != "plain")
      in.fail(n, "control.transition", "'" + out.transition + "'; expected task, joint or plain");
  }
  if (const auto n = node["solver"]) {
    out.solver = in.text(n, "control.solver");
    if (out.solver != "projection" && out.solver != "hqp")
      in.fail(n, "control.solver", "'" + out.solver + "'; expected projection or hqp");
  }
  if (const auto n = node["hqp_max_iterations"])
    out.hqp_max_iterations =
        static_cast<int>(in.integer(n, "control.hqp_max_iterations", 1, 10000));
  boolean("acceleration_bounds", out.acceleration_bounds);
  positive("position_bound_gain", out.position_bound_gain, "1/s");
  boolean("joint_clamping", out.joint_clamping);
  positive("clamp_deceleration", out.clamp_deceleration, "rad/s^2");
  if (out.clamp_deceleration > out.max_acceleration)
    in.fail(node["clamp_deceleration"] ? node["clamp_deceleration"] : node,
            "control.clamp_deceleration",
            "expected at most control.max_acceleration = " + std::to_string(out.max_acceleration));
  positive("damper_damping", out.damper_damping, "m/s");
  if (const auto n = node["damper_security"])
    out.damper_security = in.nonNegative(n, "control.damper_security");
  positive("damper_influence", out.damper_influence, "m");
  if (out.damper_influence <= out.damper_security)
    in.fail(node["damper_influence"] ? node["damper_influence"] : node, "control.damper_influence",
            "expected above control.damper_security = " + std::to_string(out.damper_security));
  if (const auto list = node["damper_overrides"]) {
    const std::string key = "control.damper_overrides";
    if (!list.IsSequence())
      in.fail(list, key,
              "expected a list of {pair: [A, B], damping: XI, security: DS, influence: DI}");
    for (const auto& item : list) {
      in.onlyKeys(item, key + "[]", {"pair", "damping", "security", "influence"});
      ControlConfig::DamperOverride o;
      o.pair = in.pattern(in.require(item, "pair", key + "[].pair", "two link patterns [A, B]"),
                          key + "[].pair");
      if (item["damping"]) o.damping = in.positive(item["damping"], key + "[].damping", "m/s");
      if (item["security"]) o.security = in.nonNegative(item["security"], key + "[].security");
      if (item["influence"])
        o.influence = in.positive(item["influence"], key + "[].influence", "m");
      if (!o.damping && !o.security && !o.influence)
        in.fail(item, key + "[]", "expected at least one of damping, security, influence");
      out.damper_overrides.push_back(o);
    }
  }
  if (const auto n = node["damper_rows"])
    out.damper_rows = static_cast<int>(in.integer(n, "control.damper_rows", 1, 1024));
  if (out.rate_hz > 100000) in.fail(node["rate_hz"], "control.rate_hz", "expected at most 100 kHz");
}

Radii readRadii(const YamlReader& in, const YAML::Node& node, const std::string& key,
                const Radii& defaults) {
  in.onlyKeys(node, key, {"r", "R"});
  Radii radii = defaults;
  if (node["r"]) radii.r = in.positive(node["r"], key + ".r", "m");
  if (node["R"]) radii.R = in.positive(node["R"], key + ".R", "m");
  if (!(radii.R > radii.r))
    in.fail(
        node, key,
        "expected r < R, got r = " + std::to_string(radii.r) + ", R = " + std::to_string(radii.R));
  return radii;
}

void readPairs(const YamlReader& in, const YAML::Node& node, PairsConfig& out) {
  in.onlyKeys(node, "proximity.pairs",
              {"mode", "groups", "include", "exclude", "srdf", "samples", "seed", "activation"});
  if (const auto m = node["mode"]) {
    const std::string mode = in.text(m, "proximity.pairs.mode");
    if (mode == "explicit")
      out.mode = PairsConfig::Mode::Explicit;
    else if (mode == "srdf")
      out.mode = PairsConfig::Mode::Srdf;
    else if (mode == "all")
      out.mode = PairsConfig::Mode::All;
    else if (mode == "automatic")
      out.mode = PairsConfig::Mode::Automatic;
    else
      in.fail(m, "proximity.pairs.mode",
              "'" + mode + "'; expected explicit, srdf, all or automatic");
  }
  if (const auto g = node["groups"]) {
    if (!g.IsMap()) in.fail(g, "proximity.pairs.groups", "expected a mapping GROUP: [links...]");
    in.distinctKeys(g, "proximity.pairs.groups");
    for (const auto& kv : g) {
      const std::string name = kv.first.as<std::string>();
      if (!kv.second.IsSequence())
        in.fail(kv.second, "proximity.pairs.groups." + name,
                "expected a list of link names or globs");
      for (const auto& item : kv.second)
        out.groups[name].push_back(in.text(item, "proximity.pairs.groups." + name));
    }
  }
  for (const char* list : {"include", "exclude"}) {
    const auto l = node[list];
    if (!l) continue;
    const std::string key = std::string("proximity.pairs.") + list;
    if (!l.IsSequence()) in.fail(l, key, "expected a list of pairs [A, B]");
    for (const auto& item : l)
      (std::string(list) == "include" ? out.include : out.exclude).push_back(in.pattern(item, key));
  }
  if (const auto s = node["srdf"]) out.srdf = in.pathValue(s, "proximity.pairs.srdf");
  if (out.mode == PairsConfig::Mode::Srdf && out.srdf.empty())
    in.fail(node, "proximity.pairs.srdf", "missing; mode srdf needs the SRDF's path");
  if (out.mode == PairsConfig::Mode::Explicit && out.include.empty())
    in.fail(node, "proximity.pairs.include", "missing; mode explicit needs a list of pairs");
  if (const auto n = node["samples"])
    out.samples = static_cast<int>(in.integer(n, "proximity.pairs.samples", 1, 10000000));
  if (const auto n = node["seed"])
    out.seed = static_cast<unsigned>(in.integer(n, "proximity.pairs.seed", 0, 4294967295LL));
  if (const auto a = node["activation"]) {
    if (!a.IsSequence())
      in.fail(a, "proximity.pairs.activation", "expected a list of {pair: [A, B], distance: D}");
    for (const auto& item : a) {
      in.onlyKeys(item, "proximity.pairs.activation[]", {"pair", "distance"});
      if (!item["pair"] || !item["distance"])
        in.fail(item, "proximity.pairs.activation[]", "expected pair and distance");
      out.activation_overrides.emplace_back(
          in.pattern(item["pair"], "proximity.pairs.activation[].pair"),
          in.nonNegative(item["distance"], "proximity.pairs.activation[].distance"));
    }
  }
}

ObstacleConfig readObstacle(const YamlReader& in, const YAML::Node& node, int index) {
  const std::string key = "proximity.obstacles[" + std::to_string(index) + "]";
  in.onlyKeys(node, key,
              {"name", "shape", "radius", "length", "size", "points", "frame", "pose",
               "activation_distance"});
  ObstacleConfig o;
  if (!node["name"]) in.fail(node, key + ".name", "missing");
  o.name = in.text(node["name"], key + ".name");
  if (!node["shape"])
    in.fail(node, key + ".shape", "missing; expected sphere, box, capsule or convex");
  o.shape = in.text(node["shape"], key + ".shape");
  if (o.shape == "sphere" || o.shape == "capsule") {
    if (!node["radius"]) in.fail(node, key + ".radius", "missing");
    o.radius = in.positive(node["radius"], key + ".radius", "m");
    if (o.shape == "capsule") {
      if (!node["length"]) in.fail(node, key + ".length", "missing");
      o.length = in.positive(node["length"], key + ".length", "m");
    }
  } else if (o.shape == "box") {
    if (!node["size"]) in.fail(node, key + ".size", "missing; expected [x, y, z] full sizes");
    o.size = in.vector3(node["size"], key + ".size");
    if (!(o.size.minCoeff() > 0))
      in.fail(node["size"], key + ".size", "expected positive sizes (m)");
  } else if (o.shape == "convex") {
    if (!node["points"] || !node["points"].IsSequence() || node["points"].size() == 0)
      in.fail(node, key + ".points", "missing; expected a list of [x, y, z]");
    for (const auto& p : node["points"])
      o.points.push_back(in.vector3(p, key + ".points"));
  } else {
    in.fail(node["shape"], key + ".shape",
            "'" + o.shape + "'; expected sphere, box, capsule or convex");
  }
  // A size key another shape uses is a mistake, not something to ignore.
  const std::map<std::string, std::set<std::string>> kSizeKeys = {{"sphere", {"radius"}},
                                                                  {"capsule", {"radius", "length"}},
                                                                  {"box", {"size"}},
                                                                  {"convex", {"points"}}};
  for (const char* size_key : {"radius", "length", "size", "points"})
    if (node[size_key] && !kSizeKeys.at(o.shape).count(size_key))
      in.fail(node[size_key], key + "." + size_key, std::string("not used by shape ") + o.shape);
  if (node["frame"]) o.frame = in.text(node["frame"], key + ".frame");
  o.pose << 0, 0, 0, 0, 0, 0, 1;
  if (const auto p = node["pose"]) {
    if (!p.IsSequence() || (p.size() != 3 && p.size() != 7))
      in.fail(p, key + ".pose", "expected [x, y, z] or [x, y, z, qx, qy, qz, qw]");
    for (size_t i = 0; i < p.size(); ++i)
      o.pose[static_cast<int>(i)] = in.number(p[i], key + ".pose");
    if (std::abs(o.pose.tail<4>().norm() - 1.0) > 1e-6)
      in.fail(p, key + ".pose", "quaternion is not of unit norm");
  }
  if (node["activation_distance"])
    o.activation_distance =
        in.nonNegative(node["activation_distance"], key + ".activation_distance");
  return o;
}

void readProximity(const YamlReader& in, const YAML::Node& node, ProximityConfig& out) {
  in.onlyKeys(node, "proximity",
              {"volumes", "radii", "overrides", "activation_distance", "monitoring_distance",
               "cache", "pairs", "obstacles", "max_obstacles", "simplify"});
  if (const auto v = node["volumes"]) {
    const std::string value = in.text(v, "proximity.volumes");
    if (value == "stpbv")
      out.volumes = ProximityConfig::Volumes::StpBv;
    else if (value == "hull")
      out.volumes = ProximityConfig::Volumes::Hull;
    else
      in.fail(v, "proximity.volumes", "'" + value + "': expected stpbv or hull");
  }
  if (const auto r = node["radii"]) out.radii = readRadii(in, r, "proximity.radii", out.radii);
  if (const auto o = node["overrides"]) {
    if (!o.IsMap()) in.fail(o, "proximity.overrides", "expected a mapping LINK: {r, R}");
    in.distinctKeys(o, "proximity.overrides");
    for (const auto& kv : o) {
      const std::string link = kv.first.as<std::string>();
      out.overrides[link] = readRadii(in, kv.second, "proximity.overrides." + link, out.radii);
    }
  }
  if (const auto sn = node["simplify"]) {
    const auto readSimplify = [&](const YAML::Node& n, const std::string& key,
                                  ProximityConfig::Simplify base, bool with_links) {
      if (with_links)
        in.onlyKeys(n, key, {"max_error", "max_vertices", "links"});
      else
        in.onlyKeys(n, key, {"max_error", "max_vertices"});
      if (n["max_error"]) base.max_error = in.nonNegative(n["max_error"], key + ".max_error");
      if (n["max_vertices"])
        base.max_vertices =
            static_cast<int>(in.integer(n["max_vertices"], key + ".max_vertices", 4, 1000000));
      if (base.max_vertices > 0 && !(base.max_error > 0))
        in.fail(n, key, "max_vertices needs max_error (the error bound is what is guaranteed)");
      return base;
    };
    out.simplify = readSimplify(sn, "proximity.simplify", out.simplify, true);
    if (const auto links = sn["links"]) {
      if (!links.IsMap())
        in.fail(links, "proximity.simplify.links",
                "expected a mapping LINK: {max_error, max_vertices}");
      in.distinctKeys(links, "proximity.simplify.links");
      for (const auto& kv : links) {
        const std::string link = kv.first.as<std::string>();
        out.simplify_links[link] =
            readSimplify(kv.second, "proximity.simplify.links." + link, out.simplify, false);
      }
    }
  }
  if (const auto a = node["activation_distance"])
    out.activation_distance = in.nonNegative(a, "proximity.activation_distance");
  if (const auto m = node["monitoring_distance"])
    out.monitoring_distance = in.nonNegative(m, "proximity.monitoring_distance");
  if (out.monitoring_distance < out.activation_distance)
    in.fail(node, "proximity.monitoring_distance", "expected >= activation_distance");
  if (const auto c = node["cache"]) {
    const std::string value = in.text(c, "proximity.cache");
    out.cache_dir = value.empty() || value == "none" ? "" : resolveConfigPath(value, in.dir());
  }
  if (const auto p = node["pairs"]) readPairs(in, p, out.pairs);
  if (const auto m = node["max_obstacles"])
    out.max_obstacles = static_cast<int>(in.integer(m, "proximity.max_obstacles", 0, 4096));
  if (const auto obs = node["obstacles"]) {
    if (!obs.IsSequence()) in.fail(obs, "proximity.obstacles", "expected a list");
    int i = 0;
    for (const auto& o : obs) {
      out.obstacles.push_back(readObstacle(in, o, i));
      for (int k = 0; k < i; ++k)
        if (out.obstacles[static_cast<std::size_t>(k)].name == out.obstacles.back().name)
          in.fail(o["name"] ? o["name"] : o, "proximity.obstacles[" + std::to_string(i) + "].name",
                  "'" + out.obstacles.back().name + "' is already the name of obstacles[" +
                      std::to_string(k) + "]; obstacle names are unique");
      ++i;
    }
    if (static_cast<int>(out.obstacles.size()) > out.max_obstacles)
      in.fail(obs, "proximity.obstacles", "more obstacles than max_obstacles");
  }
}

void readDds(const YamlReader& in, const YAML::Node& node, DdsConfig& out) {
  in.onlyKeys(node, "dds", {"domain", "qos_profiles"});
  if (const auto d = node["domain"])
    out.domain = static_cast<int>(in.integer(d, "dds.domain", 0, kMaxDomainId));
  if (const auto q = node["qos_profiles"]) {
    out.qos_profiles = in.pathValue(q, "dds.qos_profiles");
    // Checked here rather than at participant creation so the message points at the line.
    if (!fs::is_regular_file(out.qos_profiles))
      in.fail(q, "dds.qos_profiles",
              "'" + out.qos_profiles + "': no such file; expected a Fast DDS XML profile file");
  }
}

void readService(const YamlReader& in, const YAML::Node& node, const std::string& key,
                 ServiceConfig& out) {
  in.onlyKeys(node, key, {"cpu", "priority"});
  if (const auto c = node["cpu"]) out.cpu = static_cast<int>(in.integer(c, key + ".cpu", -1, 1023));
  if (const auto p = node["priority"])
    out.priority = static_cast<int>(in.integer(p, key + ".priority", 0, 99));
}

void readServices(const YamlReader& in, const YAML::Node& node, ServicesConfig& out) {
  in.onlyKeys(node, "services", {"robot_state", "proximity", "controller", "sequencer"});
  const std::pair<const char*, ServiceConfig*> services[] = {{"robot_state", &out.robot_state},
                                                             {"proximity", &out.proximity},
                                                             {"controller", &out.controller},
                                                             {"sequencer", &out.sequencer}};
  for (const auto& [name, service] : services)
    if (const auto n = node[name]) readService(in, n, std::string("services.") + name, *service);
}

/// Parses the whole of `text` as an integer in [0, kMaxDomainId]; nullopt otherwise.
std::optional<int> parseDomain(const std::string& text) {
  if (text.empty() || text.size() > 3) return std::nullopt;
  int value = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
    value = value * 10 + (c - '0');
  }
  if (value > kMaxDomainId) return std::nullopt;
  return value;
}

}  // namespace

std::string defaultQosProfilesPath() {
  return CLEARANCE_DEFAULT_QOS_PROFILES;
}

int effectiveDomain(const DdsConfig& dds, std::optional<int> cli_domain) {
  const std::string expected =
      ": expected a DDS domain id, an integer in [0, " + std::to_string(kMaxDomainId) + "]";
  if (cli_domain) {
    if (*cli_domain < 0 || *cli_domain > kMaxDomainId)
      throw ConfigError("--domain " + std::to_string(*cli_domain) + expected);
    return *cli_domain;
  }
  if (const char* env = std::getenv("CLEARANCE_DOMAIN_ID"); env && *env) {
    const auto value = parseDomain(env);
    if (!value) throw ConfigError(std::string("CLEARANCE_DOMAIN_ID='") + env + "'" + expected);
    return *value;
  }
  if (dds.domain < 0 || dds.domain > kMaxDomainId)
    throw ConfigError("dds.domain " + std::to_string(dds.domain) + expected);
  return dds.domain;
}

std::string effectiveQosProfiles(const DdsConfig& dds) {
  if (const char* env = std::getenv("CLEARANCE_QOS_PROFILES"); env && *env) return env;
  return dds.qos_profiles;
}

std::string sharedDataDirectory() {
  if (const char* env = std::getenv("CLEARANCE_SHARED"); env && *env) return env;
  return CLEARANCE_DEFAULT_SHARED;
}

std::string resolveConfigPath(const std::string& value, const std::string& base_directory) {
  std::string out;
  for (size_t i = 0; i < value.size(); ++i) {
    if (value[i] == '$' && i + 1 < value.size() && value[i + 1] == '{') {
      const size_t end = value.find('}', i);
      if (end == std::string::npos) throw ConfigError("path '" + value + "': unterminated ${");
      const std::string var = value.substr(i + 2, end - i - 2);
      if (var == "CLEARANCE_SHARED") {
        out += sharedDataDirectory();
      } else if (const char* env = std::getenv(var.c_str())) {
        out += env;
      } else {
        throw ConfigError("path '" + value + "': environment variable " + var + " is not set");
      }
      i = end;
    } else {
      out += value[i];
    }
  }
  if (out.rfind("~/", 0) == 0) {
    const char* home = std::getenv("HOME");
    out = std::string(home ? home : "") + out.substr(1);
  }
  const fs::path p(out);
  return (p.is_absolute() ? p : fs::path(base_directory) / p).lexically_normal().string();
}

DeploymentConfig loadDeploymentConfig(const std::string& path) {
  const YAML::Node root = YamlReader::loadFile(path, "deployment file");
  const YamlReader in(path);
  if (!root.IsMap())
    in.fail(root, "(top level)", "expected a mapping with robot: and proximity: sections");
  // A misspelt section (`controler:`) must not silently fall back to the defaults.
  in.onlyKeys(root, "", {"robot", "proximity", "control", "scenario", "dds", "services"});
  DeploymentConfig config;
  config.path = path;
  if (!root["robot"]) in.fail(root, "robot", "missing section");
  readRobot(in, root["robot"], config.robot);
  if (const auto p = root["proximity"]) readProximity(in, p, config.proximity);
  if (const auto c = root["control"]) readControl(in, c, config.control);
  if (const auto s = root["scenario"]) config.scenario = in.pathValue(s, "scenario");
  if (const auto d = root["dds"]) readDds(in, d, config.dds);
  if (const auto s = root["services"]) readServices(in, s, config.services);
  return config;
}

}  // namespace clearance::config
