// The default humanoid (config/robots/humanoid/humanoid.urdf), read with urdfdom directly so a
// fault in the file is told apart from a fault in our loader: it parses, its joints have usable
// limits, its inertias are physical, its collision geometry is primitives only, and its zero
// posture is free of collisions between links that are not joined by a joint.

#include <gtest/gtest.h>

#include <urdf_parser/urdf_parser.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "shared_data.hpp"

namespace {

std::string humanoidPath() {
  return clearance::testing::sourceDir() + "/config/robots/humanoid/humanoid.urdf";
}

class HumanoidUrdf : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { model_ = urdf::parseURDFFile(humanoidPath()); }
  static void TearDownTestSuite() { model_.reset(); }
  void SetUp() override { ASSERT_TRUE(model_) << "urdfdom cannot parse " << humanoidPath(); }

  static std::vector<urdf::JointConstSharedPtr> movingJoints() {
    std::vector<urdf::JointConstSharedPtr> out;
    for (const auto& [name, joint] : model_->joints_) {
      if (joint->type != urdf::Joint::FIXED) out.push_back(joint);
    }
    return out;
  }

  static urdf::ModelInterfaceSharedPtr model_;
};
urdf::ModelInterfaceSharedPtr HumanoidUrdf::model_;

Eigen::Isometry3d toEigen(const urdf::Pose& pose) {
  double qx = 0, qy = 0, qz = 0, qw = 1;
  pose.rotation.getQuaternion(qx, qy, qz, qw);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return t;
}

TEST_F(HumanoidUrdf, TreeRootedAtThePelvisWithoutFloatingJoint) {
  EXPECT_EQ(model_->getRoot()->name, "base_link");
  for (const auto& [name, joint] : model_->joints_) {
    // The loader adds the free-flyer; one in the file would make two.
    EXPECT_NE(joint->type, urdf::Joint::FLOATING) << name;
    EXPECT_NE(joint->type, urdf::Joint::PLANAR) << name;
  }
}

TEST_F(HumanoidUrdf, HasAboutThirtyActuatedJoints) {
  const auto joints = movingJoints();
  EXPECT_GE(joints.size(), 28u);
  const auto actuated = std::count_if(joints.begin(), joints.end(),
                                      [](const auto& j) { return j->mimic == nullptr; });
  EXPECT_GE(actuated, 28);
  EXPECT_LE(actuated, 34);
}

TEST_F(HumanoidUrdf, EveryMovingJointHasFiniteLimitsAroundZero) {
  for (const auto& joint : movingJoints()) {
    SCOPED_TRACE(joint->name);
    EXPECT_EQ(joint->type, urdf::Joint::REVOLUTE);
    ASSERT_TRUE(joint->limits) << "no <limit>";
    const auto& l = *joint->limits;
    EXPECT_TRUE(std::isfinite(l.lower) && std::isfinite(l.upper));
    EXPECT_LT(l.lower, l.upper);
    // The zero posture (standing) must be reachable.
    EXPECT_LE(l.lower, 0.0);
    EXPECT_GE(l.upper, 0.0);
    EXPECT_GT(l.velocity, 0.0);
    EXPECT_GT(l.effort, 0.0);
    EXPECT_NEAR(Eigen::Vector3d(joint->axis.x, joint->axis.y, joint->axis.z).norm(), 1.0, 1e-12);
  }
}

TEST_F(HumanoidUrdf, MimicJointsFollowAnActuatedJointWithinTheirOwnLimits) {
  for (const auto& joint : movingJoints()) {
    if (!joint->mimic) continue;
    SCOPED_TRACE(joint->name);
    const auto leader = model_->getJoint(joint->mimic->joint_name);
    ASSERT_TRUE(leader) << "leader " << joint->mimic->joint_name << " not found";
    EXPECT_FALSE(leader->mimic) << "chained mimic";
    // The follower's own limits must contain the image of the leader's range.
    const double a = joint->mimic->multiplier * leader->limits->lower + joint->mimic->offset;
    const double b = joint->mimic->multiplier * leader->limits->upper + joint->mimic->offset;
    EXPECT_LE(joint->limits->lower, std::min(a, b) + 1e-12);
    EXPECT_GE(joint->limits->upper, std::max(a, b) - 1e-12);
  }
}

TEST_F(HumanoidUrdf, InertiasArePhysical) {
  double total = 0.0;
  for (const auto& [name, link] : model_->links_) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(link->inertial) << "no <inertial>";
    const auto& in = *link->inertial;
    EXPECT_GT(in.mass, 0.0);
    total += in.mass;
    Eigen::Matrix3d inertia;
    inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const Eigen::Vector3d principal =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(inertia).eigenvalues();  // ascending
    EXPECT_GT(principal(0), 0.0) << "inertia not positive definite:\n" << inertia;
    // A real body: each principal moment at most the sum of the other two.
    EXPECT_LE(principal(2), principal(0) + principal(1) + 1e-12);
  }
  EXPECT_GE(total, 40.0);
  EXPECT_LE(total, 80.0);
}

TEST_F(HumanoidUrdf, CollisionGeometryIsPrimitivesOnlyAndMirroredByVisuals) {
  size_t bodies = 0;
  for (const auto& [name, link] : model_->links_) {
    SCOPED_TRACE(name);
    for (const auto& collision : link->collision_array) {
      ASSERT_TRUE(collision->geometry);
      const auto type = collision->geometry->type;
      EXPECT_TRUE(type == urdf::Geometry::BOX || type == urdf::Geometry::CYLINDER ||
                  type == urdf::Geometry::SPHERE)
          << "geometry type " << type << " (a mesh would need files outside the repository)";
    }
    EXPECT_EQ(link->visual_array.size(), link->collision_array.size());
    if (!link->collision_array.empty()) ++bodies;
  }
  EXPECT_GE(bodies, 30u);
}

// World-frame axis-aligned box of a link's collision primitives at q = 0.
struct Aabb {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  void add(const Eigen::Isometry3d& pose, const Eigen::Vector3d& half) {
    const Eigen::Vector3d extent = pose.linear().cwiseAbs() * half;
    lo = lo.cwiseMin(pose.translation() - extent);
    hi = hi.cwiseMax(pose.translation() + extent);
  }
  // Signed separation: positive when the boxes are apart along some axis.
  double gap(const Aabb& o) const { return (lo - o.hi).cwiseMax(o.lo - hi).maxCoeff(); }
};

Eigen::Vector3d halfExtent(const urdf::Geometry& g) {
  switch (g.type) {
    case urdf::Geometry::BOX: {
      const auto& s = static_cast<const urdf::Box&>(g).dim;
      return 0.5 * Eigen::Vector3d(s.x, s.y, s.z);
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(g);
      return Eigen::Vector3d(c.radius, c.radius, 0.5 * c.length);
    }
    case urdf::Geometry::SPHERE:
      return Eigen::Vector3d::Constant(static_cast<const urdf::Sphere&>(g).radius);
    default:
      return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  }
}

// At q = 0 every joint transform is its <origin>, so link poses are products of origins. The
// boxes over-approximate the primitives, so separated boxes prove separated bodies.
TEST_F(HumanoidUrdf, ZeroPostureStandsWithoutTouchingNonAdjacentLinks) {
  std::map<std::string, Eigen::Isometry3d> world;
  std::vector<urdf::LinkConstSharedPtr> stack{model_->getRoot()};
  world[model_->getRoot()->name] = Eigen::Isometry3d::Identity();
  while (!stack.empty()) {
    const auto link = stack.back();
    stack.pop_back();
    for (const auto& joint : link->child_joints) {
      world[joint->child_link_name] =
          world.at(link->name) * toEigen(joint->parent_to_joint_origin_transform);
      stack.push_back(model_->getLink(joint->child_link_name));
    }
  }
  ASSERT_EQ(world.size(), model_->links_.size());

  std::map<std::string, Aabb> boxes;
  for (const auto& [name, link] : model_->links_) {
    for (const auto& c : link->collision_array) {
      boxes[name].add(world.at(name) * toEigen(c->origin), halfExtent(*c->geometry));
    }
  }
  std::set<std::pair<std::string, std::string>> adjacent;
  for (const auto& [name, joint] : model_->joints_) {
    adjacent.insert({joint->parent_link_name, joint->child_link_name});
    adjacent.insert({joint->child_link_name, joint->parent_link_name});
  }
  for (auto a = boxes.begin(); a != boxes.end(); ++a) {
    for (auto b = std::next(a); b != boxes.end(); ++b) {
      if (adjacent.count({a->first, b->first})) continue;
      // A few millimetres of margin, so the controller does not start at its safety distance.
      EXPECT_GT(a->second.gap(b->second), 0.004) << a->first << " and " << b->first << " touch";
    }
  }

  // About 1.5 m from sole to crown, soles flat and level.
  double bottom = std::numeric_limits<double>::infinity();
  double top = -bottom;
  for (const auto& [name, box] : boxes) {
    bottom = std::min(bottom, box.lo.z());
    top = std::max(top, box.hi.z());
  }
  EXPECT_NEAR(top - bottom, 1.5, 0.1);
  EXPECT_NEAR(boxes.at("r_ankle_r_link").lo.z(), bottom, 1e-9);
  EXPECT_NEAR(boxes.at("l_ankle_r_link").lo.z(), bottom, 1e-9);
}

}  // namespace
