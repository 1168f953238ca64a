// URDF -> Model + collision point sets.
//
// urdfdom parses the file, but two things it does are wrong for us, so the XML is also read with
// tinyxml2: its joint maps are alphabetical (we need document order for the depth-first joint
// order of DESIGN.md), and when two joints name the same child link the last one silently wins
// (a kinematic loop we must refuse).

#include "clearance/model/urdf_loader.hpp"

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <unordered_map>

#include "clearance/model/error.hpp"
#include "clearance/model/mesh_loader.hpp"
#include "clearance/model/primitive_points.hpp"

namespace clearance::model {
namespace fs = std::filesystem;

namespace {

/// Collects urdfdom's console_bridge messages during one parse, so that they can be put in our
/// error message (urdfdom's own messages do not name the file).
class CapturedLog : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages.push_back(text);
  }
  std::vector<std::string> messages;
};

std::mutex g_console_mutex;  // console_bridge's handler is process-global

struct XmlJoint {
  std::string name, type, parent, child;
  bool has_mimic = false;
  bool zero_axis = false;
  int line = 0;
};

/// What tinyxml2 sees of the document: joints in document order and the checks urdfdom skips.
std::vector<XmlJoint> readXmlJoints(const std::string& xml, const std::string& source) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) {
    std::ostringstream msg;
    msg << source << ": malformed XML at line " << doc.ErrorLineNum() << ": " << doc.ErrorStr();
    throw ModelError(msg.str());
  }
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) throw ModelError(source + ": no <robot> element; expected a URDF document");
  // Collision geometries urdfdom does not know are dropped by it without failing the parse
  // (Debian's urdfdom has no capsule): refuse them here, by name.
  for (auto* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
    int index = 0;
    for (auto* c = l->FirstChildElement("collision"); c;
         c = c->NextSiblingElement("collision"), ++index) {
      const tinyxml2::XMLElement* g = c->FirstChildElement("geometry");
      const tinyxml2::XMLElement* shape = g ? g->FirstChildElement() : nullptr;
      const std::string kind = shape ? shape->Name() : "";
      if (kind != "box" && kind != "cylinder" && kind != "sphere" && kind != "mesh") {
        std::ostringstream msg;
        msg << source << ": link '" << (l->Attribute("name") ? l->Attribute("name") : "?")
            << "' collision #" << index << " (line " << c->GetLineNum() << ") has geometry '"
            << (kind.empty() ? "(none)" : kind) << "'; expected box, cylinder, sphere or mesh";
        throw ModelError(msg.str());
      }
    }
  }
  std::vector<XmlJoint> joints;
  for (auto* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
    XmlJoint j;
    j.line = e->GetLineNum();
    if (const char* s = e->Attribute("name")) j.name = s;
    if (const char* s = e->Attribute("type")) j.type = s;
    if (auto* p = e->FirstChildElement("parent"); p && p->Attribute("link"))
      j.parent = p->Attribute("link");
    if (auto* c = e->FirstChildElement("child"); c && c->Attribute("link"))
      j.child = c->Attribute("link");
    j.has_mimic = e->FirstChildElement("mimic") != nullptr;
    if (auto* a = e->FirstChildElement("axis"); a && a->Attribute("xyz")) {
      std::istringstream in(a->Attribute("xyz"));
      double x = 0, y = 0, z = 0;
      in >> x >> y >> z;
      j.zero_axis = x == 0.0 && y == 0.0 && z == 0.0;
    }
    joints.push_back(j);
  }
  // A link with two parents is a kinematic loop; urdfdom would keep the last silently.
  std::map<std::string, const XmlJoint*> parent_of;
  for (const auto& j : joints) {
    auto [it, inserted] = parent_of.emplace(j.child, &j);
    if (!inserted) {
      std::ostringstream msg;
      msg << source << ": link '" << j.child << "' has two parent joints, '" << it->second->name
          << "' (line " << it->second->line << ") and '" << j.name << "' (line " << j.line
          << "); a URDF must be a tree (kinematic loops are not supported)";
      throw ModelError(msg.str());
    }
  }
  return joints;
}

Placement toPlacement(const urdf::Pose& pose) {
  Placement p;
  p.translation = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  Eigen::Quaterniond q(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  p.rotation = q.normalized().toRotationMatrix();
  return p;
}

/// Merges exact duplicates (to 1e-12 m, the precision mesh files carry is far coarser) keeping
/// the first occurrence's order, so the point set is deterministic.
std::vector<Eigen::Vector3d> mergeDuplicates(const std::vector<Eigen::Vector3d>& points) {
  constexpr double kQuantum = 1e-12;  // m
  struct KeyHash {
    size_t operator()(const std::array<long long, 3>& k) const {
      return std::hash<long long>()(k[0]) ^ (std::hash<long long>()(k[1]) * 31) ^
             (std::hash<long long>()(k[2]) * 131);
    }
  };
  std::unordered_map<std::array<long long, 3>, int, KeyHash> seen;
  std::vector<Eigen::Vector3d> out;
  out.reserve(points.size());
  for (const auto& p : points) {
    const std::array<long long, 3> key{std::llround(p.x() / kQuantum),
                                       std::llround(p.y() / kQuantum),
                                       std::llround(p.z() / kQuantum)};
    if (seen.emplace(key, static_cast<int>(out.size())).second) out.push_back(p);
  }
  return out;
}

BodyGeometry collisionPoints(const urdf::Link& link, int link_index, const std::string& source,
                             const std::string& base_directory, const LoadOptions& options) {
  BodyGeometry body;
  body.link = link.name;
  body.link_index = link_index;
  std::vector<Eigen::Vector3d> points;
  std::vector<urdf::CollisionSharedPtr> collisions = link.collision_array;
  if (collisions.empty() && link.collision) collisions.push_back(link.collision);
  for (size_t c = 0; c < collisions.size(); ++c) {
    const urdf::Collision& col = *collisions[c];
    const std::string where = source + ": link '" + link.name + "' collision #" + std::to_string(c);
    if (!col.geometry) throw ModelError(where + " has no geometry");
    const Placement origin = toPlacement(col.origin);
    std::vector<Eigen::Vector3d> local;
    switch (col.geometry->type) {
      case urdf::Geometry::MESH: {
        const auto& mesh = static_cast<const urdf::Mesh&>(*col.geometry);
        std::string path;
        try {
          path = options.package_paths.resolve(mesh.filename, base_directory);
        } catch (const ModelError& e) {
          throw ModelError(where + ": " + e.what());
        }
        try {
          local = loadMeshVertices(path);
        } catch (const ModelError& e) {
          throw ModelError(where + " (mesh '" + mesh.filename + "'): " + e.what());
        }
        const Eigen::Vector3d scale(mesh.scale.x, mesh.scale.y, mesh.scale.z);
        if (!scale.allFinite() || scale.cwiseAbs().minCoeff() == 0.0)
          throw ModelError(where + ": mesh scale has a zero or non-finite component");
        for (auto& p : local)
          p = p.cwiseProduct(scale);
        break;
      }
      case urdf::Geometry::BOX: {
        const auto& box = static_cast<const urdf::Box&>(*col.geometry);
        local = boxPoints(Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z), where);
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cyl = static_cast<const urdf::Cylinder&>(*col.geometry);
        local = cylinderPoints(cyl.radius, cyl.length, options.cylinder_segments, where);
        break;
      }
      case urdf::Geometry::SPHERE: {
        const auto& sphere = static_cast<const urdf::Sphere&>(*col.geometry);
        local = spherePoints(sphere.radius, options.sphere_subdivisions, where);
        break;
      }
      default:
        throw ModelError(where +
                         ": unsupported geometry type; expected mesh, box, cylinder or sphere");
    }
    for (const auto& p : local)
      points.push_back(origin.rotation * p + origin.translation);
  }
  body.points = mergeDuplicates(points);
  if (!body.points.empty()) {
    body.aabb_min = body.aabb_max = body.points.front();
    for (const auto& p : body.points) {
      body.aabb_min = body.aabb_min.cwiseMin(p);
      body.aabb_max = body.aabb_max.cwiseMax(p);
    }
  }
  return body;
}

}  // namespace

RobotDescription loadUrdfString(const std::string& xml, const std::string& source,
                                const std::string& base_directory, const LoadOptions& options) {
  const std::vector<XmlJoint> xml_joints = readXmlJoints(xml, source);

  urdf::ModelInterfaceSharedPtr urdf_model;
  {
    std::lock_guard<std::mutex> lock(g_console_mutex);
    CapturedLog captured;
    console_bridge::useOutputHandler(&captured);
    urdf_model = urdf::parseURDF(xml);
    console_bridge::restorePreviousOutputHandler();
    if (!urdf_model) {
      std::string detail;
      for (const auto& m : captured.messages)
        detail += (detail.empty() ? "" : "; ") + m;
      throw ModelError(source + ": not a valid URDF" + (detail.empty() ? "" : ": " + detail));
    }
  }

  RobotDescription out;
  out.urdf_path = source;
  Model& model = out.model;
  model.name = urdf_model->getName();

  // Joints by parent link, in document order.
  std::map<std::string, std::vector<const XmlJoint*>> children;
  for (const auto& j : xml_joints)
    children[j.parent].push_back(&j);

  const urdf::LinkConstSharedPtr root = urdf_model->getRoot();
  if (!root) throw ModelError(source + ": no root link");

  // Root joint: fixed base, or a free-flyer with Pinocchio's name.
  {
    Link link;
    link.name = root->name;
    link.parent_joint = 0;
    model.links.push_back(link);
    Joint j;
    j.name = options.floating_base ? "root_joint" : "root";
    j.type = options.floating_base ? JointType::Floating : JointType::Fixed;
    j.child_link = 0;
    model.joints.push_back(j);
  }

  // Depth-first over the tree, children in document order (explicit stack keeps the order).
  std::vector<std::pair<const XmlJoint*, int>> stack;  // (joint, parent link index)
  auto pushChildren = [&](const std::string& link_name, int link_index) {
    auto it = children.find(link_name);
    if (it == children.end()) return;
    for (auto r = it->second.rbegin(); r != it->second.rend(); ++r)
      stack.emplace_back(*r, link_index);
  };
  pushChildren(root->name, 0);
  std::map<std::string, std::string> mimic_leader_name;  // mimic joint -> leader joint name
  while (!stack.empty()) {
    const auto [xj, parent_index] = stack.back();
    stack.pop_back();
    const urdf::JointConstSharedPtr uj = urdf_model->getJoint(xj->name);
    if (!uj)
      throw ModelError(source + ": joint '" + xj->name + "' (line " + std::to_string(xj->line) +
                       ") was not parsed");
    const std::string where = source + ": joint '" + uj->name + "'";

    Joint j;
    j.name = uj->name;
    j.parent_link = parent_index;
    j.child_link = model.nlinks();
    j.placement = toPlacement(uj->parent_to_joint_origin_transform);
    switch (uj->type) {
      case urdf::Joint::REVOLUTE:
        j.type = JointType::Revolute;
        break;
      case urdf::Joint::CONTINUOUS:
        j.type = JointType::Continuous;
        break;
      case urdf::Joint::PRISMATIC:
        j.type = JointType::Prismatic;
        break;
      case urdf::Joint::FIXED:
        j.type = JointType::Fixed;
        break;
      case urdf::Joint::FLOATING:
        j.type = JointType::Floating;
        break;
      default:
        throw ModelError(where + " has type '" + xj->type +
                         "'; expected revolute, continuous, prismatic, fixed or floating");
    }
    if (j.type == JointType::Revolute || j.type == JointType::Continuous ||
        j.type == JointType::Prismatic) {
      const Eigen::Vector3d axis(uj->axis.x, uj->axis.y, uj->axis.z);
      if (!axis.allFinite() || axis.norm() < 1e-12)
        throw ModelError(where + " has axis (" + std::to_string(axis.x()) + " " +
                         std::to_string(axis.y()) + " " + std::to_string(axis.z()) +
                         "); expected a non-zero axis");
      j.axis = axis.normalized();
      if (uj->limits) {
        j.velocity_limit = uj->limits->velocity > 0 ? uj->limits->velocity : j.velocity_limit;
        j.effort_limit = uj->limits->effort > 0 ? uj->limits->effort : j.effort_limit;
        if (j.type != JointType::Continuous) {
          j.lower = uj->limits->lower;
          j.upper = uj->limits->upper;
          if (!(j.lower <= j.upper))
            throw ModelError(where + " has limits lower=" + std::to_string(j.lower) +
                             " > upper=" + std::to_string(j.upper) + "; expected lower <= upper");
        }
      } else if (j.type != JointType::Continuous) {
        throw ModelError(where + " (" + xj->type +
                         ") has no <limit>; expected lower and upper limits");
      }
      if (uj->mimic) mimic_leader_name[j.name] = uj->mimic->joint_name;
      if (uj->mimic) j.mimic = Mimic{-1, uj->mimic->multiplier, uj->mimic->offset};
    } else {
      if (xj->has_mimic)
        out.warnings.push_back(where + " is " + xj->type + " but has a <mimic>: ignored");
      if (xj->zero_axis && j.type == JointType::Fixed)
        out.warnings.push_back(where + " is fixed with a zero <axis>: ignored");
    }
    model.joints.push_back(j);

    const urdf::LinkConstSharedPtr child = urdf_model->getLink(xj->child);
    if (!child)
      throw ModelError(where + " names child link '" + xj->child + "', which does not exist");
    Link link;
    link.name = child->name;
    link.parent_joint = model.nlinks();
    model.links.push_back(link);
    pushChildren(child->name, model.nlinks() - 1);
  }

  // Every link of the file must hang from the root.
  std::vector<urdf::LinkSharedPtr> all_links;
  urdf_model->getLinks(all_links);
  if (all_links.size() != model.links.size()) {
    std::set<std::string> reached;
    for (const auto& l : model.links)
      reached.insert(l.name);
    for (const auto& l : all_links)
      if (!reached.count(l->name))
        throw ModelError(source + ": link '" + l->name + "' is not connected to the root '" +
                         root->name + "'");
  }

  // Mimic leaders, resolved through chains of mimics (a mimic of a mimic composes).
  for (auto& j : model.joints) {
    if (!j.mimic) continue;
    std::string leader_name = mimic_leader_name.at(j.name);
    double multiplier = j.mimic->multiplier, offset = j.mimic->offset;
    for (int hops = 0;; ++hops) {
      const int leader = model.jointIndex(leader_name);
      if (leader < 0)
        throw ModelError(source + ": mimic joint '" + j.name + "' follows '" + leader_name +
                         "', which does not exist");
      if (hops > model.njoints())
        throw ModelError(source + ": mimic joint '" + j.name + "' is part of a mimic cycle");
      const Joint& l = model.joints[leader];
      if (l.mimic) {
        // q_j = m (m_l q_ll + o_l) + o
        offset += multiplier * l.mimic->offset;
        multiplier *= l.mimic->multiplier;
        leader_name = mimic_leader_name.at(l.name);
        continue;
      }
      if (l.type != JointType::Revolute && l.type != JointType::Continuous &&
          l.type != JointType::Prismatic)
        throw ModelError(source + ": mimic joint '" + j.name + "' follows '" + leader_name +
                         "', which is " + jointTypeName(l.type) +
                         "; expected a revolute, continuous or prismatic joint");
      j.mimic = Mimic{leader, multiplier, offset};
      break;
    }
  }

  // Inertials.
  for (int i = 0; i < model.nlinks(); ++i) {
    const urdf::LinkConstSharedPtr ul = urdf_model->getLink(model.links[i].name);
    if (!ul->inertial) continue;
    Link& l = model.links[i];
    l.mass = ul->inertial->mass;
    if (!(l.mass >= 0.0) || !std::isfinite(l.mass))
      throw ModelError(source + ": link '" + l.name + "' has mass " + std::to_string(l.mass) +
                       "; expected >= 0");
    const Placement frame = toPlacement(ul->inertial->origin);
    l.com = frame.translation;
    Eigen::Matrix3d I;
    I << ul->inertial->ixx, ul->inertial->ixy, ul->inertial->ixz, ul->inertial->ixy,
        ul->inertial->iyy, ul->inertial->iyz, ul->inertial->ixz, ul->inertial->iyz,
        ul->inertial->izz;
    l.inertia = frame.rotation * I * frame.rotation.transpose();
  }

  try {
    model.finalize();
  } catch (const ModelError& e) {
    throw ModelError(source + ": " + e.what());
  }

  if (options.load_geometry) {
    for (int i = 0; i < model.nlinks(); ++i) {
      const urdf::LinkConstSharedPtr ul = urdf_model->getLink(model.links[i].name);
      if (ul->collision_array.empty() && !ul->collision) continue;
      BodyGeometry body = collisionPoints(*ul, i, source, base_directory, options);
      if (!body.points.empty()) out.bodies.push_back(std::move(body));
    }
  }
  return out;
}

RobotDescription loadUrdf(const std::string& path, const LoadOptions& options) {
  std::ifstream in(path);
  if (!in) {
    const bool exists = fs::exists(path);
    throw ModelError("URDF '" + path + "': " + (exists ? "cannot be read" : "no such file"));
  }
  std::stringstream text;
  text << in.rdbuf();
  const fs::path p = fs::absolute(path);
  return loadUrdfString(text.str(), path, p.parent_path().string(), options);
}

}  // namespace clearance::model
