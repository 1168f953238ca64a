#include "clearance/model/model.hpp"

#include <cmath>
#include <string>

#include "clearance/model/data.hpp"
#include "clearance/model/error.hpp"

namespace clearance::model {

const char* jointTypeName(JointType type) {
  switch (type) {
    case JointType::Fixed:
      return "fixed";
    case JointType::Revolute:
      return "revolute";
    case JointType::Continuous:
      return "continuous";
    case JointType::Prismatic:
      return "prismatic";
    case JointType::Floating:
      return "floating";
  }
  return "unknown";
}

int Joint::nq() const {
  if (mimic) return 0;
  switch (type) {
    case JointType::Fixed:
      return 0;
    case JointType::Floating:
      return 7;
    default:
      return 1;
  }
}

int Joint::nv() const {
  if (mimic) return 0;
  switch (type) {
    case JointType::Fixed:
      return 0;
    case JointType::Floating:
      return 6;
    default:
      return 1;
  }
}

int Model::linkIndex(const std::string& link_name) const {
  for (int i = 0; i < nlinks(); ++i)
    if (links[i].name == link_name) return i;
  return -1;
}

int Model::jointIndex(const std::string& joint_name) const {
  for (int i = 0; i < njoints(); ++i)
    if (joints[i].name == joint_name) return i;
  return -1;
}

Eigen::VectorXd Model::neutralConfiguration() const {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(nq);
  for (const Joint& j : joints) {
    if (j.q_index < 0) continue;
    if (j.type == JointType::Floating) {
      q[j.q_index + 6] = 1.0;  // identity quaternion (x y z w)
    } else if (0.0 < j.lower || 0.0 > j.upper) {
      q[j.q_index] = 0.5 * (j.lower + j.upper);
    }
  }
  return q;
}

void Model::finalize() {
  if (links.empty()) throw ModelError("model '" + name + "' has no link");
  if (joints.size() != links.size())
    throw ModelError("model '" + name + "': expected one parent joint per link");
  nq = 0;
  nv = 0;
  total_mass = 0.0;
  for (int i = 0; i < nlinks(); ++i) {
    Joint& j = joints[i];
    if (j.child_link != i || links[i].parent_joint != i)
      throw ModelError("model '" + name + "': joint '" + j.name + "' is not the parent of link " +
                       std::to_string(i) + " (links must be depth-first)");
    if (i == 0 ? j.parent_link != -1 : (j.parent_link < 0 || j.parent_link >= i))
      throw ModelError("model '" + name + "': joint '" + j.name +
                       "' has a parent link that does not precede its child");
    if (j.mimic) {
      const int leader = j.mimic->leader;
      if (leader < 0 || leader >= njoints() || joints[leader].mimic ||
          joints[leader].type == JointType::Fixed || joints[leader].type == JointType::Floating)
        throw ModelError("model '" + name + "': mimic joint '" + j.name +
                         "' must follow a revolute, continuous or prismatic joint");
    }
    j.unit_axis = -1;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(std::abs(j.axis[k]) - 1.0) < 1e-15 && j.axis.norm() < 1.0 + 1e-15) {
        j.unit_axis = k;
        j.unit_axis_sign = j.axis[k] > 0 ? 1.0 : -1.0;
      }
    }
    j.placement_without_rotation = j.placement.rotation.isIdentity(0.0);
    j.q_index = j.nq() > 0 ? nq : -1;
    j.v_index = j.nv() > 0 ? nv : -1;
    nq += j.nq();
    nv += j.nv();
    total_mass += links[i].mass;
  }
  floating_base = joints[0].type == JointType::Floating;

  supports.assign(links.size(), {});
  for (int i = 0; i < nlinks(); ++i) {
    if (i > 0) supports[i] = supports[joints[i].parent_link];
    if (joints[i].isMoving()) supports[i].push_back(i);
  }
  support_table.clear();
  support_offset.assign(links.size() + 1, 0);
  for (int i = 0; i < nlinks(); ++i) {
    support_offset[i] = static_cast<int>(support_table.size());
    for (const int ji : supports[i]) {
      const Joint& j = joints[ji];
      SupportEntry e;
      e.joint = ji;
      e.type = j.type;
      e.column = j.mimic ? joints[j.mimic->leader].v_index : j.v_index;
      e.factor = j.mimic ? j.mimic->multiplier : 1.0;
      support_table.push_back(e);
    }
  }
  support_offset[links.size()] = static_cast<int>(support_table.size());
}

std::vector<std::string> Model::velocityNames() const {
  std::vector<std::string> names(static_cast<std::size_t>(nv));
  static const char* const kAxes[] = {" x", " y", " z", " rx", " ry", " rz"};
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const Joint& j = joints[i];
    if (j.v_index < 0) continue;
    // The floating base is the root joint of a floating-base model; a floating joint elsewhere
    // keeps its own name.
    const std::string prefix = floating_base && i == 0 ? "base" : j.name;
    for (int k = 0; k < j.nv(); ++k)
      names[static_cast<std::size_t>(j.v_index + k)] =
          j.type == JointType::Floating ? prefix + kAxes[k] : j.name;
  }
  return names;
}

Data::Data(const Model& model)
    : link_rotation(model.links.size(), Eigen::Matrix3d::Identity()),
      link_position(model.links.size(), Eigen::Vector3d::Zero()),
      joint_axis_world(model.joints.size(), Eigen::Vector3d::Zero()),
      joint_position(model.joints.size(), 0.0),
      point_jacobian_scratch(3, model.nv) {
  point_jacobian_scratch.setZero();
}

}  // namespace clearance::model
