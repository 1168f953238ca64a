#pragma once
// DESIGN.md's default robot: integrates the joint velocity command and stops at the joint
// limits. robot-state runs it at the control rate; `clearance sim` runs it in its loop. Without a
// fresh command it brings its velocity to rest at q̈_max, so that a dead controller never leaves
// the robot moving, nor stops it with a jump.

#include <Eigen/Core>

#include "clearance/model/model.hpp"

namespace clearance::sequencer {

class SimulatedRobot {
 public:
  SimulatedRobot(const model::Model& model, Eigen::VectorXd q0, double max_acceleration);

  /// One period: integrates `command` (size nv) for dt. Allocates nothing.
  void step(const Eigen::VectorXd& command, double dt) noexcept;
  /// One period without a fresh command: the velocity moves toward zero by at most q̈_max·dt per
  /// joint, and the robot integrates it.
  void coast(double dt) noexcept;

  const Eigen::VectorXd& q() const { return q_; }
  /// The velocity integrated in the last period.
  const Eigen::VectorXd& v() const { return v_; }
  bool atRest() const { return v_.isZero(0.0); }

 private:
  void integrate(double dt) noexcept;

  const model::Model& model_;
  Eigen::VectorXd q_, v_;
  double max_acceleration_;
};

}  // namespace clearance::sequencer
