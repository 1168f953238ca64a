#include "clearance/control/task.hpp"

namespace clearance::control {

Task::Task(std::string name, int rows, int nv, double gain)
    : name_(std::move(name)),
      gain_(gain),
      error_(Eigen::VectorXd::Zero(rows)),
      jacobian_(Eigen::MatrixXd::Zero(rows, nv)),
      reference_(Eigen::VectorXd::Zero(rows)) {}

}  // namespace clearance::control
