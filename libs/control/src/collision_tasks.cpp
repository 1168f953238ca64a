// Self-collision avoidance (eq. 14-18) and distance control (eq. 19).
//
// Regularisation. The row of a pair in eq. 14-16 is J = 2(δ − α)∇δ with reference −λ(δ − α)²: it
// vanishes at δ = α, so the activation of a pair is itself a singularity of the stack. Where J is
// not zero, that row asks exactly δ̇ = −(λ/2)(δ − α), which is also what the normalised row
// (J = ∇δ, reference −(λ/2)(δ − α)) asks, so the task uses the normalised row: no damping is ever
// needed and no permanent offset from α remains (a damped row would let lower tasks hold the pair
// millimetres inside α). The normalised row has full strength from the first cycle, so its
// activation is handled like a task push (eq. 7): at activation the row asks the task velocity the
// pair already has (ė(τ) = ∇δ·q̇(τ⁻)), which leaves q̇ unchanged, and the difference to the
// regulation reference shrinks linearly at the largest rate the acceleration bound q̈_max allows a
// minimum-norm solution along ∇δ: a = q̈_max ‖∇δ‖₂² / ‖∇δ‖∞. The pair brakes as hard as the
// robot may, instead of over 1/μ.
#include <algorithm>
#include <cmath>

#include "clearance/control/tasks.hpp"

namespace clearance::control {
namespace {

/// A sample's gradient as a row, or nullptr when it cannot be used.
const DistanceSample* findSample(const TaskContext& c, PairKey key) {
  for (int i = 0; i < c.sample_count; ++i)
    if (c.samples[i].pair == key) return &c.samples[i];
  return nullptr;
}

double relaxTowardZero(double value, double step) {
  if (value > step) return value - step;
  if (value < -step) return value + step;
  return 0.0;
}

constexpr char kInactive = 0, kActive = 1, kHasRow = 2;

}  // namespace

CollisionTask::CollisionTask(std::string name, int nv, int pair_capacity, Settings settings)
    : Task(std::move(name), settings.form == Form::Scalar ? 1 : settings.rows, nv, settings.gain),
      settings_(settings),
      nv_(nv),
      slots_(static_cast<std::size_t>(settings.form == Form::Scalar ? 0 : settings.rows)),
      filter_(static_cast<std::size_t>(pair_capacity), 1),
      active_(static_cast<std::size_t>(pair_capacity), kInactive) {
  candidates_.reserve(static_cast<std::size_t>(pair_capacity));
}

double CollisionTask::brakingRate(const Eigen::Ref<const Eigen::VectorXd>& g) const {
  const double inf = g.cwiseAbs().maxCoeff();
  if (!(inf > 0)) return 0.0;
  // 0.9: leave a tenth of the acceleration budget to the other tasks' own changes.
  return 0.9 * settings_.max_acceleration * g.squaredNorm() / inf;
}

double CollisionTask::errorNorm() const { return cost_; }

void CollisionTask::update(const TaskContext& c) noexcept {
  const double half_gain = 0.5 * gain_;
  const double hold = 0.5 * settings_.release;
  // Activation with hysteresis: below α on, above α + release off.
  candidates_.clear();
  active_count_ = 0;
  cost_ = 0.0;
  for (int i = 0; i < c.sample_count; ++i) {
    const DistanceSample& s = c.samples[i];
    if (s.pair >= active_.size() || !filter_[s.pair]) continue;
    char& state = active_[s.pair];
    const bool usable = s.exact && s.gradient != nullptr;
    if (state == kInactive && usable && s.distance < s.activation) state = kActive;
    if (state != kInactive && (!usable || s.distance > s.activation + settings_.release))
      state = kInactive;
    if (state == kInactive) continue;
    ++active_count_;
    if (s.distance < s.activation)
      cost_ += (s.distance - s.activation) * (s.distance - s.activation);  // eq. 14
    candidates_.push_back(i);
  }
  jacobian_.setZero();
  reference_.setZero();
  error_.setZero();

  if (settings_.form == Form::Scalar) {
    // e' = √V, J' = ∇V / (2√V) = Σ (δ_i − α_i') ∇δ_i / √V, reference −(λ/2)√V (eq. 14-16).
    double V = 0.0;
    for (int i : candidates_) {
      const DistanceSample& s = c.samples[i];
      const double d = s.distance - (s.activation + hold);
      V += d * d;
    }
    if (candidates_.empty() || !(V > 0)) {
      scalar_active_ = false;
      return;
    }
    const double root = std::sqrt(V);
    for (int i : candidates_) {
      const DistanceSample& s = c.samples[i];
      jacobian_.row(0) += ((s.distance - (s.activation + hold)) / root) * s.gradientVector(nv_).transpose();
    }
    const double regulation = -half_gain * root;
    const auto J = jacobian_.row(0).transpose();
    if (!scalar_active_) {
      scalar_active_ = true;
      scalar_offset_ = (c.previous_command ? J.dot(*c.previous_command) : 0.0) - regulation;
    } else {
      scalar_offset_ = relaxTowardZero(scalar_offset_, brakingRate(J) * c.dt);
    }
    error_[0] = root;
    reference_[0] = regulation + scalar_offset_;
    return;
  }

  // Multi (eq. 18): a row keeps its pair while the pair is active; free rows take the closest
  // active pairs without one.
  for (CollisionRow& row : slots_)
    if (row.used && active_[row.pair] == kInactive) row.used = false;
  std::sort(candidates_.begin(), candidates_.end(), [&](int a, int b) {
    return c.samples[a].distance < c.samples[b].distance ||
           (c.samples[a].distance == c.samples[b].distance && c.samples[a].pair < c.samples[b].pair);
  });
  overflow_ = 0;
  for (int i : candidates_) {
    const DistanceSample& s = c.samples[i];
    if (active_[s.pair] == kHasRow) continue;
    CollisionRow* free_row = nullptr;
    for (CollisionRow& row : slots_)
      if (!row.used) {
        free_row = &row;
        break;
      }
    if (!free_row) {
      ++overflow_;
      continue;
    }
    free_row->used = true;
    free_row->pair = s.pair;
    active_[s.pair] = kHasRow;
    const double regulation = -half_gain * (s.distance - (s.activation + hold));
    free_row->offset =
        (c.previous_command ? s.gradientVector(nv_).dot(*c.previous_command) : 0.0) - regulation;
  }
  overflow_total_ += overflow_;
  for (std::size_t k = 0; k < slots_.size(); ++k) {
    CollisionRow& row = slots_[k];
    if (!row.used) continue;
    const DistanceSample* s = findSample(c, row.pair);
    if (!s) continue;
    const auto g = s->gradientVector(nv_);
    const auto r = static_cast<Eigen::Index>(k);
    const double e = s->distance - (s->activation + hold);
    error_[r] = e;
    jacobian_.row(r) = g.transpose();
    reference_[r] = -half_gain * e + row.offset;
    row.offset = relaxTowardZero(row.offset, brakingRate(g) * c.dt);
  }
}

DistanceTask::DistanceTask(std::string name, int nv, PairKey pair, double target, double gain)
    : Task(std::move(name), 1, nv, gain), pair_(pair), target_(target) {}

void DistanceTask::update(const TaskContext& c) noexcept {
  // Eq. 19, V = (δ − α0)² with ė* = −λV, asks δ̇ = −(λ/2)(δ − α0) wherever its row 2(δ − α0)∇δ
  // is not zero. The row vanishes at convergence, where the damping would hand its direction to
  // the levels below through a near-singular projector (a q̇ spike of ~1 rad/s was measured on
  // the humanoid). The normalised row (J = ∇δ, e = δ − α0, reference −(λ/2)e) asks the same
  // and is never singular, so the distance decays as exp(−λt/2) down to the solver's precision.
  jacobian_.setZero();
  const DistanceSample* s = findSample(c, pair_);
  if (!s || !s->gradient) {
    error_[0] = 0.0;
    reference_[0] = 0.0;
    return;
  }
  distance_ = s->distance;
  error_[0] = distance_ - target_;
  jacobian_.row(0) = s->gradientVector(static_cast<int>(jacobian_.cols())).transpose();
  reference_[0] = -0.5 * gain_ * error_[0];
}

}  // namespace clearance::control
