#include "clearance/sequencer/simulated_robot.hpp"

#include <algorithm>

#include "clearance/model/kinematics.hpp"

namespace clearance::sequencer {

SimulatedRobot::SimulatedRobot(const model::Model& model, Eigen::VectorXd q0,
                               double max_acceleration)
    : model_(model),
      q_(std::move(q0)),
      v_(Eigen::VectorXd::Zero(model.nv)),
      max_acceleration_(max_acceleration) {}

void SimulatedRobot::integrate(double dt) noexcept {
  model::integrate(model_, q_, v_, dt, q_);
  for (const model::Joint& j : model_.joints) {
    if (j.q_index < 0 || j.type == model::JointType::Floating) continue;
    q_[j.q_index] = std::min(std::max(q_[j.q_index], j.lower), j.upper);
  }
}

void SimulatedRobot::step(const Eigen::VectorXd& command, double dt) noexcept {
  v_ = command;
  integrate(dt);
}

void SimulatedRobot::coast(double dt) noexcept {
  const double dv = max_acceleration_ * dt;
  for (Eigen::Index i = 0; i < v_.size(); ++i)
    v_[i] = v_[i] > dv ? v_[i] - dv : (v_[i] < -dv ? v_[i] + dv : 0.0);
  integrate(dt);
}

}  // namespace clearance::sequencer
