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
  key_row_.assign(static_cast<std::size_t>(pair_capacity), -1);
  row_key_.assign(static_cast<std::size_t>(settings.rows), -1);
  row_sample_.assign(static_cast<std::size_t>(settings.rows), -1);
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
  if (active_ > 0) {
    const DistanceSample& s = c.samples[candidates_[0]];
    closest_margin_ = s.distance - influence(s);
  }
  // A pair keeps its row while it stays within its influence distance, so that a row means the
  // same pair from one cycle to the next (the solver's warm start is by row). Pairs that left
  // free their rows; the closest pairs without one take free rows, or the row of a held pair
  // farther than them by kHandOverMargin.
  for (int r = 0; r < rows(); ++r)
    row_sample_[static_cast<std::size_t>(r)] = -1;
  for (int i : candidates_) {
    const int r = key_row_[c.samples[i].pair];
    if (r >= 0) row_sample_[static_cast<std::size_t>(r)] = i;
  }
  for (int r = 0; r < rows(); ++r) {
    auto& key = row_key_[static_cast<std::size_t>(r)];
    if (key >= 0 && row_sample_[static_cast<std::size_t>(r)] < 0) {
      key_row_[static_cast<std::size_t>(key)] = -1;
      key = -1;
    }
  }
  overflow_ = 0;
  for (int i : candidates_) {
    const DistanceSample& s = c.samples[i];
    if (key_row_[s.pair] >= 0) continue;
    int row = -1;
    for (int r = 0; r < rows() && row < 0; ++r)
      if (row_key_[static_cast<std::size_t>(r)] < 0) row = r;
    if (row < 0) {
      int farthest = -1;
      double far = -std::numeric_limits<double>::infinity();
      for (int r = 0; r < rows(); ++r) {
        const double d = c.samples[row_sample_[static_cast<std::size_t>(r)]].distance;
        if (d > far) far = d, farthest = r;
      }
      if (farthest >= 0 && s.distance < far - kHandOverMargin) {
        row = farthest;
        key_row_[static_cast<std::size_t>(row_key_[static_cast<std::size_t>(row)])] = -1;
      }
    }
    if (row < 0) {
      ++overflow_;
      continue;
    }
    row_key_[static_cast<std::size_t>(row)] = static_cast<int>(s.pair);
    key_row_[s.pair] = row;
    row_sample_[static_cast<std::size_t>(row)] = i;
  }
  overflow_total_ += overflow_;
  jacobian_.setZero();
  error_.setZero();
  reference_.setZero();
  lower_.setConstant(-std::numeric_limits<double>::infinity());
  upper_.setConstant(std::numeric_limits<double>::infinity());
  for (int r = 0; r < rows(); ++r) {
    const int i = row_sample_[static_cast<std::size_t>(r)];
    if (i < 0) continue;
    const DistanceSample& s = c.samples[i];
    const double di = influence(s);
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
