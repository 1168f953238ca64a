// clearance model --urdf FILE [--package-path NAME=DIR]... [--floating-base] --json
// Prints the model as JSON: nq, nv, joints (order, slots, limits, mimic), links, bodies.

#include <iostream>

#include "clearance/geometry/convex_hull.hpp"
#include "robot_args.hpp"

namespace clearance::cli {
namespace {

int runModel(const std::vector<std::string>& argv) {
  std::vector<std::string> flags = kRobotFlags;
  flags.push_back("json");
  const Args args(argv, flags, kRobotValued);
  const model::RobotDescription robot = loadRobotFromArgs(args, /*load_geometry=*/true);
  const model::Model& m = robot.model;

  nlohmann::json out;
  out["name"] = m.name;
  out["nq"] = m.nq;
  out["nv"] = m.nv;
  out["floating_base"] = m.floating_base;
  out["mass"] = m.total_mass;
  nlohmann::json joints = nlohmann::json::array();
  for (const model::Joint& j : m.joints) {
    if (!j.isMoving() || j.parent_link < 0) continue;  // fixed joints and the free-flyer
    nlohmann::json e;
    e["name"] = j.name;
    e["type"] = model::jointTypeName(j.type);
    e["q_index"] = j.q_index >= 0 ? nlohmann::json(j.q_index) : nlohmann::json(nullptr);
    e["v_index"] = j.v_index >= 0 ? nlohmann::json(j.v_index) : nlohmann::json(nullptr);
    e["lower"] = boundToJson(j.lower);
    e["upper"] = boundToJson(j.upper);
    e["velocity_limit"] = boundToJson(j.velocity_limit);
    e["parent"] = m.links[j.parent_link].name;
    e["child"] = m.links[j.child_link].name;
    if (j.mimic)
      e["mimic"] = {{"joint", m.joints[j.mimic->leader].name},
                    {"multiplier", j.mimic->multiplier},
                    {"offset", j.mimic->offset}};
    joints.push_back(e);
  }
  out["joints"] = joints;
  nlohmann::json links = nlohmann::json::array();
  for (const auto& l : m.links)
    links.push_back(l.name);
  out["links"] = links;
  nlohmann::json bodies = nlohmann::json::array();
  for (const auto& b : robot.bodies) {
    const geometry::ConvexHull hull = geometry::computeConvexHull(b.points);
    bodies.push_back({{"link", b.link},
                      {"points", b.points.size()},
                      {"hull_vertices", hull.vertices.size()},
                      {"aabb", {{"min", toJson(b.aabb_min)}, {"max", toJson(b.aabb_max)}}}});
  }
  out["bodies"] = bodies;
  out["warnings"] = robot.warnings;
  std::cout << (args.flag("json") ? out.dump() : out.dump(2)) << "\n";
  return 0;
}

}  // namespace

CLEARANCE_CLI_VERB("model", "inspect a URDF: joints, slots, limits, bodies", runModel);

}  // namespace clearance::cli
