#pragma once
// The immutable kinematic model of a robot (Pinocchio's Model/Data split: this is the Model; the
// per-cycle buffers live in Data, data.hpp).
//
// Conventions (DESIGN.md):
// - Links are ordered depth-first from the root, children in URDF document order. Link 0 is the
//   root. Every link has exactly one parent joint, with the same index: joints[i].child_link == i.
//   joints[0] is the root joint: Fixed for a fixed-base robot, Floating for a free-flyer.
// - A joint's frame is its child link's frame (URDF): the child's pose is
//   parent_pose * joint.placement * motion(q), and the axis is expressed in that frame.
// - q starts with the free-flyer's x y z qx qy qz qw when there is one; v with its linear then
//   angular velocity, both expressed in the base frame. nq and nv include the base.
// - Mimic joints have no slot in q or v: their value is multiplier * q[leader] + offset.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace clearance::model {

enum class JointType { Fixed, Revolute, Continuous, Prismatic, Floating };

/// The URDF spelling of a joint type ("revolute", "floating", ...).
const char* jointTypeName(JointType type);

/// A rigid placement: x_parent = rotation * x_child + translation.
struct Placement {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
};

struct Mimic {
  int leader = -1;  ///< index of the leading joint in Model::joints (never itself a mimic)
  double multiplier = 1.0;
  double offset = 0.0;
};

struct Joint {
  std::string name;
  JointType type = JointType::Fixed;
  int parent_link = -1;  ///< -1 for the root joint
  int child_link = -1;
  Placement placement;  ///< child frame at q = 0, in the parent link frame (URDF <origin>)
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  ///< unit, in the joint (child) frame
  int q_index = -1;  ///< first slot in q; -1 for fixed and mimic joints
  int v_index = -1;  ///< first slot in v; -1 for fixed and mimic joints
  std::optional<Mimic> mimic;
  /// Position limits (rad or m); -inf / +inf where unbounded (continuous, floating).
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  double velocity_limit = std::numeric_limits<double>::infinity();  ///< rad/s or m/s
  double effort_limit = std::numeric_limits<double>::infinity();    ///< N·m or N

  // Derived by Model::finalize, for a faster forward pass: the axis when it is ±x, ±y or ±z
  // (index 0-2, else -1) and its sign, and whether the placement has no rotation.
  int unit_axis = -1;
  double unit_axis_sign = 1.0;
  bool placement_without_rotation = false;

  /// Number of configuration / velocity slots of its own (0 for fixed and mimic joints).
  int nq() const;
  int nv() const;
  /// True for the joints that move (revolute, continuous, prismatic, floating), mimic or not.
  bool isMoving() const { return type != JointType::Fixed; }
};

struct Link {
  std::string name;
  int parent_joint = -1;                              ///< == this link's index
  double mass = 0.0;                                  ///< kg
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      ///< centre of mass, link frame (m)
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< about the CoM, link axes (kg·m²)
};

/// The kinematic tree. Built once (urdf_loader.hpp) and never changed, so it can be shared by
/// every thread; all per-configuration buffers are in Data.
class Model {
 public:
  std::string name;
  std::vector<Link> links;    ///< depth-first order, root first
  std::vector<Joint> joints;  ///< joints[i] is the parent joint of links[i]
  int nq = 0;
  int nv = 0;
  bool floating_base = false;
  double total_mass = 0.0;

  /// For each link, the moving joints from the root down to it (the link's own joint included),
  /// root first: the columns its Jacobian can have. Precomputed so that Jacobians walk no tree.
  std::vector<std::vector<int>> supports;

  /// The same as a flat table the Jacobians read without touching Joint: for link l, entries
  /// support_table[support_offset[l] .. support_offset[l + 1]), each the joint, its type, the v
  /// column that moves it (a mimic joint's leader's) and the factor on it (the multiplier).
  struct SupportEntry {
    int joint = -1;
    JointType type = JointType::Fixed;
    int column = -1;
    double factor = 1.0;
  };
  std::vector<SupportEntry> support_table;
  std::vector<int> support_offset;

  int nlinks() const { return static_cast<int>(links.size()); }
  int njoints() const { return static_cast<int>(joints.size()); }
  /// Index of a link or joint by name; -1 when there is none.
  int linkIndex(const std::string& link_name) const;
  int jointIndex(const std::string& joint_name) const;

  /// The configuration at which every joint is at zero (or at the middle of its limits when zero
  /// is outside them) and the base at the origin with identity orientation.
  Eigen::VectorXd neutralConfiguration() const;

  /// The name of each velocity slot (nv of them): the joint's name; the six of a floating joint
  /// its name (the floating base's: "base") followed by " x", " y", " z" (m/s) and " rx", " ry",
  /// " rz" (rad/s).
  std::vector<std::string> velocityNames() const;

  /// Fills the derived fields (supports, nq, nv, total mass) and checks the invariants above.
  /// Called by the loader; throws ModelError when an invariant does not hold.
  void finalize();
};

}  // namespace clearance::model
