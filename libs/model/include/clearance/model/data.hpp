#pragma once
// The preallocated workspace of the kinematics algorithms (Pinocchio's Data). One per thread;
// built once from a Model, after which no algorithm allocates.

#include <Eigen/Core>
#include <vector>

#include "clearance/model/model.hpp"

namespace clearance::model {

struct Data {
  explicit Data(const Model& model);

  /// World pose of every link frame (after forwardKinematics).
  std::vector<Eigen::Matrix3d> link_rotation;
  std::vector<Eigen::Vector3d> link_position;
  /// Every moving joint's axis in world coordinates (revolute, continuous, prismatic).
  std::vector<Eigen::Vector3d> joint_axis_world;
  /// Every joint's scalar position (mimic joints resolved); unused for fixed and floating joints.
  std::vector<double> joint_position;
  /// Scratch for the 6 x nv Jacobians computed inside other algorithms (CoM, ...).
  Eigen::Matrix<double, 3, Eigen::Dynamic> point_jacobian_scratch;
};

}  // namespace clearance::model
