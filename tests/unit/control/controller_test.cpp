// The controller on the default humanoid (floating base), in closed loop with a simulated robot
// that integrates the command: transitions at a push and a removal, the safety ramp and its
// resumption, the input checks, joint-limit avoidance above a full-rank posture, and the distance
// and collision tasks on synthetic distance samples.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "clearance/control/constraint_rows.hpp"
#include "clearance/control/controller.hpp"
#include "clearance/control/tasks.hpp"
#include "clearance/model/kinematics.hpp"
#include "humanoid_model.hpp"

namespace clearance {
namespace {

using control::Controller;
using control::ControllerSettings;
using control::DistanceSample;
using control::ProximityInput;
using control::SafetyState;
using control::Transition;
using Eigen::VectorXd;

int qIndex(const model::Model& m, const std::string& joint) {
  const int j = m.jointIndex(joint);
  EXPECT_GE(j, 0) << joint;
  return j < 0 ? 0 : m.joints[static_cast<std::size_t>(j)].q_index;
}

/// Bent knees, arms slightly out: a stance away from singularities.
VectorXd stance(const model::Model& m) {
  VectorXd q = m.neutralConfiguration();
  for (const char* side : {"r", "l"}) {
    const std::string s(side);
    q[qIndex(m, s + "_hip_p_joint")] = -0.4;
    q[qIndex(m, s + "_knee_joint")] = 0.8;
    q[qIndex(m, s + "_ankle_p_joint")] = -0.4;
    q[qIndex(m, s + "_elbow_joint")] = -0.6;
  }
  q[qIndex(m, "r_shoulder_r_joint")] = -0.3;
  q[qIndex(m, "l_shoulder_r_joint")] = 0.3;
  return q;
}

ControllerSettings settingsFor(Transition transition = Transition::Task) {
  ControllerSettings s;
  s.max_rows = 40;  // the humanoid's full posture has nv − 6 rows
  s.transition = transition;
  return s;
}

constexpr int kPairCapacity = 8;

/// The simulated robot: sends its state, integrates the command.
struct Sim {
  const model::Model& m;
  double dt;
  VectorXd q;
  std::uint64_t seq = 1;

  ProximityInput noDistances() const {
    ProximityInput p;
    p.valid = true;
    p.state_seq = seq;
    p.count = 0;
    return p;
  }
  /// One cycle; `sent_q` replaces the state the controller sees (e.g. corrupted).
  const VectorXd& step(Controller& c, const ProximityInput& p, const VectorXd* sent_q = nullptr) {
    control::StateInput s;
    s.seq = seq;
    s.q = sent_q ? sent_q : &q;
    const VectorXd& v = c.step(s, p);
    if (v.allFinite()) model::integrate(m, q, v, dt, q);
    ++seq;
    return v;
  }
  const VectorXd& step(Controller& c) { return step(c, noDistances()); }
};

/// Tasks of the humanoid's scenes, targets at the current pose unless moved.
struct Scene {
  const model::Model& m = humanoid();
  VectorXd q0;
  model::Data data{m};
  explicit Scene(VectorXd q) : q0(std::move(q)) { model::forwardKinematics(m, data, q0); }

  int link(const std::string& name) const {
    const int l = m.linkIndex(name);
    EXPECT_GE(l, 0) << name;
    return l;
  }
  std::unique_ptr<control::FrameTask> frame(const std::string& name, const std::string& link_name,
                                            control::AxisMask axes, double gain,
                                            const Eigen::Vector3d& move = Eigen::Vector3d::Zero()) {
    const int l = link(link_name);
    auto t = std::make_unique<control::FrameTask>(name, m, l, axes, gain);
    t->setTarget(data.link_position[static_cast<std::size_t>(l)] + move,
                 data.link_rotation[static_cast<std::size_t>(l)]);
    return t;
  }
  std::unique_ptr<control::CenterOfMassTask> com(const Eigen::Vector3d& move, double gain) {
    auto t = std::make_unique<control::CenterOfMassTask>(
        "com", m, std::array<bool, 3>{true, true, false}, gain);
    t->setTarget(model::centerOfMass(m, data) + move);
    return t;
  }
  std::unique_ptr<control::PostureTask> posture(const VectorXd& target, double gain) {
    return std::make_unique<control::PostureTask>("posture", m, std::vector<int>{}, gain, target);
  }
  /// Feet fixed (level 0), the CoM moving a little (level 1), a posture moving the arms (level 3).
  void standard(Controller& c) {
    c.push(frame("left_foot", "l_ankle_r_link", control::kAllAxes, 5.0), 0);
    c.push(frame("right_foot", "r_ankle_r_link", control::kAllAxes, 5.0), 0);
    c.push(com(Eigen::Vector3d(0.02, 0.01, 0), 2.0), 1);
    VectorXd target = q0;
    target[qIndex(m, "l_shoulder_p_joint")] -= 0.5;
    target[qIndex(m, "r_shoulder_y_joint")] += 0.4;
    target[qIndex(m, "chest_y_joint")] += 0.2;
    c.push(posture(target, 2.0), 3);
  }
  Eigen::Vector3d linkPosition(const VectorXd& q, const std::string& name) {
    model::forwardKinematics(m, data, q);
    return data.link_position[static_cast<std::size_t>(link(name))];
  }
};

double inf(const VectorXd& v) {
  return v.lpNorm<Eigen::Infinity>();
}

// ---------------------------------------------------------------------------------------------
// (a) A push mid-motion.

struct PushRun {
  double reported = 0, measured = 0, plain = 0, max_step_after = 0, max_step_before = 0;
  double feet_drift = 0, hand_error_start = 0, hand_error_end = 0;
  double violation = 0;
};

PushRun pushMidMotion(Transition transition) {
  Scene scene(stance(humanoid()));
  const ControllerSettings settings = settingsFor(transition);
  Controller c(scene.m, settings, kPairCapacity);
  scene.standard(c);
  auto hand = scene.frame("right_hand", "r_wrist_link", control::kPositionAxes, 3.0,
                          Eigen::Vector3d(0.12, -0.06, 0.10));
  Sim sim{scene.m, settings.dt, scene.q0};
  const Eigen::Vector3d left0 = scene.linkPosition(sim.q, "l_ankle_r_link");
  PushRun run;
  VectorXd prev = VectorXd::Zero(scene.m.nv);
  for (int k = 0; k < 60; ++k) {
    sim.step(c);
    if (k > 20) run.max_step_before = std::max(run.max_step_before, inf(c.command() - prev));
    prev = c.command();
  }
  EXPECT_GT(inf(prev), 0.05) << "the robot should be moving when the task is pushed";
  auto* hand_task = hand.get();
  c.push(std::move(hand), 2);
  sim.step(c);
  EXPECT_TRUE(c.report().stack_changed);
  run.reported = c.report().dq_jump;
  run.plain = c.report().plain_jump;
  run.measured = inf(c.command() - prev);
  run.hand_error_start = hand_task->errorNorm();
  prev = c.command();
  for (int k = 0; k < 200; ++k) {
    sim.step(c);
    run.max_step_after = std::max(run.max_step_after, inf(c.command() - prev));
    run.violation = std::max(run.violation, c.report().priority_violation);
    prev = c.command();
    EXPECT_EQ(c.safety(), SafetyState::Running);
    run.feet_drift =
        std::max(run.feet_drift, (scene.linkPosition(sim.q, "l_ankle_r_link") - left0).norm());
  }
  run.hand_error_end = hand_task->errorNorm();
  return run;
}

TEST(ControllerTransitions, PushMidMotionTaskTransitionIsSmoothPlainJumps) {
  const double bound = 20 * 0.005;
  const PushRun task = pushMidMotion(Transition::Task);
  const PushRun plain = pushMidMotion(Transition::Plain);
  std::cout << "push: Task dq_jump " << task.reported << " (measured " << task.measured
            << ", eq. 4 would jump " << task.plain << "), worst step after " << task.max_step_after
            << " (before " << task.max_step_before << "), priority violation " << task.violation
            << ", foot drift " << task.feet_drift << "; Plain dq_jump " << plain.reported
            << ", worst step after " << plain.max_step_after << "\n";
  EXPECT_LE(task.reported, bound);
  EXPECT_LE(task.measured, bound);
  EXPECT_LE(task.max_step_after, bound);
  EXPECT_GT(task.plain, bound) << "the push should change the eq. 4 solution noticeably";
  EXPECT_GT(plain.reported, bound);
  EXPECT_GT(plain.reported, 5 * task.reported);
  EXPECT_NEAR(plain.reported, plain.measured, 1e-12);
  // The pushed task works and the feet (level 0) hold during the transition.
  EXPECT_LT(task.hand_error_end, 0.2 * task.hand_error_start);
  EXPECT_LT(task.feet_drift, 1e-3);
}

TEST(ControllerTransitions, TransitionDecayKeepsTheFirstStepWithinTheAccelerationBound) {
  // μ as configured while μ·jump fits q̈_max; slower beyond, down to kMinTransitionDecay.
  EXPECT_EQ(control::transitionDecay(5.0, 1.0, 20.0), 5.0);
  EXPECT_EQ(control::transitionDecay(5.0, 0.0, 20.0), 5.0);
  EXPECT_NEAR(control::transitionDecay(5.0, 8.0, 20.0), control::kTransitionStepShare * 20.0 / 8.0,
              1e-15);
  EXPECT_EQ(control::transitionDecay(5.0, 1e6, 20.0), control::kMinTransitionDecay);
  EXPECT_EQ(control::transitionDecay(0.2, 1e6, 20.0), 0.2);  // never faster than configured
  for (const double jump : {0.5, 3.2, 4.0, 10.0, 15.4, 30.0}) {
    const double mu = control::transitionDecay(5.0, jump, 20.0);
    if (mu > control::kMinTransitionDecay) {
      EXPECT_LE(mu * jump, 20.0 * (1 + 1e-12)) << jump;
    }
  }
}

// A push whose plain jump μ cannot shed within q̈_max (the straight-legged humanoid's CoM push
// asks 15 rad/s): the transition decays more slowly, and every step stays within q̈_max·dt.
TEST(ControllerTransitions, APushTooLargeForMuDecaysMoreSlowlyWithinTheBound) {
  Scene scene(stance(humanoid()));
  ControllerSettings settings = settingsFor(Transition::Task);
  settings.mu = 20.0;  // sheds a plain jump of up to 0.8 rad/s within q̈_max
  Controller c(scene.m, settings, kPairCapacity);
  scene.standard(c);
  Sim sim{scene.m, settings.dt, scene.q0};
  for (int k = 0; k < 60; ++k)
    sim.step(c);
  VectorXd prev = c.command();
  auto hand = scene.frame("right_hand", "r_wrist_link", control::kPositionAxes, 4.0,
                          Eigen::Vector3d(0.20, -0.05, 0.20));
  auto* hand_task = hand.get();
  c.push(std::move(hand), 2);
  sim.step(c);
  ASSERT_TRUE(c.report().stack_changed);
  const double plain = c.report().plain_jump, decay = c.report().transition_decay;
  std::cout << "push: eq. 4 would jump " << plain << " rad/s; decay " << decay
            << " 1/s (configured " << settings.mu << ")\n";
  ASSERT_GT(plain * settings.mu, settings.max_acceleration) << "the push should be too large";
  EXPECT_LT(decay, settings.mu);
  EXPECT_NEAR(decay * plain, control::kTransitionStepShare * settings.max_acceleration, 1e-9);
  double worst = inf(c.command() - prev);
  prev = c.command();
  for (int k = 0; k < 400; ++k) {
    sim.step(c);
    worst = std::max(worst, inf(c.command() - prev));
    prev = c.command();
  }
  EXPECT_LE(worst, settings.max_acceleration * settings.dt);
  EXPECT_LT(hand_task->errorNorm(), 0.01);
}

// ---------------------------------------------------------------------------------------------
// (b) A removal mid-motion.

struct RemoveRun {
  double reported = 0, measured = 0, plain = 0, max_step_after = 0;
};

RemoveRun removeMidMotion(Transition transition) {
  Scene scene(stance(humanoid()));
  const ControllerSettings settings = settingsFor(transition);
  Controller c(scene.m, settings, kPairCapacity);
  scene.standard(c);
  c.push(scene.frame("right_hand", "r_wrist_link", control::kPositionAxes, 2.0,
                     Eigen::Vector3d(0.25, -0.1, 0.2)),
         2);
  Sim sim{scene.m, settings.dt, scene.q0};
  for (int k = 0; k < 120; ++k)
    sim.step(c);
  VectorXd prev = c.command();
  EXPECT_TRUE(c.remove("right_hand"));
  EXPECT_FALSE(c.remove("right_hand"));
  EXPECT_EQ(c.find("right_hand"), nullptr);
  sim.step(c);
  RemoveRun run;
  EXPECT_TRUE(c.report().stack_changed);
  run.reported = c.report().dq_jump;
  run.plain = c.report().plain_jump;
  run.measured = inf(c.command() - prev);
  prev = c.command();
  for (int k = 0; k < 200; ++k) {
    sim.step(c);
    run.max_step_after = std::max(run.max_step_after, inf(c.command() - prev));
    prev = c.command();
  }
  return run;
}

TEST(ControllerTransitions, RemoveMidMotionJointBlendIsSmoothPlainJumps) {
  const double bound = 20 * 0.005;
  const RemoveRun plain = removeMidMotion(Transition::Plain);
  std::cout << "remove: Plain dq_jump " << plain.reported << "\n";
  EXPECT_GT(plain.reported, bound);
  for (Transition t : {Transition::Task, Transition::Joint}) {
    const RemoveRun run = removeMidMotion(t);
    const char* name = t == Transition::Task ? "Task" : "Joint";
    std::cout << "remove: " << name << " dq_jump " << run.reported << " (measured " << run.measured
              << ", eq. 4 would jump " << run.plain << "), worst step after " << run.max_step_after
              << "\n";
    EXPECT_LE(run.reported, bound) << name;
    EXPECT_LE(run.measured, bound) << name;
    EXPECT_LE(run.max_step_after, bound) << name;
    EXPECT_GT(run.plain, bound) << name;
    EXPECT_GT(plain.reported, 5 * run.reported) << name;
  }
}

// ---------------------------------------------------------------------------------------------
// (c) The safety ramp and the resumption.

enum class BadInput { ProximityStale, StateNaN, StateStale };

class SafetyRamp : public ::testing::TestWithParam<BadInput> {};

TEST_P(SafetyRamp, StopsWithinTheRampBoundedAndResumes) {
  const BadInput bad = GetParam();
  Scene scene(stance(humanoid()));
  const ControllerSettings settings = settingsFor();
  Controller c(scene.m, settings, kPairCapacity);
  c.push(scene.frame("left_foot", "l_ankle_r_link", control::kAllAxes, 5.0), 0);
  c.push(scene.frame("right_foot", "r_ankle_r_link", control::kAllAxes, 5.0), 0);
  VectorXd target = scene.q0;
  target[qIndex(scene.m, "l_shoulder_p_joint")] -= 0.8;
  target[qIndex(scene.m, "r_shoulder_p_joint")] -= 0.8;
  target[qIndex(scene.m, "neck_y_joint")] += 0.5;
  c.push(scene.posture(target, 1.5), 1);
  Sim sim{scene.m, settings.dt, scene.q0};
  for (int k = 0; k < 60; ++k)
    sim.step(c);
  ASSERT_EQ(c.safety(), SafetyState::Running);
  const double moving = inf(c.command());
  EXPECT_GT(moving, 0.3) << "the robot should be moving when the fault comes";

  const double bound = settings.max_acceleration * settings.dt + 1e-12;
  const int bad_steps = 5;
  VectorXd prev = c.command();
  double worst_stop = 0, worst_resume = 0;
  int fault_at = -1, zero_at = -1, holding_at = -1, resumed_at = -1;
  const VectorXd held = sim.q;  // a stale state repeats its q as well as its number
  const int ramp_steps = static_cast<int>(std::ceil(c.stopRamp() / settings.dt - 1e-9));
  for (int k = 0; k < ramp_steps + 300; ++k) {
    const bool faulty = k < bad_steps;
    ProximityInput p = sim.noDistances();
    VectorXd sent = sim.q;
    if (faulty) {
      switch (bad) {
        case BadInput::ProximityStale:
          p.state_seq = sim.seq - static_cast<std::uint64_t>(settings.staleness_states);
          break;
        case BadInput::StateNaN:
          sent[qIndex(scene.m, "r_knee_joint")] = std::numeric_limits<double>::quiet_NaN();
          break;
        case BadInput::StateStale:
          --sim.seq;  // the same state sequence number again
          p.state_seq = sim.seq;
          sent = held;
          break;
      }
    }
    const VectorXd& v = sim.step(c, p, &sent);
    ASSERT_TRUE(v.allFinite()) << "step " << k;
    const double change = inf(v - prev);
    prev = v;
    if (resumed_at < 0) {
      worst_stop = std::max(worst_stop, change);
      EXPECT_LE(change, bound) << "stopping, step " << k;
    } else {
      worst_resume = std::max(worst_resume, change);
      EXPECT_LE(change, bound) << "resumed, step " << k;
    }
    if (fault_at < 0 && c.safety() != SafetyState::Running) fault_at = k;
    if (zero_at < 0 && inf(v) == 0.0) zero_at = k;
    if (holding_at < 0 && c.safety() == SafetyState::Holding) holding_at = k;
    if (resumed_at < 0 && holding_at >= 0 && c.safety() == SafetyState::Running) resumed_at = k;
    // While it stops, good inputs do not cut the ramp short.
    if (holding_at < 0 && !faulty) {
      EXPECT_EQ(c.safety(), SafetyState::Stopping) << "step " << k;
    }
  }
  const control::Fault expected = bad == BadInput::ProximityStale ? control::Fault::ProximityStale
                                  : bad == BadInput::StateNaN     ? control::Fault::StateInvalid
                                                                  : control::Fault::StateStale;
  EXPECT_EQ(c.lastFault(), expected) << control::faultName(c.lastFault());
  std::cout << control::faultName(expected) << ": |q̇| " << moving << " at the fault, zero after "
            << (zero_at - fault_at + 1) * settings.dt << " s (stopRamp " << c.stopRamp()
            << " s), holding at " << (holding_at - fault_at + 1) * settings.dt
            << " s, resumed at step " << resumed_at << "; worst step stopping " << worst_stop
            << ", resumed " << worst_resume << " (bound " << bound << ")\n";
  // The first bad input stops the robot, except a repeated state, which is stale only when
  // staleness_states cycles old.
  EXPECT_EQ(fault_at, bad == BadInput::StateStale ? settings.staleness_states - 1 : 0);
  ASSERT_GE(zero_at, 0);
  EXPECT_LE((zero_at - fault_at + 1) * settings.dt, c.stopRamp() + 1e-9);
  EXPECT_GE(holding_at, 0);
  ASSERT_GE(resumed_at, 0);
  EXPECT_EQ(c.safety(), SafetyState::Running);
  EXPECT_EQ(c.report().fault, control::Fault::None);
  // It moves again after resuming.
  EXPECT_GT(inf(c.command()), 0.01);
}

INSTANTIATE_TEST_SUITE_P(Faults, SafetyRamp,
                         ::testing::Values(BadInput::ProximityStale, BadInput::StateNaN,
                                           BadInput::StateStale),
                         [](const ::testing::TestParamInfo<BadInput>& p) {
                           switch (p.param) {
                             case BadInput::ProximityStale:
                               return std::string("ProximityStale");
                             case BadInput::StateNaN:
                               return std::string("StateNaN");
                             case BadInput::StateStale:
                               return std::string("StateStale");
                           }
                           return std::string("?");
                         });

// ---------------------------------------------------------------------------------------------
// (d) Invalid proximity samples stop the robot; valid ones do not.

struct SampleCase {
  std::string name;
  bool invalid;
  std::function<void(DistanceSample&, VectorXd&, ProximityInput&)> spoil;
};

TEST(ControllerInputs, InvalidProximitySamplesTriggerTheStop) {
  const model::Model& m = humanoid();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<SampleCase> cases = {
      {"valid exact sample", false, [](DistanceSample&, VectorXd&, ProximityInput&) {}},
      {"culled sample without gradient", false,
       [](DistanceSample& s, VectorXd&, ProximityInput&) {
         s.exact = false;
         s.gradient = nullptr;
       }},
      {"culled sample with a NaN gradient", false,
       [nan](DistanceSample& s, VectorXd& g, ProximityInput&) {
         s.exact = false;
         g[7] = nan;
       }},
      {"pair key == capacity", true,
       [](DistanceSample& s, VectorXd&, ProximityInput&) { s.pair = kPairCapacity; }},
      {"pair key > capacity", true,
       [](DistanceSample& s, VectorXd&, ProximityInput&) { s.pair = 1000; }},
      {"NaN distance", true,
       [nan](DistanceSample& s, VectorXd&, ProximityInput&) { s.distance = nan; }},
      {"infinite distance", true,
       [](DistanceSample& s, VectorXd&, ProximityInput&) {
         s.distance = std::numeric_limits<double>::infinity();
       }},
      {"NaN activation", true,
       [nan](DistanceSample& s, VectorXd&, ProximityInput&) { s.activation = nan; }},
      {"NaN gradient", true, [nan](DistanceSample&, VectorXd& g, ProximityInput&) { g[7] = nan; }},
      {"exact sample without gradient", true,
       [](DistanceSample& s, VectorXd&, ProximityInput&) { s.gradient = nullptr; }},
      {"count above capacity", true,
       [](DistanceSample&, VectorXd&, ProximityInput& p) { p.count = kPairCapacity + 1; }},
      {"no frame yet (valid = false)", true,
       [](DistanceSample&, VectorXd&, ProximityInput& p) { p.valid = false; }},
      {"frame from a future state", true,
       [](DistanceSample&, VectorXd&, ProximityInput& p) { p.state_seq += 1; }},
  };
  for (const SampleCase& tc : cases) {
    Scene scene(stance(m));
    const ControllerSettings settings = settingsFor();
    Controller c(m, settings, kPairCapacity);
    scene.standard(c);
    Sim sim{m, settings.dt, scene.q0};
    std::vector<DistanceSample> samples(kPairCapacity + 1);
    VectorXd g = VectorXd::Zero(m.nv);
    g[10] = 0.3;
    for (int k = 0; k < 20; ++k)
      sim.step(c);
    ASSERT_EQ(c.safety(), SafetyState::Running) << tc.name;
    DistanceSample s;
    s.pair = 2;
    s.distance = 0.3;
    s.activation = 0.05;
    s.exact = true;
    s.gradient = g.data();
    ProximityInput p = sim.noDistances();
    p.samples = samples.data();
    p.count = 1;
    tc.spoil(s, g, p);
    samples[0] = s;
    for (std::size_t i = 1; i < samples.size(); ++i) {
      samples[i] = samples[0];
      samples[i].pair = static_cast<control::PairKey>(i % kPairCapacity);
      samples[i].distance = 0.5;
    }
    samples[0] = s;
    const VectorXd before = c.command();
    sim.step(c, p);
    if (tc.invalid) {
      EXPECT_EQ(c.report().fault, control::Fault::ProximityInvalid)
          << tc.name << ": " << control::faultName(c.report().fault);
      EXPECT_EQ(c.safety(), SafetyState::Stopping) << tc.name;
      EXPECT_TRUE(c.command().allFinite()) << tc.name;
      EXPECT_LE(inf(c.command() - before), settings.max_acceleration * settings.dt + 1e-12)
          << tc.name;
    } else {
      EXPECT_EQ(c.report().fault, control::Fault::None)
          << tc.name << ": " << control::faultName(c.report().fault);
      EXPECT_EQ(c.safety(), SafetyState::Running) << tc.name;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// (e) Joint limits above a full-rank posture.

struct LimitRun {
  double max_q = -1e9, final_q = 0, other_error = 0;
  double crossing_speed = 0;  ///< the elbow's q̇ the step it crossed its threshold
};

LimitRun limitRun(bool with_limits, double kappa) {
  const model::Model& m = humanoid();
  const VectorXd q0 = midRange(m);
  const ControllerSettings settings = settingsFor();
  Controller c(m, settings, kPairCapacity);
  const int elbow = m.jointIndex("r_elbow_joint");
  const model::Joint& j = m.joints[static_cast<std::size_t>(elbow)];
  VectorXd target = q0;
  target[j.q_index] = j.upper + 0.2;  // beyond the limit, hence beyond the threshold
  target[qIndex(m, "l_elbow_joint")] -= 0.3;
  if (with_limits) c.push(std::make_unique<control::JointLimitTask>("limits", m, kappa, 0.1), 0);
  c.push(std::make_unique<control::PostureTask>("posture", m, std::vector<int>{}, 2.0, target), 1);
  Sim sim{m, settings.dt, q0};
  LimitRun run;
  const double threshold = j.upper - 0.1 * (j.upper - j.lower);
  for (int k = 0; k < 1000; ++k) {
    const double before = sim.q[j.q_index];
    const VectorXd& v = sim.step(c);
    EXPECT_EQ(c.safety(), SafetyState::Running);
    if (before <= threshold && sim.q[j.q_index] > threshold) run.crossing_speed = v[j.v_index];
    run.max_q = std::max(run.max_q, sim.q[j.q_index]);
  }
  run.final_q = sim.q[j.q_index];
  run.other_error =
      std::abs(sim.q[qIndex(m, "l_elbow_joint")] - target[qIndex(m, "l_elbow_joint")]);
  return run;
}

TEST(ControllerJointLimits, LimitTaskAboveFullRankPostureKeepsTheJointInside) {
  const model::Model& m = humanoid();
  const model::Joint& j = m.joints[static_cast<std::size_t>(m.jointIndex("r_elbow_joint"))];
  const double threshold = j.upper - 0.1 * (j.upper - j.lower);
  const LimitRun free = limitRun(false, 0.0);
  std::cout << "r_elbow_joint limits [" << j.lower << ", " << j.upper << "], threshold "
            << threshold << "; posture alone: max " << free.max_q << "\n";
  EXPECT_GT(free.final_q, threshold);
  EXPECT_GT(free.max_q, j.upper);
  for (double kappa : {1.0, 10.0}) {
    const LimitRun run = limitRun(true, kappa);
    std::cout << "  with JointLimitTask (κ " << kappa << "): max " << run.max_q << ", final "
              << run.final_q << " (" << run.final_q - threshold << " past the threshold), "
              << "other joint's posture error " << run.other_error << "\n";
    EXPECT_LE(run.max_q, j.upper) << "κ " << kappa;
    // The row brakes the joint from its crossing speed at kBrakingShare · q̈_max (it is a unit
    // row here): it overshoots the threshold by the braking distance, the cycle in which the
    // crossing is seen (the (N+1)·v·dt with N = 0) and 1 mm, and no more.
    const double braking =
        run.crossing_speed * run.crossing_speed /
        (2 * control::ConstraintRows::kBrakingShare * settingsFor().max_acceleration);
    std::cout << "    crossing at " << run.crossing_speed << " rad/s: overshoot "
              << run.max_q - threshold << ", braking distance " << braking << "\n";
    EXPECT_GT(run.crossing_speed, 0.1) << "κ " << kappa << ": the joint must cross moving";
    EXPECT_LT(run.max_q, threshold + run.crossing_speed * settingsFor().dt + braking + 1e-3)
        << "κ " << kappa;
    // The posture still drives the other joints.
    EXPECT_LT(run.other_error, 1e-3) << "κ " << kappa;
  }
}

// The clamping loop (ControllerSettings::joint_clamping) with no joint-limit task at all: the
// posture drives the right elbow past its upper limit. The elbow is fixed once it could no longer
// stop before the limit (shedding clamp_deceleration·dt a step), slows at that rate, parks on the
// limit without passing it,
// and the other joints still follow the posture (they are solved again without the elbow).
TEST(ControllerJointLimits, ClampingStopsAJointOnItsLimitAndTheRestFollowTheStack) {
  const model::Model& m = humanoid();
  const model::Joint& j = m.joints[static_cast<std::size_t>(m.jointIndex("r_elbow_joint"))];
  const VectorXd q0 = midRange(m);
  VectorXd target = q0;
  target[j.q_index] = j.upper + 0.2;
  target[qIndex(m, "l_elbow_joint")] -= 0.3;
  ControllerSettings settings = settingsFor();
  settings.joint_clamping = true;
  Controller c(m, settings, kPairCapacity);
  c.push(std::make_unique<control::PostureTask>("posture", m, std::vector<int>{}, 2.0, target), 0);
  Sim sim{m, settings.dt, q0};
  double max_q = -1e9, worst_clamped_step = 0, fastest_toward = 0, first_clamp_step = -1;
  VectorXd last = VectorXd::Zero(m.nv);
  bool was_clamped = false;
  for (int k = 0; k < 1000; ++k) {
    const double distance = j.upper - sim.q[j.q_index];
    const VectorXd v = sim.step(c);
    ASSERT_EQ(c.safety(), SafetyState::Running);
    ASSERT_TRUE(v.allFinite());
    const double step = std::abs(v[j.v_index] - last[j.v_index]);
    const bool clamped = c.report().clamped_joints > 0;
    if (clamped && !was_clamped && first_clamp_step < 0) first_clamp_step = step;
    if (clamped && was_clamped) worst_clamped_step = std::max(worst_clamped_step, step);
    // Never faster toward the limit than it can stop from (nor past it within the step).
    if (v[j.v_index] > 0) {
      const double half = 0.5 * settings.clamp_deceleration * settings.dt,
                   d = std::max(distance, 0.0);
      const double bound = std::min(
          std::sqrt(half * half + 2 * settings.clamp_deceleration * d) - half, d / settings.dt);
      fastest_toward = std::max(fastest_toward, v[j.v_index] - bound);
    }
    was_clamped = clamped;
    last = v;
    max_q = std::max(max_q, sim.q[j.q_index]);
  }
  const double other_error =
      std::abs(sim.q[qIndex(m, "l_elbow_joint")] - target[qIndex(m, "l_elbow_joint")]);
  std::cout << "[ clamping ] elbow max " << max_q << " (limit " << j.upper << "), final "
            << sim.q[j.q_index] << "; the clamp's first step " << first_clamp_step
            << " rad/s, then at most " << worst_clamped_step << " rad/s a step; "
            << c.clampedSteps() << " clamped steps; other joint's error " << other_error << "\n";
  EXPECT_GT(c.clampedSteps(), 0);
  EXPECT_LE(max_q, j.upper + 1e-12);
  EXPECT_NEAR(sim.q[j.q_index], j.upper, 1e-3);  // parked on the limit the posture presses on
  EXPECT_LE(fastest_toward, 1e-12);
  // Fixed at the speed the stack gave it, then slowed at about the clamp deceleration (the
  // velocity scaling and the stack's own changes add to it): no step above q̈_max·dt.
  EXPECT_LE(first_clamp_step, settings.max_acceleration * settings.dt);
  EXPECT_LE(worst_clamped_step, settings.max_acceleration * settings.dt);
  EXPECT_LT(other_error, 1e-3);
}

// ---------------------------------------------------------------------------------------------
// (f) Distance and collision tasks on synthetic distance samples.

/// A synthetic distance, linear in q: δ(q) = δ0 + g · (q ⊖ q0), g on the actuated columns.
struct LinearDistance {
  const model::Model& m;
  VectorXd q0, g, dq;
  double d0;
  LinearDistance(const model::Model& m_, VectorXd q, double d, unsigned seed)
      : m(m_), q0(std::move(q)), g(VectorXd::Zero(m_.nv)), dq(m_.nv), d0(d) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int v = 6; v < m.nv; ++v)
      g[v] = u(rng);
    g.normalize();
  }
  double at(const VectorXd& q) {
    model::difference(m, q0, q, dq);
    return d0 + g.dot(dq);
  }
};

DistanceSample sampleAt(LinearDistance& d, const VectorXd& q, control::PairKey pair,
                        double activation) {
  DistanceSample s;
  s.pair = pair;
  s.distance = d.at(q);
  s.activation = activation;
  s.exact = true;
  s.gradient = d.g.data();
  return s;
}

TEST(ControllerDistances, DistanceTaskRegulatesASyntheticDistance) {
  const model::Model& m = humanoid();
  const VectorXd q0 = stance(m);
  const ControllerSettings settings = settingsFor();
  Controller c(m, settings, kPairCapacity);
  LinearDistance dist(m, q0, 0.20, 5);
  const double target = 0.15, gain = 2.0;
  auto task = std::make_unique<control::DistanceTask>("distance", m.nv, 3, target, gain);
  auto* distance_task = task.get();
  c.push(std::move(task), 0);
  c.push(std::make_unique<control::PostureTask>("posture", m, std::vector<int>{}, 1.0, q0), 1);
  Sim sim{m, settings.dt, q0};
  std::vector<DistanceSample> samples(1);
  double relation_error = 0.0;
  int checked = 0;
  for (int k = 0; k < 2400; ++k) {
    samples[0] = sampleAt(dist, sim.q, 3, 0.05);
    ProximityInput p = sim.noDistances();
    p.samples = samples.data();
    p.count = 1;
    const double delta = samples[0].distance;
    const VectorXd& v = sim.step(c, p);
    ASSERT_EQ(c.safety(), SafetyState::Running);
    EXPECT_NEAR(distance_task->distance(), delta, 1e-15);
    // Once the start-up blend is over and while the row is far from singular (2|δ − α0| > 1e-3),
    // the level asks exactly δ̇ = −(λ/2)(δ − α0).
    if (c.time() > 2.2 && 2 * std::abs(delta - target) > 2e-3) {
      relation_error =
          std::max(relation_error, std::abs(dist.g.dot(v) + 0.5 * gain * (delta - target)));
      ++checked;
    }
  }
  const double final_error = std::abs(dist.at(sim.q) - target);
  std::cout << "distance task: " << checked << " steps checked, worst |g·q̇ + λ/2 (δ − α0)| "
            << relation_error << ", final |δ − α0| " << final_error << "\n";
  EXPECT_GT(checked, 10);
  EXPECT_LE(relation_error, 1e-9);
  EXPECT_LT(final_error, 1e-3);
  EXPECT_NEAR(distance_task->errorNorm(), std::abs(distance_task->distance() - target), 1e-15);
}

// A distance task pushed before its pair has an exact sample (a distributed proximity server
// computes a task's pair from the frame after it learns of the task): the row is zero until the
// sample comes, and the cycle it comes is a stack change that the controller blends (eq. 7), as
// is the cycle it goes (a removal). In the distributed run the arrival stepped q̇ by 0.36 rad/s.
TEST(ControllerDistances, APairThatArrivesAfterItsTaskIsBlendedIn) {
  const model::Model& m = humanoid();
  const VectorXd q0 = stance(m);
  const ControllerSettings settings = settingsFor();
  const double bound = settings.max_acceleration * settings.dt;
  for (const Transition transition : {Transition::Task, Transition::Plain}) {
    Controller c(m, settingsFor(transition), kPairCapacity);
    c.push(std::make_unique<control::PostureTask>("posture", m, std::vector<int>{}, 1.0, q0), 1);
    LinearDistance dist(m, q0, 1.0, 6);
    Sim sim{m, settings.dt, q0};
    std::vector<DistanceSample> samples(1);
    VectorXd last = VectorXd::Zero(m.nv);
    double worst_step = 0.0;
    int arrivals = 0, losses = 0;
    auto task = std::make_unique<control::DistanceTask>("distance", m.nv, 2, 0.15, 2.0);
    const control::DistanceTask* distance = task.get();
    for (int k = 0; k < 600; ++k) {
      if (k == 100) c.push(std::move(task), 0);
      // The pair's sample from two cycles after the push until k = 400, then none.
      ProximityInput p = sim.noDistances();
      if (k >= 102 && k < 400) {
        samples[0] = sampleAt(dist, sim.q, 2, 0.05);
        p.samples = samples.data();
        p.count = 1;
      }
      const VectorXd& v = sim.step(c, p);
      ASSERT_TRUE(v.allFinite());
      if (c.report().data_changed) (k < 400 ? arrivals : losses) += 1;
      // Its error is unknown (NaN) until the first sample, not |α0|; then the last sample's.
      if (k >= 100) {
        EXPECT_EQ(std::isnan(distance->errorNorm()), k < 102) << k;
      }
      if (k > 0) worst_step = std::max(worst_step, (v - last).lpNorm<Eigen::Infinity>());
      last = v;
    }
    EXPECT_EQ(arrivals, 1);
    EXPECT_EQ(losses, 1);
    if (transition == Transition::Task) {
      EXPECT_LE(worst_step, bound);
    } else {
      EXPECT_GT(worst_step, 2 * bound) << "the plain law should jump where the blend does not";
    }
  }
}

TEST(ControllerDistances, OldProximityFramesAreCorrectedToTheCurrentState) {
  const model::Model& m = humanoid();
  const VectorXd q0 = stance(m);
  const ControllerSettings settings = settingsFor();
  Controller c(m, settings, kPairCapacity);
  VectorXd target = q0;
  target.segment(7, m.nq - 7).array() += 0.3;
  c.push(std::make_unique<control::PostureTask>("posture", m, std::vector<int>{}, 2.0, target), 0);
  LinearDistance dist(m, q0, 0.3, 8);
  Sim sim{m, settings.dt, q0};
  std::vector<VectorXd> history;
  std::vector<DistanceSample> samples(1);
  double worst = 0.0;
  for (int k = 0; k < 100; ++k) {
    history.push_back(sim.q);            // history[seq - 1]
    const int age = k < 10 ? 0 : k % 3;  // frames up to two states old
    const std::uint64_t frame_seq = sim.seq - static_cast<std::uint64_t>(age);
    samples[0] = sampleAt(dist, history[frame_seq - 1], 1, 0.05);
    ProximityInput p = sim.noDistances();
    p.state_seq = frame_seq;
    p.samples = samples.data();
    p.count = 1;
    const double truth = dist.at(sim.q);
    sim.step(c, p);
    ASSERT_EQ(c.safety(), SafetyState::Running) << "step " << k;
    ASSERT_EQ(c.correctedCount(), 1);
    const double err = std::abs(c.correctedSamples()[0].distance - truth);
    worst = std::max(worst, err);
    EXPECT_LE(err, 1e-12) << "step " << k << ", frame " << age << " states old";
  }
  std::cout << "first-order correction of old frames (linear distance): worst error " << worst
            << "\n";
}

struct CollisionRun {
  double min_distance = 1e9, final_distance = 0, worst_step = 0;
  int activated_at = -1, max_active = 0;
};

CollisionRun collisionRun(bool with_collision) {
  const model::Model& m = humanoid();
  const VectorXd q0 = stance(m);
  const ControllerSettings settings = settingsFor();
  Controller c(m, settings, kPairCapacity);
  LinearDistance dist(m, q0, 0.10, 11);
  const double activation = 0.05;
  control::CollisionTask::Settings cs;
  cs.rows = 2;
  auto task = std::make_unique<control::CollisionTask>("collision", m.nv, kPairCapacity, cs);
  auto* collision = task.get();
  if (with_collision) c.push(std::move(task), 0);
  // The posture pulls the distance down through the activation distance: q* = q0 − 0.3 g.
  VectorXd tangent = -0.3 * dist.g, target(m.nq);
  model::integrate(m, q0, tangent, 1.0, target);
  c.push(std::make_unique<control::PostureTask>("posture", m, std::vector<int>{}, 1.0, target), 1);
  Sim sim{m, settings.dt, q0};
  std::vector<DistanceSample> samples(3);
  CollisionRun run;
  VectorXd prev = VectorXd::Zero(m.nv);
  for (int k = 0; k < 1200; ++k) {
    samples[0] = sampleAt(dist, sim.q, 4, activation);
    // A far pair, and a culled one (below α but not exact: its gradient is meaningless).
    samples[1] = samples[0];
    samples[1].pair = 5;
    samples[1].distance = 1.0;
    samples[2].pair = 6;
    samples[2].distance = 0.01;
    samples[2].activation = activation;
    samples[2].exact = false;
    samples[2].gradient = nullptr;
    ProximityInput p = sim.noDistances();
    p.samples = samples.data();
    p.count = 3;
    const VectorXd& v = sim.step(c, p);
    EXPECT_EQ(c.safety(), SafetyState::Running);
    if (k > 0) run.worst_step = std::max(run.worst_step, inf(v - prev));
    prev = v;
    const double d = dist.at(sim.q);
    run.min_distance = std::min(run.min_distance, d);
    if (with_collision) {
      run.max_active = std::max(run.max_active, collision->activePairs());
      if (run.activated_at < 0 && collision->activePairs() > 0) run.activated_at = k;
    }
  }
  run.final_distance = dist.at(sim.q);
  return run;
}

TEST(ControllerDistances, CollisionTaskHoldsTheActivationDistance) {
  const control::CollisionTask::Settings cs;
  const double activation = 0.05, hold = activation + cs.release;  // the row's target
  const CollisionRun free = collisionRun(false);
  const CollisionRun run = collisionRun(true);
  std::cout << "collision task: activated at step " << run.activated_at << ", min δ "
            << run.min_distance << " (α " << activation << "), final δ " << run.final_distance
            << " (hold " << hold << "), worst step " << run.worst_step << "; without: final δ "
            << free.final_distance << "\n";
  EXPECT_LT(free.final_distance, activation - 0.1);
  EXPECT_GT(run.activated_at, 0);
  EXPECT_EQ(run.max_active, 1);  // neither the far pair nor the culled one
  EXPECT_GT(run.min_distance, activation - 5e-3);
  EXPECT_NEAR(run.final_distance, hold, 1e-4);
  const ControllerSettings settings = settingsFor();
  EXPECT_LE(run.worst_step, settings.max_acceleration * settings.dt + 1e-12);
}

TEST(ControllerDistances, CollisionRowsOverflowWhenMorePairsAreActive) {
  const model::Model& m = humanoid();
  const VectorXd q0 = stance(m);
  const ControllerSettings settings = settingsFor();
  Controller c(m, settings, kPairCapacity);
  control::CollisionTask::Settings cs;
  cs.rows = 1;
  auto task = std::make_unique<control::CollisionTask>("collision", m.nv, kPairCapacity, cs);
  auto* collision = task.get();
  c.push(std::move(task), 0);
  c.push(std::make_unique<control::PostureTask>("posture", m, std::vector<int>{}, 1.0, q0), 1);
  LinearDistance a(m, q0, 0.02, 1), b(m, q0, 0.03, 2);
  Sim sim{m, settings.dt, q0};
  std::vector<DistanceSample> samples(2);
  samples[0] = sampleAt(a, sim.q, 1, 0.05);
  samples[1] = sampleAt(b, sim.q, 2, 0.05);
  ProximityInput p = sim.noDistances();
  p.samples = samples.data();
  p.count = 2;
  sim.step(c, p);
  EXPECT_EQ(collision->activePairs(), 2);
  EXPECT_EQ(collision->overflow(), 1);
  EXPECT_EQ(collision->overflowTotal(), 1);
  // The single row holds the closer pair.
  ASSERT_EQ(collision->constraintRows().rows(), 1);
  EXPECT_TRUE(collision->constraintRows().used(0));
  EXPECT_EQ(collision->constraintRows().key(0), 1u);
}

}  // namespace
}  // namespace clearance

namespace clearance {
namespace {

// Rows full: a pair that comes in closer to its own α by the hand-over margin than the pair
// holding the row takes the row (the other stays active without one); one that is not closer by
// that margin waits, counted as overflow.
TEST(ControllerDistances, ACloserPairTakesTheRowOfAFartherOne) {
  const model::Model& m = humanoid();
  const VectorXd q0 = stance(m);
  const ControllerSettings settings = settingsFor();
  for (const double b_offset : {-0.003, -0.0005}) {
    Controller c(m, settings, kPairCapacity);
    control::CollisionTask::Settings cs;
    cs.rows = 1;
    auto task = std::make_unique<control::CollisionTask>("collision", m.nv, kPairCapacity, cs);
    auto* collision = task.get();
    c.push(std::move(task), 0);
    c.push(std::make_unique<control::PostureTask>("posture", m, std::vector<int>{}, 1.0, q0), 1);
    LinearDistance a(m, q0, 0.035, 1);
    Sim sim{m, settings.dt, q0};
    std::vector<DistanceSample> samples(2);
    ProximityInput p = sim.noDistances();
    p.samples = samples.data();
    p.count = 1;
    for (int k = 0; k < 10; ++k) {  // 0.05 s: a holds the row, still below α
      samples[0] = sampleAt(a, sim.q, 1, 0.05);
      p.state_seq = sim.seq;
      sim.step(c, p);
    }
    ASSERT_EQ(collision->constraintRows().key(0), 1u);
    const double a_now = a.at(sim.q);
    ASSERT_LT(a_now + b_offset, 0.05) << "b must enter below its activation";
    LinearDistance b(m, sim.q, a_now + b_offset, 2);
    samples[0] = sampleAt(a, sim.q, 1, 0.05);
    samples[1] = sampleAt(b, sim.q, 2, 0.05);
    p.count = 2;
    p.state_seq = sim.seq;
    sim.step(c, p);
    EXPECT_EQ(c.safety(), SafetyState::Running);
    EXPECT_EQ(collision->activePairs(), 2) << b_offset;
    const bool closer = b_offset < -control::CollisionTask::kHandOverMargin;
    EXPECT_EQ(collision->constraintRows().key(0), closer ? 2u : 1u) << b_offset;
    EXPECT_EQ(collision->overflow(), 1) << "one active pair is without a row either way";
    EXPECT_TRUE(c.command().allFinite());
  }
}

}  // namespace
}  // namespace clearance

namespace clearance {
namespace {

/// The scalar collision row (eq. 14-16) after one update with pairs 0 and 1 at depths `a`, `b`
/// below α (0: outside), gradients e_0 and e_1 over nv = 6.
struct ScalarRow {
  control::CollisionTask task{"collision", 6, 4, [] {
                                control::CollisionTask::Settings s;
                                s.form = control::CollisionTask::Form::Scalar;
                                return s;
                              }()};
  Eigen::VectorXd g0 = Eigen::VectorXd::Unit(6, 0), g1 = Eigen::VectorXd::Unit(6, 1);
  double time = 0.0;
  Eigen::VectorXd update(double a, double b) {
    const double alpha = 0.01;
    DistanceSample s[2];
    s[0].pair = 0;
    s[0].distance = alpha - a;
    s[1].pair = 1;
    s[1].distance = b > 0 ? alpha - b : alpha + 1e-3;
    for (int k = 0; k < 2; ++k) {
      s[k].activation = alpha;
      s[k].exact = true;
    }
    s[0].gradient = g0.data();
    s[1].gradient = g1.data();
    control::TaskContext c;
    c.samples = s;
    c.sample_count = 2;
    c.dt = 0.005;
    c.time = time;
    time += c.dt;
    task.update(c);
    return task.jacobian().row(0).transpose();
  }
};

double angle(const Eigen::VectorXd& u, const Eigen::VectorXd& v) {
  return std::acos(std::clamp(u.dot(v) / (u.norm() * v.norm()), -1.0, 1.0));
}

TEST(ScalarCollisionRow, TurnsGraduallyWhenEveryPairSitsNearAlpha) {
  ScalarRow row;
  row.update(1e-3, 0.0);
  const Eigen::VectorXd at_alpha = row.update(2e-7, 0.0);  // pair 0 nearly back at α
  EXPECT_NEAR(angle(at_alpha, -row.g0), 0.0, 1e-12);
  // Pair 1 enters 2e-5 m deep: ∇V/(2√V) is now almost −e_1, 90° away. The row turns by
  // √V/kScalarBlendDepth (2 %) of the way in this cycle, not all of it.
  const Eigen::VectorXd entered = row.update(2e-7, 2e-5);
  std::cout << "[ scalar row ] turned " << angle(at_alpha, entered) << " rad in one cycle\n";
  EXPECT_LT(angle(at_alpha, entered), 0.05);
  EXPECT_GT(angle(at_alpha, entered), 0.0);
  EXPECT_NEAR(entered.norm(), 1.0, 1e-6);  // the length of ∇V/(2√V): unit gradients
  // Deep, the row is ∇V/(2√V) itself: both pairs 2 mm in, equal weights.
  Eigen::VectorXd deep;
  for (int k = 0; k < 3; ++k)
    deep = row.update(2e-3, 2e-3);
  EXPECT_LE((deep - (-(row.g0 + row.g1) / std::sqrt(2.0))).norm(), 1e-12);
}

}  // namespace
}  // namespace clearance

namespace clearance {
namespace {

// A fast approach (a posture target 0.6 rad along −∇δ at gain 8) that the safety floor must stop:
// the braking that meets it is constant, so the last cycle of the stop changes δ̇ no more than the
// others (v²/(2 room) met only half of the one-cycle stop where room = v·dt, and the last cycle
// took twice the step of the others).
TEST(ControllerDistances, AStopAtTheBrakingFloorEndsWithoutALargerLastStep) {
  const model::Model& m = humanoid();
  const VectorXd q0 = stance(m);
  ControllerSettings settings = settingsFor();
  Controller c(m, settings, kPairCapacity);
  LinearDistance dist(m, q0, 0.06, 17);
  const double activation = 0.05;
  control::CollisionTask::Settings cs;
  cs.rows = 1;
  c.push(std::make_unique<control::CollisionTask>("collision", m.nv, kPairCapacity, cs), 0);
  VectorXd tangent = -0.6 * dist.g, target(m.nq);
  model::integrate(m, q0, tangent, 1.0, target);
  c.push(std::make_unique<control::PostureTask>("posture", m, std::vector<int>{}, 8.0, target), 1);
  Sim sim{m, settings.dt, q0};
  std::vector<double> rate;  // δ̇ per cycle, below α
  double previous = dist.at(sim.q), lowest = 1e9;
  for (int k = 0; k < 600; ++k) {
    DistanceSample s = sampleAt(dist, sim.q, 4, activation);
    ProximityInput p = sim.noDistances();
    p.samples = &s;
    p.count = 1;
    sim.step(c, p);
    const double d = dist.at(sim.q);
    if (d < activation) rate.push_back((d - previous) / settings.dt);
    previous = d;
    lowest = std::min(lowest, d);
  }
  // The stop: from α down to the lowest point, δ̇ rises from about −v_a to 0.
  std::vector<double> steps;
  for (std::size_t k = 1; k < rate.size() && rate[k - 1] < 0; ++k)
    steps.push_back(rate[k] - rate[k - 1]);
  ASSERT_GE(steps.size(), 4u) << "the stop took too few cycles to compare";
  const double last = steps.back();
  std::vector<double> sorted(steps.begin(), steps.end() - 1);
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[sorted.size() / 2];
  std::cout << "stop at the floor: " << steps.size() << " cycles, Δδ̇ median " << median
            << " m/s, last " << last << " m/s, lowest δ " << lowest << " (α " << activation
            << ")\n";
  EXPECT_GT(median, 0.0);
  EXPECT_LE(last, 1.2 * sorted.back());
}

// A stack change outputs q̇(τ⁻) and puts the rest of its solve into the joint-space blend, whose
// component along the constraint rows goes at the next cycle. A braking row's step of the change
// cycle then came out together with the next cycle's (JVRC-1's head-gripper approach: 0.19
// rad/s). holdOneCycle takes back the step the change cycle's reference holds, so that the row
// asks what it asked the cycle before and its braking resumes one step at a time.
TEST(ConstraintRows, HoldOneCycleMovesTheBrakingBackByOneCycle) {
  constexpr double kRate = 10.0, kDt = 0.005, kStep = kRate * kDt;
  control::ConstraintRows rows(1, 1);
  ASSERT_TRUE(rows.update(0, true, false, 0.0));
  ASSERT_EQ(rows.assign(0, 1.0, 0.0), 0);
  // Nothing to take back on the cycle of the assignment: its reference is the velocity itself.
  const double r0 = rows.reference(0, 0.0, kRate, kDt);
  EXPECT_EQ(r0, 1.0);
  Eigen::VectorXd references(1);
  references << r0;
  rows.holdUsedRows(references);
  EXPECT_EQ(references[0], r0);
  const double r1 = rows.reference(0, 0.0, kRate, kDt);
  EXPECT_NEAR(r0 - r1, kStep, 1e-15);
  // The change cycle: its reference asks one more step, which the hold takes back.
  const double r2 = rows.reference(0, 0.0, kRate, kDt);
  const double back = rows.holdOneCycle(0);
  EXPECT_NEAR(back, kStep, 1e-15);
  EXPECT_NEAR(r2 + back, r1, 1e-15);
  EXPECT_EQ(rows.holdOneCycle(0), 0.0);  // a second hold in that cycle takes nothing more back
  // Then one step a cycle again, from where the row stood before the change.
  const double r3 = rows.reference(0, 0.0, kRate, kDt);
  EXPECT_NEAR(r2 + back - r3, kStep, 1e-15);
  const double r4 = rows.reference(0, 0.0, kRate, kDt);
  EXPECT_NEAR(r3 - r4, kStep, 1e-15);
}

// The rate of a row's first relaxation is measured at its assignment, on the level as it was
// before the row joined it; the next call caps that relaxation by its own rate, measured on the
// level that holds the row (the humanoid's elbow joining two collision rows took the level's σ
// from 0.48 to 0.048, and the first step at the old rate stepped the wrist roll by 0.21 rad/s).
// What the assignment call's kept rate demanded stands, and a larger later rate changes nothing.
TEST(ConstraintRows, TheFirstRelaxationTakesTheRateOfTheLevelThatHoldsTheRow) {
  constexpr double kDt = 0.005;
  auto assigned = [](control::ConstraintRows& rows) {
    EXPECT_TRUE(rows.update(0, true, false, 0.0));
    EXPECT_EQ(rows.assign(0, 1.0, 0.0), 0);
  };
  {  // the level's σ fell: the first step is the next call's
    control::ConstraintRows rows(1, 1);
    assigned(rows);
    const double r0 = rows.reference(0, 0.0, 10.0, kDt);
    EXPECT_EQ(r0, 1.0);  // the velocity the constraint has
    const double r1 = rows.reference(0, 0.0, 1.0, kDt);
    EXPECT_NEAR(r0 - r1, 1.0 * kDt, 1e-15);
    // A stack change in that cycle takes back the capped step, not the assignment call's.
    EXPECT_NEAR(rows.holdOneCycle(0), 1.0 * kDt, 1e-15);
    const double r2 = rows.reference(0, 0.0, 1.0, kDt);
    EXPECT_NEAR(r0 - r2, 1.0 * kDt, 1e-15);
    EXPECT_NEAR(r2 - rows.reference(0, 0.0, 1.0, kDt), 1.0 * kDt, 1e-15);
  }
  {  // the share stopping in time demanded stands
    control::ConstraintRows rows(1, 1);
    assigned(rows);
    const double r0 = rows.reference(0, 0.0, 10.0, kDt, 6.0);
    const double r1 = rows.reference(0, 0.0, 1.0, kDt);
    EXPECT_NEAR(r0 - r1, 6.0 * kDt, 1e-15);
  }
  {  // a larger rate at the next call does not enlarge the first step
    control::ConstraintRows rows(1, 1);
    assigned(rows);
    const double r0 = rows.reference(0, 0.0, 2.0, kDt);
    const double r1 = rows.reference(0, 0.0, 20.0, kDt);
    EXPECT_NEAR(r0 - r1, 2.0 * kDt, 1e-15);
    EXPECT_NEAR(r1 - rows.reference(0, 0.0, 20.0, kDt), 20.0 * kDt, 1e-15);
  }
  {  // a row re-assigned later is capped again; one that stays is not
    control::ConstraintRows rows(1, 1);
    assigned(rows);
    rows.reference(0, 0.0, 1.0, kDt);
    rows.reference(0, 0.0, 1.0, kDt);
    const double r2 = rows.reference(0, 0.0, 10.0, kDt);
    EXPECT_NEAR(r2 - rows.reference(0, 0.0, 0.5, kDt), 10.0 * kDt, 1e-15);
  }
}

// A pair that takes its row below its braking floor (inside α already, as the pairs of
// `two_contacts` do) is past the bound braking keeps: a slow approach there stops within
// 0.05 mm of where it is, over a few cycles, instead of in one (a one-cycle stop of a 0.8 mm/s
// approach on a level of σ = 0.003 stepped the humanoid's q̇ by 0.115 rad/s).
TEST(ControllerDistances, ASlowApproachBelowTheFloorStopsOverSeveralCycles) {
  const model::Model& m = humanoid();
  const VectorXd q0 = stance(m);
  ControllerSettings settings = settingsFor();
  Controller c(m, settings, kPairCapacity);
  const double activation = 0.032, start = 0.03;  // 2 mm inside α, below its floor
  LinearDistance dist(m, q0, start, 23);
  // A weak gradient: the row's own braking rate (q̈_max share × ‖∇δ‖) is small, so that the
  // floor's demand, not the row's rate, would decide a one-cycle stop.
  const VectorXd direction = dist.g;
  dist.g *= 0.004;
  // A posture pulling the pair in along the gradient, then the collision task above it.
  VectorXd tangent = -0.8 * direction, target(m.nq);
  model::integrate(m, q0, tangent, 1.0, target);
  c.push(std::make_unique<control::PostureTask>("posture", m, std::vector<int>{}, 0.5, target), 1);
  Sim sim{m, settings.dt, q0};
  auto stepWith = [&] {
    DistanceSample s = sampleAt(dist, sim.q, 4, activation);
    ProximityInput p = sim.noDistances();
    p.samples = &s;
    p.count = 1;
    sim.step(c, p);
  };
  for (int k = 0; k < 100; ++k)
    stepWith();
  double previous = dist.at(sim.q);
  stepWith();
  const double closing = (previous - dist.at(sim.q)) / settings.dt;
  ASSERT_GT(closing, 5e-4);
  ASSERT_LT(closing * settings.dt, 5e-5);  // slow enough to stop within the slack
  control::CollisionTask::Settings cs;
  cs.rows = 1;
  c.push(std::make_unique<control::CollisionTask>("collision", m.nv, kPairCapacity, cs), 0);
  previous = dist.at(sim.q);
  const double at_push = previous;
  double lowest = previous, largest_change = 0.0, last_rate = -closing;
  int closing_cycles = 0;
  for (int k = 0; k < 20; ++k) {
    stepWith();
    const double d = dist.at(sim.q), rate = (d - previous) / settings.dt;
    largest_change = std::max(largest_change, std::abs(rate - last_rate));
    closing_cycles += rate < 0 ? 1 : 0;
    lowest = std::min(lowest, d);
    previous = d;
    last_rate = rate;
  }
  std::cout << "below the floor: closing at " << closing << " m/s, " << closing_cycles
            << " cycles closing after the push, " << (at_push - lowest) * 1e3
            << " mm deeper, largest change of the closing speed " << largest_change << " m/s\n";
  EXPECT_GE(closing_cycles, 3);
  EXPECT_LT(largest_change, 0.6 * closing);
  EXPECT_LT(at_push - lowest, 5e-5 + 2 * closing * settings.dt);
  EXPECT_GT(dist.at(sim.q), at_push);  // then the row lifts it toward α
}

}  // namespace
}  // namespace clearance
