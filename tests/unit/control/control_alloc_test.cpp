// The control cycle allocates nothing once the controller and its tasks are built: Controller::step
// with a six-level stack on the default humanoid, and across stack edits made between cycles with
// tasks built beforehand (push and remove themselves included).

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "clearance/control/controller.hpp"
#include "clearance/control/tasks.hpp"
#include "clearance/model/kinematics.hpp"
#include "clearance/model/urdf_loader.hpp"
#include "robots.hpp"

namespace clearance {
namespace {

using Eigen::VectorXd;

constexpr int kPairs = 12;

class ControlAllocations : public ::testing::Test {
 protected:
  void SetUp() override {
    model::LoadOptions options;
    options.floating_base = true;
    options.load_geometry = false;
    model_ = std::make_unique<model::Model>(
        model::loadUrdf(testing::defaultHumanoid().urdf, options).model);
    const model::Model& m = *model_;
    q_ = m.neutralConfiguration();
    for (const char* side : {"r", "l"}) {
      const std::string s(side);
      q_[qIndex(s + "_hip_p_joint")] = -0.4;
      q_[qIndex(s + "_knee_joint")] = 0.8;
      q_[qIndex(s + "_ankle_p_joint")] = -0.4;
      q_[qIndex(s + "_elbow_joint")] = -0.6;
    }
    data_ = std::make_unique<model::Data>(m);
    model::forwardKinematics(m, *data_, q_);
    // Synthetic distance samples: gradients owned here, distances swept through activation.
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    gradients_.assign(kPairs, VectorXd::Zero(m.nv));
    samples_.resize(kPairs);
    for (int i = 0; i < kPairs; ++i) {
      for (int v = 6; v < m.nv; ++v)
        gradients_[static_cast<std::size_t>(i)][v] = u(rng);
      gradients_[static_cast<std::size_t>(i)].normalize();
      auto& s = samples_[static_cast<std::size_t>(i)];
      s.pair = static_cast<control::PairKey>(i);
      s.activation = 0.05;
      s.exact = i % 4 != 3;  // a few culled pairs
      s.gradient = s.exact ? gradients_[static_cast<std::size_t>(i)].data() : nullptr;
    }
  }

  int qIndex(const std::string& joint) const {
    const int j = model_->jointIndex(joint);
    EXPECT_GE(j, 0) << joint;
    return model_->joints[static_cast<std::size_t>(j)].q_index;
  }
  int link(const std::string& name) const {
    const int l = model_->linkIndex(name);
    EXPECT_GE(l, 0) << name;
    return l;
  }
  std::unique_ptr<control::FrameTask> frame(const std::string& name, const std::string& link_name,
                                            control::AxisMask axes, const Eigen::Vector3d& move) {
    const int l = link(link_name);
    auto t = std::make_unique<control::FrameTask>(name, *model_, l, axes, 3.0);
    t->setTarget(data_->link_position[static_cast<std::size_t>(l)] + move,
                 data_->link_rotation[static_cast<std::size_t>(l)]);
    return t;
  }
  std::unique_ptr<control::GazeTask> gaze(const std::string& name) {
    auto t = std::make_unique<control::GazeTask>(name, *model_, link("head_link"),
                                                 Eigen::Vector3d::UnitX(), 2.0);
    t->setTarget(data_->link_position[static_cast<std::size_t>(link("head_link"))] +
                 Eigen::Vector3d(1.0, 0.3, -0.2));
    return t;
  }

  /// The six levels: feet and CoM; collision (multi); gaze; right hand; joint limits; posture.
  void build(control::Controller& c) {
    const model::Model& m = *model_;
    c.push(frame("left_foot", "l_ankle_r_link", control::kAllAxes, Eigen::Vector3d::Zero()), 0);
    c.push(frame("right_foot", "r_ankle_r_link", control::kAllAxes, Eigen::Vector3d::Zero()), 0);
    auto com = std::make_unique<control::CenterOfMassTask>(
        "com", m, std::array<bool, 3>{true, true, false}, 2.0);
    com->setTarget(model::centerOfMass(m, *data_) + Eigen::Vector3d(0.02, 0.01, 0.0));
    c.push(std::move(com), 0);
    control::CollisionTask::Settings cs;
    cs.rows = 4;
    c.push(std::make_unique<control::CollisionTask>("collision", m.nv, kPairs, cs), 1);
    c.push(gaze("gaze"), 2);
    c.push(frame("right_hand", "r_wrist_link", control::kPositionAxes,
                 Eigen::Vector3d(0.1, -0.05, 0.1)),
           3);
    c.push(std::make_unique<control::JointLimitTask>("limits", m, 1.0, 0.1), 4);
    VectorXd target = q_;
    target[qIndex("l_shoulder_p_joint")] -= 0.4;
    target[qIndex("chest_y_joint")] += 0.2;
    c.push(std::make_unique<control::PostureTask>("posture", m, std::vector<int>{}, 1.0, target),
           5);
  }

  /// One cycle: the samples' distances oscillate through their activation distances, so pairs
  /// activate, take rows, overflow and release.
  void cycle(control::Controller& c) {
    for (int i = 0; i < kPairs; ++i) {
      auto& s = samples_[static_cast<std::size_t>(i)];
      s.distance = 0.05 + 0.03 * std::sin(0.07 * static_cast<double>(seq_) + 0.9 * i);
    }
    control::ProximityInput p;
    p.valid = true;
    p.state_seq = seq_;
    p.samples = samples_.data();
    p.count = kPairs;
    control::StateInput state;
    state.seq = seq_;
    state.q = &q_;
    const VectorXd& v = c.step(state, p);
    model::integrate(*model_, q_, v, c.settings().dt, q_);
    ++seq_;
    ok_ = ok_ && c.safety() == control::SafetyState::Running &&
          c.report().fault == control::Fault::None && v.allFinite();
  }

  control::ControllerSettings settings() const {
    control::ControllerSettings s;
    s.max_rows = 40;
    return s;
  }

  std::unique_ptr<model::Model> model_;
  std::unique_ptr<model::Data> data_;
  VectorXd q_;
  std::vector<VectorXd> gradients_;
  std::vector<control::DistanceSample> samples_;
  std::uint64_t seq_ = 1;
  bool ok_ = true;
};

// Eigen 3.4's SelfAdjointEigenSolver::compute builds a Householder workspace on every call (it
// gave 5 allocations per step here); the solver runs its two stages with a kept workspace.
TEST_F(ControlAllocations, StepAllocatesNothing) {
  control::Controller c(*model_, settings(), kPairs);
  build(c);
  for (int k = 0; k < 30; ++k)
    cycle(c);
  ASSERT_TRUE(ok_);
  auto* collision = dynamic_cast<control::CollisionTask*>(c.find("collision"));
  ASSERT_NE(collision, nullptr);
  int max_active = 0, levels = 0;
  testing::AllocationScope scope;
  for (int k = 0; k < 200; ++k) {
    cycle(c);
    max_active = std::max(max_active, collision->activePairs());
  }
  const std::size_t allocations = scope.allocations();
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(ok_) << "the controller must have run (not stopped) for the count to mean anything";
  EXPECT_GT(max_active, 4);  // more active pairs than collision rows
  EXPECT_GT(collision->overflowTotal(), 0);
  for (int i = 0; i < c.taskCount(); ++i)
    levels = std::max(levels, c.taskLevel(i) + 1);
  EXPECT_EQ(levels, 6);
  std::cout << "200 steps, 6 levels, " << c.taskCount() << " tasks: " << allocations
            << " allocations; up to " << max_active << " active pairs, overflow total "
            << collision->overflowTotal() << "\n";
  // The counter works: an allocation is seen.
  testing::AllocationScope check;
  VectorXd fresh(model_->nv);
  fresh.setZero();
  EXPECT_GE(check.allocations(), 1u);
}

// The projection solver's joint clamping: without the joint-limit task, the posture drives the
// left elbow past its upper limit, so the clamping loop fixes it and solves the stack again, in
// fixed-size buffers.
TEST_F(ControlAllocations, ClampingStepAllocatesNothing) {
  control::ControllerSettings s = settings();
  s.joint_clamping = true;
  control::Controller c(*model_, s, kPairs);
  build(c);
  ASSERT_TRUE(c.remove("limits"));
  const model::Model& m = *model_;
  const model::Joint& elbow = m.joints[static_cast<std::size_t>(m.jointIndex("l_elbow_joint"))];
  q_[elbow.q_index] = elbow.upper - 0.05;
  VectorXd target = q_;
  target[elbow.q_index] = elbow.upper + 0.3;
  auto* posture = dynamic_cast<control::PostureTask*>(c.find("posture"));
  ASSERT_NE(posture, nullptr);
  posture->setTarget(target);
  for (int k = 0; k < 30; ++k)
    cycle(c);
  ASSERT_TRUE(ok_);
  const long long clamped_before = c.clampedSteps();
  testing::AllocationScope scope;
  for (int k = 0; k < 300; ++k)
    cycle(c);
  const std::size_t allocations = scope.allocations();
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(ok_);
  EXPECT_GT(c.clampedSteps(), clamped_before) << "the elbow must have been clamped";
  EXPECT_LE(q_[elbow.q_index], elbow.upper + 1e-12);
  std::cout << "300 steps with clamping: " << allocations << " allocations, "
            << c.clampedSteps() - clamped_before << " clamped steps\n";
}

// The hierarchical QP: joint bounds at the top, velocity dampers for the pairs, the same goals.
TEST_F(ControlAllocations, HqpStepAllocatesNothing) {
  control::ControllerSettings s = settings();
  s.solver = control::SolverKind::Hqp;
  control::Controller c(*model_, s, kPairs);
  build(c);
  c.remove("collision");
  c.remove("limits");  // the top level's bounds replace gradient projection
  control::VelocityDamperTask::Settings ds;
  ds.rows = 4;
  ds.damping = 1e-3;  // slow approaches only: the rows bind and enter the working set
  c.push(std::make_unique<control::VelocityDamperTask>("dampers", model_->nv, kPairs, ds), 1);
  for (int k = 0; k < 30; ++k)
    cycle(c);
  ASSERT_TRUE(ok_);
  auto* dampers = dynamic_cast<control::VelocityDamperTask*>(c.find("dampers"));
  ASSERT_NE(dampers, nullptr);
  int max_active = 0, iterations = 0, bounds_active = 0;
  testing::AllocationScope scope;
  for (int k = 0; k < 200; ++k) {
    cycle(c);
    max_active = std::max(max_active, dampers->activePairs());
    iterations = std::max(iterations, c.solveReport().iterations);
    bounds_active = std::max(bounds_active, c.solveReport().active);
  }
  const std::size_t allocations = scope.allocations();
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(ok_);
  EXPECT_GT(max_active, 4);     // more active pairs than damper rows
  EXPECT_GT(bounds_active, 0);  // inequalities were active: the working set was exercised
  std::cout << "hqp: 200 steps: " << allocations << " allocations; up to " << max_active
            << " active pairs, up to " << iterations << " active-set iterations a cycle\n";
}

TEST_F(ControlAllocations, PushAndRemoveOfPrebuiltTasksAllocateNothing) {
  control::Controller c(*model_, settings(), kPairs);
  build(c);
  // Built off the cycle: a second gaze task and a second hand task, and the names to remove.
  auto gaze2 = gaze("gaze");
  auto hand2 = frame("right_hand", "r_wrist_link", control::kPositionAxes,
                     Eigen::Vector3d(0.05, -0.1, 0.15));
  const std::string gaze_name = "gaze", hand_name = "right_hand";
  for (int k = 0; k < 30; ++k)
    cycle(c);
  ASSERT_TRUE(ok_);

  testing::AllocationScope total;
  std::size_t edits = 0;
  for (int k = 0; k < 50; ++k)
    cycle(c);
  {
    testing::AllocationScope edit;
    EXPECT_TRUE(c.remove(gaze_name));
    edits += edit.allocations();
    EXPECT_EQ(edit.allocations(), 0u) << "remove";
  }
  for (int k = 0; k < 50; ++k)
    cycle(c);
  {
    testing::AllocationScope edit;
    c.push(std::move(gaze2), 2);
    edits += edit.allocations();
    EXPECT_EQ(edit.allocations(), 0u) << "push";
  }
  for (int k = 0; k < 50; ++k)
    cycle(c);
  {
    // A removal and a push between the same two cycles (same level).
    testing::AllocationScope edit;
    EXPECT_TRUE(c.remove(hand_name));
    c.push(std::move(hand2), 3);
    edits += edit.allocations();
    EXPECT_EQ(edit.allocations(), 0u) << "remove + push";
  }
  for (int k = 0; k < 50; ++k)
    cycle(c);
  const std::size_t allocations = total.allocations();
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(edits, 0u);
  EXPECT_TRUE(ok_);
  EXPECT_EQ(c.taskCount(), 8);
  EXPECT_NE(c.find("gaze"), nullptr);
  EXPECT_EQ(c.level("gaze"), 2);
  EXPECT_EQ(c.level("right_hand"), 3);
  std::cout << "200 steps with a remove, a push and a remove + push between them: " << allocations
            << " allocations (" << edits << " in the edits)\n";
}

}  // namespace
}  // namespace clearance
