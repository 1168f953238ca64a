// Every task's Jacobian against central finite differences of its own error, along random
// tangent directions through model::integrate, on the default humanoid with a floating base (so
// the free-flyer columns are checked too): ė = J v must hold for the error the task reports, or
// the stack drives the robot along the wrong direction.

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <functional>
#include <iostream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "clearance/control/tasks.hpp"
#include "clearance/model/kinematics.hpp"
#include "humanoid_model.hpp"

namespace clearance {
namespace {

int link(const model::Model& m, const std::string& name) {
  const int l = m.linkIndex(name);
  EXPECT_GE(l, 0) << name;
  return l;
}

struct JacobianCase {
  const char* name;
  /// Builds the task at a configuration (targets may depend on it, so the error is not small).
  std::function<std::unique_ptr<control::Task>(const model::Model&, const model::Data&)> make;
  /// Bound on ‖J v − (e(q ⊕ hv) − e(q ⊖ hv))/2h‖∞ / max(1, ‖J v‖∞).
  double tolerance;
};

void PrintTo(const JacobianCase& c, std::ostream* os) {
  *os << c.name;
}

class TaskJacobian : public ::testing::TestWithParam<JacobianCase> {};

TEST_P(TaskJacobian, MatchesCentralDifferencesOfItsError) {
  const model::Model& m = humanoid();
  model::Data d(m);
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  double worst = 0.0;
  for (int sample = 0; sample < 20; ++sample) {
    const Eigen::VectorXd q = model::randomConfiguration(m, 100 + static_cast<unsigned>(sample));
    model::forwardKinematics(m, d, q);
    auto task = GetParam().make(m, d);
    const auto errorAt = [&](const Eigen::VectorXd& qs) {
      model::Data ds(m);
      model::forwardKinematics(m, ds, qs);
      control::TaskContext c;
      c.model = &m;
      c.kinematics = &ds;
      c.q = &qs;
      task->update(c);
      return Eigen::VectorXd(task->error());
    };
    errorAt(q);
    const Eigen::MatrixXd J = task->jacobian();
    ASSERT_TRUE(J.allFinite());
    Eigen::VectorXd v(m.nv);
    for (int i = 0; i < m.nv; ++i)
      v[i] = normal(rng);
    const double h = 1e-6;
    Eigen::VectorXd qp(m.nq), qm(m.nq);
    model::integrate(m, q, v, h, qp);
    model::integrate(m, q, v, -h, qm);
    const Eigen::VectorXd fd = (errorAt(qp) - errorAt(qm)) / (2 * h);
    const Eigen::VectorXd Jv = J * v;
    const double err =
        (Jv - fd).lpNorm<Eigen::Infinity>() / std::max(1.0, Jv.lpNorm<Eigen::Infinity>());
    worst = std::max(worst, err);
    EXPECT_LE(err, GetParam().tolerance)
        << "sample " << sample << "\nJ v  " << Jv.transpose() << "\nfd   " << fd.transpose();
  }
  std::cout << GetParam().name << ": worst relative |J v − fd| " << worst << "\n";
}

const Eigen::Vector3d kAway(0.6, -0.4, 0.3);

/// A gaze task of the head along `axis` (head frame) at a target placed at `target` in the
/// head frame.
JacobianCase gazeCase(const char* name, Eigen::Vector3d axis, Eigen::Vector3d target,
                      double tolerance) {
  return {name,
          [axis, target](const model::Model& m, const model::Data& d) {
            const int l = link(m, "head_link");
            auto t = std::make_unique<control::GazeTask>("gaze", m, l, axis, 1.0);
            const auto& R = d.link_rotation[static_cast<std::size_t>(l)];
            t->setTarget(d.link_position[static_cast<std::size_t>(l)] + R * target);
            return t;
          },
          tolerance};
}

std::vector<JacobianCase> jacobianCases() {
  return {
      JacobianCase{"position",
                   [](const model::Model& m, const model::Data& d) {
                     const int l = link(m, "r_wrist_link");
                     auto t = std::make_unique<control::FrameTask>(
                         "p", m, l, control::kPositionAxes, 1.0, Eigen::Vector3d(0.05, 0, -0.1));
                     t->setTarget(d.link_position[static_cast<std::size_t>(l)] + kAway,
                                  Eigen::Matrix3d::Identity());
                     return t;
                   },
                   1e-7},
      JacobianCase{"position of a point on a mimic finger",
                   [](const model::Model& m, const model::Data& d) {
                     const int l = link(m, "l_gripper_mimic_link");
                     auto task = std::make_unique<control::FrameTask>(
                         "p", m, l, control::kPositionAxes, 1.0,
                         Eigen::Vector3d(0.02, 0.01, -0.03));
                     task->setTarget(d.link_position[static_cast<std::size_t>(l)] + kAway,
                                     Eigen::Matrix3d::Identity());
                     return task;
                   },
                   1e-7},
      JacobianCase{"relative position (a foot in the other's frame)",
                   [](const model::Model& m, const model::Data&) {
                     auto t = std::make_unique<control::FrameTask>(
                         "r", m, link(m, "r_ankle_r_link"), control::kPositionAxes, 1.0,
                         Eigen::Vector3d::Zero(), link(m, "l_ankle_r_link"));
                     t->setTarget(Eigen::Vector3d(0.1, -0.2, 0.05), Eigen::Matrix3d::Identity());
                     return t;
                   },
                   1e-7},
      JacobianCase{"centre of mass",
                   [](const model::Model& m, const model::Data&) {
                     auto t = std::make_unique<control::CenterOfMassTask>(
                         "com", m, std::array<bool, 3>{true, true, true}, 1.0);
                     t->setTarget(Eigen::Vector3d(0.3, 0.1, 0.2));
                     return t;
                   },
                   1e-7},
      JacobianCase{"posture",
                   [](const model::Model& m, const model::Data&) {
                     return std::make_unique<control::PostureTask>("posture", m, std::vector<int>{},
                                                                   1.0, m.neutralConfiguration());
                   },
                   1e-7},
      gazeCase("gaze, target ahead", Eigen::Vector3d::UnitX(), Eigen::Vector3d(1.0, 0.3, -0.4),
               1e-7),
      gazeCase("gaze, target to the side and behind", Eigen::Vector3d(1, 1, 0),
               Eigen::Vector3d(-0.8, -0.2, 0.5), 1e-7),
      gazeCase("gaze, nearly aligned (θ ≈ 1e-4)", Eigen::Vector3d::UnitX(),
               Eigen::Vector3d(1.0, 1e-4, 0.0), 1e-6)};
}

std::string caseName(const ::testing::TestParamInfo<JacobianCase>& param_info) {
  std::string s;
  for (const char* c = param_info.param.name; *c; ++c)
    if (std::isalnum(static_cast<unsigned char>(*c))) s += *c;
  return s;
}

INSTANTIATE_TEST_SUITE_P(Tasks, TaskJacobian, ::testing::ValuesIn(jacobianCases()), caseName);

/// |e| of the gaze task is the angle between its axis and the target (rad).
TEST(GazeTask, ErrorNormIsTheAngleToTheTarget) {
  const model::Model& m = humanoid();
  model::Data d(m);
  const Eigen::VectorXd q = m.neutralConfiguration();
  model::forwardKinematics(m, d, q);
  const int l = link(m, "head_link");
  control::GazeTask t("gaze", m, l, Eigen::Vector3d::UnitX(), 1.0);
  const auto& R = d.link_rotation[static_cast<std::size_t>(l)];
  control::TaskContext c;
  c.model = &m;
  c.kinematics = &d;
  c.q = &q;
  for (double angle : {0.0, 0.1, 1.0, 2.5}) {
    t.setTarget(d.link_position[static_cast<std::size_t>(l)] +
                R * Eigen::Vector3d(2 * std::cos(angle), 0, 2 * std::sin(angle)));
    t.update(c);
    EXPECT_EQ(t.rows(), 2);
    EXPECT_NEAR(t.errorNorm(), angle, 1e-12) << angle;
  }
}

// The joint-limit row turns when a second joint crosses its threshold; its reference must go
// on from the velocity the joints have along the new direction (less the braking of one cycle),
// not from the old direction's: that stopped the entering joint within a few cycles.
TEST(JointLimitTask, ATurningRowContinuesTheVelocityAlongItsNewDirection) {
  const model::Model& m = humanoid();
  model::Data d(m);
  const double margin = 0.1, q_ddot_max = 20.0, dt = 0.005;
  control::JointLimitTask t("limits", m, 0.5, margin, q_ddot_max);
  const model::Joint& a = m.joints[static_cast<std::size_t>(m.jointIndex("r_elbow_joint"))];
  const model::Joint& b = m.joints[static_cast<std::size_t>(m.jointIndex("l_elbow_joint"))];
  const auto threshold = [&](const model::Joint& j) {
    return j.upper - margin * (j.upper - j.lower);
  };
  Eigen::VectorXd q = midRange(m);     // inside every threshold
  q[a.q_index] = threshold(a) + 0.05;  // past its threshold: the row is on along e_a
  q[b.q_index] = threshold(b) - 0.001;
  Eigen::VectorXd previous = Eigen::VectorXd::Zero(m.nv);
  previous[b.v_index] = 1.0;  // b runs toward its limit at 1 rad/s
  control::TaskContext c;
  c.model = &m;
  c.kinematics = &d;
  c.q = &q;
  c.dt = dt;
  c.previous_command = &previous;
  c.level_singular = 1.0;
  model::forwardKinematics(m, d, q);
  t.update(c);
  ASSERT_EQ(t.activeJoints(), 1);
  EXPECT_NEAR(t.jacobian()(0, b.v_index), 0.0, 1e-15);
  // Next cycle: b has crossed by as much as a is past, so the row points halfway between them.
  q[b.q_index] = threshold(b) + 0.05 * (b.upper - b.lower) / (a.upper - a.lower);
  c.time += dt;
  model::forwardKinematics(m, d, q);
  t.update(c);
  ASSERT_EQ(t.activeJoints(), 2);
  const double along = t.jacobian().row(0).dot(previous);  // the joints' velocity along n
  std::cout << "n_b " << t.jacobian()(0, b.v_index) << ", velocity along n " << along
            << ", reference " << t.reference()[0] << "\n";
  EXPECT_GT(along, 0.5);
  // The reference moves from `along` by no more than one cycle's braking, at most q̈_max·dt.
  EXPECT_LE(std::abs(t.reference()[0] - along), q_ddot_max * dt);
}

}  // namespace
}  // namespace clearance
