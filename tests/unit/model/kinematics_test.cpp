// Forward kinematics and Jacobians against Orocos KDL (joints matched by name) and against
// finite differences taken through the integration, on every real model and the default
// humanoid, fixed and floating base.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <fstream>
#include <iostream>
#include <sstream>

#include "clearance/model/kinematics.hpp"
#include "clearance/model/urdf_loader.hpp"
#include "kdl_oracle.hpp"
#include "robots.hpp"

namespace clearance {
namespace {

using model::Data;
using model::Model;

constexpr int kConfigurations = 100;
constexpr double kKdlTolerance = 1e-9;
// Central differences with step 1e-6: truncation ~1e-12, rounding ~1e-10.
constexpr double kFdStep = 1e-6;
constexpr double kFdTolerance = 1e-7;

std::string readFile(const std::string& path) {
  return testing::readTextFile(path);
}

model::RobotDescription loadRobot(const testing::TestRobot& robot, bool floating) {
  model::LoadOptions options;
  if (!robot.package_name.empty()) options.package_paths.add(robot.package_name, robot.package_dir);
  options.floating_base = floating;
  options.load_geometry = false;
  return model::loadUrdf(robot.urdf, options);
}

/// World-aligned angular displacement taking R0 to R1 (log of R1 R0^T).
Eigen::Vector3d rotationDifference(const Eigen::Matrix3d& R1, const Eigen::Matrix3d& R0) {
  const Eigen::AngleAxisd aa(R1 * R0.transpose());
  return aa.angle() * aa.axis();
}

/// Calls visit(c, plus, minus) with the kinematics at q ⊕ (±kFdStep e_c) for every column c of v:
/// the central differences of anything computed from Data.
template <class Visit>
void forEachPerturbation(const Model& m, const Eigen::VectorXd& q, Visit&& visit) {
  Data plus(m), minus(m);
  Eigen::VectorXd qp(m.nq), qm(m.nq), dv(m.nv);
  for (int c = 0; c < m.nv; ++c) {
    dv.setZero();
    dv[c] = 1.0;
    model::integrate(m, q, dv, kFdStep, qp);
    model::integrate(m, q, dv, -kFdStep, qm);
    model::forwardKinematics(m, plus, qp);
    model::forwardKinematics(m, minus, qm);
    visit(c, plus, minus);
  }
}

/// The 6 x nv Jacobian of every link by central differences through integrate().
std::vector<Eigen::MatrixXd> finiteDifferenceJacobians(const Model& m, const Eigen::VectorXd& q) {
  std::vector<Eigen::MatrixXd> J(m.nlinks(), Eigen::MatrixXd::Zero(6, m.nv));
  forEachPerturbation(m, q, [&](int c, const Data& plus, const Data& minus) {
    for (int l = 0; l < m.nlinks(); ++l) {
      J[l].col(c).head<3>() = (plus.link_position[l] - minus.link_position[l]) / (2 * kFdStep);
      J[l].col(c).tail<3>() =
          rotationDifference(plus.link_rotation[l], minus.link_rotation[l]) / (2 * kFdStep);
    }
  });
  return J;
}

using KinematicsOnRobot = testing::RobotParamTest;

TEST_P(KinematicsOnRobot, FixedBaseMatchesKdl) {
  const model::RobotDescription desc = loadRobot(*robot_, false);
  const Model& m = desc.model;
  const testing::KdlOracle kdl(readFile(robot_->urdf), m);
  Data data(m);
  Eigen::MatrixXd J(6, m.nv);
  double worst_pose = 0, worst_jac = 0;
  int compared_links = 0;
  for (int k = 0; k < kConfigurations; ++k) {
    const Eigen::VectorXd q = model::randomConfiguration(m, 1000 + k);
    model::forwardKinematics(m, data, q);
    const KDL::JntArray qk = kdl.toKdl(data);
    for (int l = 0; l < m.nlinks(); ++l) {
      if (!kdl.hasSegment(m.links[l].name)) continue;
      ++compared_links;
      Eigen::Matrix3d R;
      Eigen::Vector3d p;
      kdl.pose(qk, m.links[l].name, R, p);
      worst_pose = std::max({worst_pose, (p - data.link_position[l]).cwiseAbs().maxCoeff(),
                             (R - data.link_rotation[l]).cwiseAbs().maxCoeff()});
      model::linkJacobian(m, data, l, J);
      worst_jac =
          std::max(worst_jac, (kdl.jacobian(qk, m.links[l].name) - J).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_GT(compared_links, 0);
  std::cout << "[ kdl ] " << GetParam() << " fixed: worst pose " << worst_pose
            << ", worst Jacobian " << worst_jac << "\n";
  EXPECT_LT(worst_pose, kKdlTolerance) << GetParam();
  EXPECT_LT(worst_jac, kKdlTolerance) << GetParam();
}

TEST_P(KinematicsOnRobot, FloatingBaseMatchesKdlComposedWithTheBase) {
  const model::RobotDescription desc = loadRobot(*robot_, true);
  const Model& m = desc.model;
  ASSERT_TRUE(m.floating_base);
  const testing::KdlOracle kdl(readFile(robot_->urdf), m);
  Data data(m);
  Eigen::MatrixXd J(6, m.nv);
  double worst_pose = 0, worst_jac = 0;
  for (int k = 0; k < kConfigurations; ++k) {
    const Eigen::VectorXd q = model::randomConfiguration(m, 2000 + k);
    model::forwardKinematics(m, data, q);
    const Eigen::Matrix3d Rb = Eigen::Quaterniond(q[6], q[3], q[4], q[5]).toRotationMatrix();
    const Eigen::Vector3d pb = q.head<3>();
    const KDL::JntArray qk = kdl.toKdl(data);
    for (int l = 0; l < m.nlinks(); ++l) {
      if (!kdl.hasSegment(m.links[l].name)) continue;
      Eigen::Matrix3d R;
      Eigen::Vector3d p;
      kdl.pose(qk, m.links[l].name, R, p);
      worst_pose =
          std::max({worst_pose, (pb + Rb * p - data.link_position[l]).cwiseAbs().maxCoeff(),
                    (Rb * R - data.link_rotation[l]).cwiseAbs().maxCoeff()});
      // Joint columns: KDL's (root frame) rotated into the world; the base's 6 columns are
      // checked against finite differences below.
      model::linkJacobian(m, data, l, J);
      const Eigen::MatrixXd Jk = kdl.jacobian(qk, m.links[l].name);
      Eigen::MatrixXd expected(6, m.nv - 6);
      expected.topRows<3>() = Rb * Jk.topRows<3>().rightCols(m.nv - 6);
      expected.bottomRows<3>() = Rb * Jk.bottomRows<3>().rightCols(m.nv - 6);
      worst_jac = std::max(worst_jac, (expected - J.rightCols(m.nv - 6)).cwiseAbs().maxCoeff());
    }
  }
  std::cout << "[ kdl ] " << GetParam() << " floating: worst pose " << worst_pose
            << ", worst Jacobian " << worst_jac << "\n";
  EXPECT_LT(worst_pose, kKdlTolerance) << GetParam();
  EXPECT_LT(worst_jac, kKdlTolerance) << GetParam();
}

TEST_P(KinematicsOnRobot, JacobiansMatchFiniteDifferencesThroughIntegration) {
  for (const bool floating : {false, true}) {
    const model::RobotDescription desc = loadRobot(*robot_, floating);
    const Model& m = desc.model;
    Data data(m);
    Eigen::MatrixXd J(6, m.nv);
    double worst = 0;
    for (int k = 0; k < kConfigurations; ++k) {
      const Eigen::VectorXd q = model::randomConfiguration(m, 3000 + k);
      model::forwardKinematics(m, data, q);
      const auto fd = finiteDifferenceJacobians(m, q);
      for (int l = 0; l < m.nlinks(); ++l) {
        model::linkJacobian(m, data, l, J);
        worst = std::max(worst, (fd[l] - J).cwiseAbs().maxCoeff());
      }
    }
    std::cout << "[ fd ] " << GetParam() << (floating ? " floating" : " fixed") << ": worst "
              << worst << "\n";
    EXPECT_LT(worst, kFdTolerance) << GetParam() << (floating ? " floating" : " fixed");
  }
}

TEST_P(KinematicsOnRobot, PointAndCenterOfMassJacobiansMatchFiniteDifferences) {
  const model::RobotDescription desc = loadRobot(*robot_, true);
  const Model& m = desc.model;
  Data data(m);
  Eigen::MatrixXd Jp(3, m.nv), Jc(3, m.nv);
  Eigen::VectorXd g(m.nv);
  const Eigen::Vector3d local(0.03, -0.02, 0.05);  // a point fixed in the last link
  const Eigen::Vector3d n = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  const int link = m.nlinks() - 1;
  for (int k = 0; k < 10; ++k) {
    const Eigen::VectorXd q = model::randomConfiguration(m, 4000 + k);
    model::forwardKinematics(m, data, q);
    const Eigen::Vector3d p = data.link_position[link] + data.link_rotation[link] * local;
    model::pointJacobian(m, data, link, p, Jp);
    model::centerOfMassJacobian(m, data, Jc);
    g.setZero();
    model::addProjectedPointJacobian(m, data, link, p, n, 2.0, g);
    EXPECT_LT((g - 2.0 * Jp.transpose() * n).cwiseAbs().maxCoeff(), 1e-12);
    forEachPerturbation(m, q, [&](int c, const Data& plus, const Data& minus) {
      const Eigen::Vector3d pp = plus.link_position[link] + plus.link_rotation[link] * local;
      const Eigen::Vector3d pm = minus.link_position[link] + minus.link_rotation[link] * local;
      EXPECT_LT(((pp - pm) / (2 * kFdStep) - Jp.col(c)).cwiseAbs().maxCoeff(), kFdTolerance);
      const Eigen::Vector3d dc =
          (model::centerOfMass(m, plus) - model::centerOfMass(m, minus)) / (2 * kFdStep);
      EXPECT_LT((dc - Jc.col(c)).cwiseAbs().maxCoeff(), kFdTolerance);
    });
  }
}

// difference() is integrate()'s inverse: q0 ⊕ (q1 ⊖ q0) = q1 (the link poses agree), and
// (q0 ⊕ v) ⊖ q0 = v, for large and small steps and base rotations near π.
TEST_P(KinematicsOnRobot, DifferenceInvertsIntegrate) {
  const model::RobotDescription desc = loadRobot(*robot_, true);
  const Model& m = desc.model;
  Data d1(m), d2(m);
  Eigen::VectorXd v(m.nv), back(m.nv), q2(m.nq);
  double worst_pose = 0, worst_v = 0;
  for (int k = 0; k < kConfigurations; ++k) {
    const Eigen::VectorXd q0 = model::randomConfiguration(m, 5000 + k);
    const Eigen::VectorXd q1 = model::randomConfiguration(m, 7000 + k);
    model::difference(m, q0, q1, v);
    model::integrate(m, q0, v, 1.0, q2);
    model::forwardKinematics(m, d1, q1);
    model::forwardKinematics(m, d2, q2);
    for (int l = 0; l < m.nlinks(); ++l)
      worst_pose = std::max({worst_pose, (d1.link_position[l] - d2.link_position[l]).norm(),
                             (d1.link_rotation[l] - d2.link_rotation[l]).cwiseAbs().maxCoeff()});
    for (const double scale : {1e-6, 0.3}) {
      Eigen::VectorXd step = scale * Eigen::VectorXd::Random(m.nv);
      model::integrate(m, q0, step, 1.0, q2);
      model::difference(m, q0, q2, back);
      worst_v = std::max(worst_v, (back - step).cwiseAbs().maxCoeff());
    }
  }
  std::cout << "[ difference ] " << GetParam() << ": worst pose " << worst_pose << ", worst v "
            << worst_v << "\n";
  EXPECT_LT(worst_pose, 1e-9);
  EXPECT_LT(worst_v, 1e-9);
  // Same configuration: exactly zero, so a posture task at its target has no error.
  model::difference(m, m.neutralConfiguration(), m.neutralConfiguration(), v);
  EXPECT_EQ(v.cwiseAbs().maxCoeff(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Robots, KinematicsOnRobot,
                         ::testing::Values("humanoid", "jvrc1", "talos", "panda", "ur5"),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
}  // namespace clearance
