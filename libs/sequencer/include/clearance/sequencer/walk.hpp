#pragma once
// A scripted kinematic walk (the paper's pattern generator stands in): the feet leapfrog forward,
// the swing foot on a minimum-jerk path with a sin² lift, the centre of mass glides forward and
// sways toward the support foot. Every target comes with its velocity, the feed-forward ṙ of the
// feet and CoM tasks, so their references stay continuous (eq. 7 with ė* = ṙ − λe).
//
// The pattern runs on its own clock, which advances at the share of the stack's motion that the
// controller sends (StepReport::motion_share). When it scales q̇ uniformly to the joint velocity
// limits, every task moves at that fraction of the speed it asked, and so does the pattern; when
// it ramps to rest and holds after a fault, the pattern waits. On the scenario's clock the
// pattern ran on without the robot: after a 0.4 s hold mid-walk the feet chased targets 14 cm
// ahead, the support foot among them.

#include <Eigen/Core>

#include "clearance/control/tasks.hpp"
#include "clearance/sequencer/scenario.hpp"

namespace clearance::sequencer {

class WalkPattern {
 public:
  WalkPattern(const WalkSpec& spec, double start_time, control::FrameTask& left,
              control::FrameTask& right, control::CenterOfMassTask& com);
  /// Advances the pattern's clock to scenario time t, at `rate` (in [0, 1]) of the scenario's
  /// since the last update (the controller's last StepReport::motion_share), and sets the three
  /// tasks' targets. Allocates nothing.
  void update(double t, double rate = 1.0) noexcept;
  /// Whether the pattern's last step is done (on the pattern's clock).
  bool finished() const { return elapsed_ >= spec_.steps * spec_.duration; }
  /// The foot that swings in the current step: 0 right, 1 left, -1 none.
  int swinging() const;
  /// The names of the tasks it drives.
  const std::string& leftTask() const { return spec_.left_foot; }
  const std::string& rightTask() const { return spec_.right_foot; }
  const std::string& comTask() const { return spec_.com; }

 private:
  WalkSpec spec_;
  double last_t_;         ///< scenario time of the last update (s)
  double elapsed_ = 0.0;  ///< the pattern's clock: time walked since the start (s)
  control::FrameTask& left_;
  control::FrameTask& right_;
  control::CenterOfMassTask& com_;
  Eigen::Vector3d left0_, right0_, com0_;
  Eigen::Matrix3d left_R_, right_R_;
};

}  // namespace clearance::sequencer
