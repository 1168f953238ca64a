#include "clearance/control/task.hpp"

#include <limits>

namespace clearance::control {

Task::Task(std::string name, int rows, int nv, double gain)
    : name_(std::move(name)),
      gain_(gain),
      error_(Eigen::VectorXd::Zero(rows)),
      jacobian_(Eigen::MatrixXd::Zero(rows, nv)),
      reference_(Eigen::VectorXd::Zero(rows)) {}

void Task::makeInequalities() {
  const auto m = error_.size();
  inequality_.assign(static_cast<std::size_t>(m), 1);
  lower_ = Eigen::VectorXd::Constant(m, -std::numeric_limits<double>::infinity());
  upper_ = Eigen::VectorXd::Constant(m, std::numeric_limits<double>::infinity());
}

}  // namespace clearance::control
