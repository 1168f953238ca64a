#pragma once
// A scripted kinematic walk (the paper's pattern generator stands in): the feet leapfrog forward,
// the swing foot on a minimum-jerk path with a sin² lift, the centre of mass glides forward and
// sways toward the support foot. Every target comes with its velocity, the feed-forward ṙ of the
// feet and CoM tasks, so their references stay continuous (eq. 7 with ė* = ṙ − λe).

#include <Eigen/Core>

#include "clearance/control/tasks.hpp"
#include "clearance/sequencer/scenario.hpp"

namespace clearance::sequencer {

class WalkPattern {
 public:
  WalkPattern(const WalkSpec& spec, double start_time, control::FrameTask& left,
              control::FrameTask& right, control::CenterOfMassTask& com);
  /// Sets the three tasks' targets at time t. Allocates nothing.
  void update(double t) noexcept;
  bool finished(double t) const { return t >= start_ + spec_.steps * spec_.duration; }
  double endTime() const { return start_ + spec_.steps * spec_.duration; }
  /// The foot that swings in the current step: 0 right, 1 left, -1 none.
  int swinging(double t) const;
  /// The names of the tasks it drives.
  const std::string& leftTask() const { return spec_.left_foot; }
  const std::string& rightTask() const { return spec_.right_foot; }
  const std::string& comTask() const { return spec_.com; }

 private:
  WalkSpec spec_;
  double start_;
  control::FrameTask& left_;
  control::FrameTask& right_;
  control::CenterOfMassTask& com_;
  Eigen::Vector3d left0_, right0_, com0_;
  Eigen::Matrix3d left_R_, right_R_;
};

}  // namespace clearance::sequencer
