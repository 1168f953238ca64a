#pragma once
// Orocos KDL as a test-only oracle for forward kinematics and Jacobians, with joints matched to
// ours by name (mimic joints, which KDL treats as independent, get their followed value).

#include <urdf_parser/urdf_parser.h>
#include <Eigen/Core>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl/treejnttojacsolver.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

#include "clearance/model/kinematics.hpp"
#include "clearance/model/model.hpp"

namespace clearance::testing {

class KdlOracle {
 public:
  KdlOracle(const std::string& urdf_xml, const model::Model& ours) : ours_(ours) {
    const urdf::ModelInterfaceSharedPtr m = urdf::parseURDF(urdf_xml);
    if (!m || !kdl_parser::treeFromUrdfModel(*m, tree_))
      throw std::runtime_error("KDL could not load the URDF");
    for (const auto& [name, element] : tree_.getSegments()) {
      const KDL::Segment& seg = GetTreeElementSegment(element);
      if (seg.getJoint().getType() != KDL::Joint::None)
        qnr_[seg.getJoint().getName()] = static_cast<int>(GetTreeElementQNr(element));
    }
    fk_ = std::make_unique<KDL::TreeFkSolverPos_recursive>(tree_);
    jac_ = std::make_unique<KDL::TreeJntToJacSolver>(tree_);
  }

  int nj() const { return static_cast<int>(tree_.getNrOfJoints()); }
  bool hasSegment(const std::string& link) const { return tree_.getSegments().count(link) > 0; }

  /// KDL's joint array for our configuration q (the free-flyer part, if any, is ignored).
  KDL::JntArray toKdl(const model::Data& data) const {
    KDL::JntArray qk(tree_.getNrOfJoints());
    for (int i = 0; i < ours_.njoints(); ++i) {
      const model::Joint& j = ours_.joints[i];
      if (j.type == model::JointType::Fixed || j.type == model::JointType::Floating) continue;
      qk(qnr_.at(j.name)) = data.joint_position[i];
    }
    return qk;
  }

  /// Pose of `link` relative to the URDF root, (rotation, position).
  void pose(const KDL::JntArray& qk, const std::string& link, Eigen::Matrix3d& R,
            Eigen::Vector3d& p) const {
    KDL::Frame f;
    if (fk_->JntToCart(qk, f, link) < 0) throw std::runtime_error("KDL FK failed for " + link);
    for (int r = 0; r < 3; ++r) {
      p[r] = f.p(r);
      for (int c = 0; c < 3; ++c)
        R(r, c) = f.M(r, c);
    }
  }

  /// KDL's Jacobian of `link` (root frame, at the link origin) mapped onto our v columns.
  Eigen::MatrixXd jacobian(const KDL::JntArray& qk, const std::string& link) const {
    KDL::Jacobian jk(tree_.getNrOfJoints());
    if (jac_->JntToJac(qk, jk, link) < 0)
      throw std::runtime_error("KDL Jacobian failed for " + link);
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(6, ours_.nv);
    for (const auto& [name, qnr] : qnr_) {
      const int ji = ours_.jointIndex(name);
      const model::Joint& j = ours_.joints[ji];
      const int col = j.mimic ? ours_.joints[j.mimic->leader].v_index : j.v_index;
      const double factor = j.mimic ? j.mimic->multiplier : 1.0;
      J.col(col) += factor * jk.data.col(qnr);
    }
    return J;
  }

 private:
  const model::Model& ours_;
  KDL::Tree tree_;
  std::map<std::string, int> qnr_;
  std::unique_ptr<KDL::TreeFkSolverPos_recursive> fk_;
  std::unique_ptr<KDL::TreeJntToJacSolver> jac_;
};

}  // namespace clearance::testing
