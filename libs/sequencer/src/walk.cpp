#include "clearance/sequencer/walk.hpp"

#include <cmath>

namespace clearance::sequencer {
namespace {

/// Minimum-jerk profile h(s) = 10s³ − 15s⁴ + 6s⁵ and its derivative, s in [0, 1].
double minJerk(double s) {
  return s * s * s * (10 - 15 * s + 6 * s * s);
}
double minJerkRate(double s) {
  return 30 * s * s * (1 - s) * (1 - s);
}

}  // namespace

WalkPattern::WalkPattern(const WalkSpec& spec, double start_time, control::FrameTask& left,
                         control::FrameTask& right, control::CenterOfMassTask& com)
    : spec_(spec),
      last_t_(start_time),
      left_(left),
      right_(right),
      com_(com),
      left0_(left.targetPosition()),
      right0_(right.targetPosition()),
      com0_(com.targetPosition()),
      left_R_(left.targetRotation()),
      right_R_(right.targetRotation()) {}

int WalkPattern::swinging() const {
  if (finished()) return -1;
  const int step = static_cast<int>(elapsed_ / spec_.duration);
  return step % 2 == 0 ? 0 : 1;
}

void WalkPattern::update(double t, double rate) noexcept {
  const double T = spec_.duration, L = spec_.length;
  const double share = std::isfinite(rate) ? std::min(std::max(rate, 0.0), 1.0) : 1.0;
  elapsed_ = std::min(elapsed_ + share * std::max(t - last_t_, 0.0), spec_.steps * T);
  last_t_ = std::max(last_t_, t);
  const double elapsed = elapsed_;
  const int step = std::min(static_cast<int>(elapsed / T), spec_.steps - 1);
  const double s = std::min(std::max((elapsed - step * T) / T, 0.0), 1.0);
  // Step i moves the swing foot (right on even steps) to (i + 1)·L ahead of where it started.
  Eigen::Matrix<double, 6, 1> zero = Eigen::Matrix<double, 6, 1>::Zero();
  const auto footAt = [&](bool right_foot) {
    const Eigen::Vector3d& start = right_foot ? right0_ : left0_;
    // Last step index this foot completed before `step`, and its advance.
    const int own = right_foot ? 0 : 1;
    double from = 0.0;
    for (int i = own; i < step; i += 2)
      from = (i + 1) * L;
    Eigen::Vector3d p = start;
    Eigen::Matrix<double, 6, 1> v = zero;
    const bool swings = step % 2 == own && elapsed < spec_.steps * T;
    p.x() += from;
    if (swings) {
      const double to = (step + 1) * L;
      p.x() = start.x() + from + (to - from) * minJerk(s);
      v[0] = (to - from) * minJerkRate(s) / T;
      const double lift = std::sin(M_PI * s);
      p.z() = start.z() + spec_.height * lift * lift;
      v[2] = spec_.height * M_PI * std::sin(2 * M_PI * s) / T;
    } else if (step % 2 == own) {
      p.x() = start.x() + (step + 1) * L;  // the walk's last step is done
    }
    return std::make_pair(p, v);
  };
  const auto [pr, vr] = footAt(true);
  const auto [pl, vl] = footAt(false);
  right_.setTarget(pr, right_R_, vr);
  left_.setTarget(pl, left_R_, vl);

  // CoM: forward over the whole walk to midway between the final feet; a sway toward the
  // support foot of 30 % of the half-width, zero at the start and end of each step.
  const double D = spec_.steps * T;
  const double final_advance = (spec_.steps - 0.5) * L;
  const double u = elapsed / D;
  Eigen::Vector3d c = com0_, cv = Eigen::Vector3d::Zero();
  c.x() += final_advance * minJerk(u);
  cv.x() = final_advance * minJerkRate(u) / D;
  if (elapsed < D) {
    const double support_y = step % 2 == 0 ? left0_.y() : right0_.y();
    const double amplitude = 0.3 * (support_y - com0_.y());
    const double sway = std::sin(M_PI * s);
    c.y() += amplitude * sway * sway;
    cv.y() = amplitude * M_PI * std::sin(2 * M_PI * s) / T;
  }
  com_.setTarget(c, cv);
}

}  // namespace clearance::sequencer
