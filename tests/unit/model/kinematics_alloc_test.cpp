// The kinematics calls of a control cycle allocate nothing once Data is built.

#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "clearance/model/kinematics.hpp"
#include "clearance/model/urdf_loader.hpp"
#include "robots.hpp"

namespace clearance {
namespace {

TEST(KinematicsAllocations, NoneAfterTheWorkspaceIsBuilt) {
  const auto robot = testing::defaultHumanoid();
  model::LoadOptions options;
  options.floating_base = true;
  options.load_geometry = false;
  const auto desc = model::loadUrdf(robot.urdf, options);
  const auto& m = desc.model;
  model::Data data(m);
  const Eigen::VectorXd q0 = model::randomConfiguration(m, 7);
  Eigen::VectorXd q = q0, v = Eigen::VectorXd::Constant(m.nv, 0.1), g = Eigen::VectorXd::Zero(m.nv);
  Eigen::MatrixXd J6(6, m.nv), J3(3, m.nv);
  Eigen::Vector3d com;
  const Eigen::Vector3d n(0, 0, 1);

  testing::AllocationScope scope;
  for (int k = 0; k < 10; ++k) {
    model::forwardKinematics(m, data, q);
    for (int l = 0; l < m.nlinks(); ++l)
      model::linkJacobian(m, data, l, J6);
    model::pointJacobian(m, data, m.nlinks() - 1, data.link_position.back(), J3);
    model::addProjectedPointJacobian(m, data, m.nlinks() - 1, data.link_position.back(), n, 1.0, g);
    com = model::centerOfMass(m, data);
    model::centerOfMassJacobian(m, data, J3);
    model::integrate(m, q, v, 0.005, q);
  }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_TRUE(com.allFinite());
  // The counter works: an allocation is seen.
  testing::AllocationScope check;
  Eigen::VectorXd fresh(m.nv);
  fresh.setZero();
  EXPECT_GE(check.allocations(), 1u);
}

}  // namespace
}  // namespace clearance
