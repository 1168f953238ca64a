#include "clearance/control/constraint_rows.hpp"

#include <algorithm>

namespace clearance::control {

ConstraintRows::ConstraintRows(int rows, int keys, double leave_confirm)
    : state_(static_cast<std::size_t>(keys), kInactive),
      since_(static_cast<std::size_t>(keys), 0.0),
      released_at_(static_cast<std::size_t>(keys), -1e9),
      dwell_(static_cast<std::size_t>(keys), kMinDwell),
      leaving_since_(static_cast<std::size_t>(keys), -1.0),
      leave_confirm_(leave_confirm),
      row_of_(static_cast<std::size_t>(keys), -1),
      key_of_(static_cast<std::size_t>(rows), kNone),
      offset_(static_cast<std::size_t>(rows), 0.0),
      assigned_velocity_(static_cast<std::size_t>(rows), 0.0),
      last_change_(static_cast<std::size_t>(rows), 0.0),
      previous_change_(static_cast<std::size_t>(rows), 0.0),
      first_relaxation_(static_cast<std::size_t>(rows), kFirstRelaxationChecked),
      first_kept_step_(static_cast<std::size_t>(rows), 0.0) {}

bool ConstraintRows::update(std::uint32_t key, bool enter, bool leave, double time,
                            bool lost) noexcept {
  char& s = state_[key];
  if (s == kInactive && enter && !leave) {
    s = kActive;
    since_[key] = time;
    dwell_[key] = time - released_at_[key] < kChatterWindow ? std::min(2 * dwell_[key], kMaxDwell)
                                                            : kMinDwell;
  }
  double& leaving = leaving_since_[key];
  if (s != kActive || !leave)
    leaving = -1.0;
  else if (leaving < 0.0)
    leaving = time;
  const bool confirmed = leaving >= 0.0 && time - leaving >= leave_confirm_ - 1e-9;
  if (s == kActive && (lost || (confirmed && time - since_[key] >= dwell_[key]))) {
    released_at_[key] = time;
    leaving = -1.0;
    s = kInactive;
    if (row_of_[key] >= 0) {
      key_of_[static_cast<std::size_t>(row_of_[key])] = kNone;
      ++changes_.released;
    }
    row_of_[key] = -1;
  }
  return s == kActive;
}

int ConstraintRows::assign(std::uint32_t key, double velocity, double regulation) noexcept {
  if (row_of_[key] >= 0) return row_of_[key];
  for (std::size_t r = 0; r < key_of_.size(); ++r) {
    if (key_of_[r] != kNone) continue;
    startRow(r, key, velocity, regulation);
    ++changes_.assigned;
    return static_cast<int>(r);
  }
  countOverflow();
  return -1;
}

bool ConstraintRows::hasFreeRow() const noexcept {
  return std::find(key_of_.begin(), key_of_.end(), kNone) != key_of_.end();
}

int ConstraintRows::handOver(std::uint32_t victim, std::uint32_t key, double velocity,
                             double regulation) noexcept {
  const int row = row_of_[victim];
  if (row < 0 || row_of_[key] >= 0) return row_of_[key];
  row_of_[victim] = -1;
  startRow(static_cast<std::size_t>(row), key, velocity, regulation);
  ++changes_.released;
  ++changes_.assigned;
  return row;
}

void ConstraintRows::startRow(std::size_t row, std::uint32_t key, double velocity,
                              double regulation) noexcept {
  key_of_[row] = key;
  row_of_[key] = static_cast<int>(row);
  offset_[row] = velocity - regulation;
  assigned_velocity_[row] = velocity;
  last_change_[row] = previous_change_[row] = 0.0;
  first_relaxation_[row] = kAssignmentCall;
}

double ConstraintRows::reference(int row, double regulation, double braking_rate, double dt,
                                 double kept_rate) noexcept {
  const auto r = static_cast<std::size_t>(row);
  double& offset = offset_[r];
  const double step = braking_rate * dt;
  previous_change_[r] = last_change_[r];
  if (first_relaxation_[r] == kFirstRelaxationMade) {
    // The relaxation the assignment call made is in this reference: no more than this call's
    // rate allows, measured on the level that now holds the row, but at least its kept share.
    const double first = last_change_[r];
    const double allowed = std::max(step, first_kept_step_[r]);
    if (std::abs(first) > allowed) {
      const double kept = first > 0 ? allowed : -allowed;
      offset -= first - kept;
      previous_change_[r] = kept;
    }
  }
  if (first_relaxation_[r] == kAssignmentCall) first_kept_step_[r] = kept_rate * dt;
  if (first_relaxation_[r] != kFirstRelaxationChecked) --first_relaxation_[r];
  const double out = regulation + offset;
  const double before = offset;
  offset = offset > step ? offset - step : (offset < -step ? offset + step : 0.0);
  last_change_[r] = offset - before;
  return out;
}

double ConstraintRows::holdOneCycle(int row) noexcept {
  const auto r = static_cast<std::size_t>(row);
  const double back = -previous_change_[r];
  offset_[r] += back;
  previous_change_[r] = 0.0;
  return back;
}

void ConstraintRows::holdUsedRows(Eigen::Ref<Eigen::VectorXd> references) noexcept {
  for (int r = 0; r < rows(); ++r)
    if (used(r)) references[r] += holdOneCycle(r);
}

double ConstraintRows::brakingRate(const Eigen::Ref<const Eigen::VectorXd>& j,
                                   double max_acceleration, double level_singular) {
  const double inf = j.cwiseAbs().maxCoeff();
  if (!(inf > 0)) return 0.0;
  const double unprojected = kBrakingShare * max_acceleration * j.squaredNorm() / inf;
  // A level that was empty in the previous cycle has no σ yet: a lone row's is ‖j‖₂.
  const double sigma = level_singular > 0 ? level_singular : j.norm();
  return std::min(unprojected, kBrakingShare * max_acceleration * sigma);
}

}  // namespace clearance::control
