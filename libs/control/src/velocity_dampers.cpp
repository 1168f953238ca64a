// Velocity dampers: collision avoidance as inequality rows of the hierarchical QP.
#include <algorithm>
#include <limits>

#include "clearance/control/tasks.hpp"

namespace clearance::control {

VelocityDamperTask::VelocityDamperTask(std::string name, int nv, int pair_capacity,
                                       Settings settings)
    : Task(std::move(name), settings.rows, nv, 1.0),
      settings_(settings),
      nv_(nv),
      filter_(static_cast<std::size_t>(pair_capacity), 1) {
  makeInequalities();
  candidates_.reserve(static_cast<std::size_t>(pair_capacity));
}

void VelocityDamperTask::update(const TaskContext& c) noexcept {
  candidates_.clear();
  closest_margin_ = 0.0;
  for (int i = 0; i < c.sample_count; ++i) {
    const DistanceSample& s = c.samples[i];
    if (s.pair >= filter_.size() || !filter_[s.pair]) continue;
    if (!s.exact || !s.gradient || !(s.distance < influence(s))) continue;
    candidates_.push_back(i);
  }
  std::sort(candidates_.begin(), candidates_.end(), [&](int a, int b) {
    return c.samples[a].distance < c.samples[b].distance ||
           (c.samples[a].distance == c.samples[b].distance &&
            c.samples[a].pair < c.samples[b].pair);
  });
  active_ = static_cast<int>(candidates_.size());
  const int used = std::min(active_, rows());
  overflow_ = active_ - used;
  overflow_total_ += overflow_;
  jacobian_.setZero();
  error_.setZero();
  reference_.setZero();
  lower_.setConstant(-std::numeric_limits<double>::infinity());
  upper_.setConstant(std::numeric_limits<double>::infinity());
  for (int r = 0; r < used; ++r) {
    const DistanceSample& s = c.samples[candidates_[static_cast<std::size_t>(r)]];
    const double di = influence(s);
    if (r == 0) closest_margin_ = s.distance - di;
    // The interval between the security and influence distances; an influence at or below
    // the security distance leaves no room to brake: the row then only forbids approaching.
    const double ds = security(s.pair);
    const double span = std::max(di - ds, 1e-9);
    jacobian_.row(r) = s.gradientVector(nv_).transpose();
    error_[r] = s.distance - di;
    lower_[r] = -damping(s.pair) * (s.distance - ds) / span;
    reference_[r] = std::max(lower_[r], 0.0);  // the projection solver's reading: stop or leave
  }
}

}  // namespace clearance::control
