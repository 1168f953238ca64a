// Self-collision avoidance (eq. 14-18) and distance control (eq. 19).
//
// Regularisation. The row of a pair in eq. 14-16 is J = 2(δ − α)∇δ with reference −λ(δ − α)²: it
// vanishes at δ = α, so the activation of a pair is itself a singularity of the stack. Where J is
// not zero, that row asks exactly δ̇ = −(λ/2)(δ − α), which is also what the normalised row
// (J = ∇δ, reference −(λ/2)(δ − α)) asks, so the task uses the normalised row: no damping is ever
// needed and no permanent offset from α remains (a damped row would let lower tasks hold the pair
// millimetres inside α). Its activation is made continuous by ConstraintRows (eq. 7 per row, with
// a braking relaxation).
#include <algorithm>
#include <cmath>
#include <limits>

#include "clearance/control/controller.hpp"
#include "clearance/control/tasks.hpp"

namespace clearance::control {
namespace {

/// The sample of a pair this cycle, or nullptr.
const DistanceSample* findSample(const TaskContext& c, PairKey key) {
  for (int i = 0; i < c.sample_count; ++i)
    if (c.samples[i].pair == key) return &c.samples[i];
  return nullptr;
}

double taskVelocity(const TaskContext& c, const Eigen::Ref<const Eigen::VectorXd>& j) {
  return c.previous_command ? j.dot(*c.previous_command) : 0.0;
}

/// Safety over smoothness (a row's braking rate is the larger of brakingRate and this one): a
/// row whose reference still carries an approach (regulation + offset < 0 along ∇δ: the pair
/// closes at v) brakes at least hard enough to stop it within the bound the controller promises
/// below α: v_a·dt + v_a²/(2 q̈_max ‖∇δ‖₁) + kPenetrationSlack (a cycle's travel, the hardest stop
/// the joints allow, and a slack), with v_a the closing speed when the pair took its row (or the
/// current one, when faster); at that floor the approach stops in one cycle, and below it within
/// kBelowFloorStop. The floor is the one of the approach speed at α, fixed while the row
/// brakes: measured from the current, falling speed it rose as the pair slowed, and the rate
/// that stops the pair in time escalated from 2.9 to 14 m/s² over four cycles (a 0.36 rad/s
/// step on the humanoid's head-gripper approach).
/// brakingRate's smoother, projected rate applies while it stops the pair in time; alone, it let
/// JVRC-1's wrist fall 2.3 mm below α when the pull re-engaged it. `g1` is ‖∇δ‖₁ of the row.
constexpr double kPenetrationSlack = 1e-3;  // m
/// How much deeper a pair already below its floor may go while its row stops it (m).
constexpr double kBelowFloorStop = 5e-5;
/// The scalar form's row lets go once V = 0 has held this long (s). Its regulation −(λ/2)√V
/// (eq. 16) brings a pair held at α there from below, only asymptotically: 1e-16 m inside α
/// after a few seconds. A perturbation in the last bits (in the distributed run, the occasional
/// frame fresher than the lag the in-process run models) puts it on α for a cycle; released
/// there, the row was pushed straight back, and the two runs of one scenario parted by 1.4 cm.
constexpr double kScalarLeaveConfirm = 0.05;
constexpr double kScalarBlendDepth = 1e-3;  // m of √V
double stoppingRate(double regulation, double offset, double assigned_closing, double distance,
                    double activation, double g1, double max_acceleration, double dt) {
  const double v = -(regulation + offset);
  if (v <= 0 || !(g1 > 0)) return 0.0;
  const double va = std::max(v, assigned_closing);
  const double floor =
      activation - (va * dt + va * va / (2.0 * max_acceleration * g1) + kPenetrationSlack);
  // A pair already below its floor (one that took its row inside α) is past the bound that
  // braking keeps: it stops within kBelowFloorStop of where it is rather than in one cycle
  // (the humanoid's two_contacts: pairs 7.6 mm inside α closing at 0.8 mm/s, on a level of
  // σ = 0.003, where a one-cycle stop stepped q̇ by 0.115 rad/s).
  const double room = distance < floor ? kBelowFloorStop : distance - floor;
  // The deceleration that stops the pair within `room` when each cycle travels at the speed it
  // starts with: v²/(2a) + v·dt/2 = room. It meets v/dt (a stop in one cycle) where room = v·dt;
  // v²/(2 room) met only half of it there, so the last cycle of a stop at the floor took twice
  // the braking step of the others (0.117 rad/s on the humanoid's head-gripper approach).
  return room > v * dt ? v * v / (2.0 * room - v * dt) : v / dt;
}

}  // namespace

CollisionTask::CollisionTask(std::string name, int nv, int pair_capacity, Settings settings)
    : Task(std::move(name), settings.form == Form::Scalar ? 1 : settings.rows, nv, settings.gain),
      settings_(std::move(settings)),
      nv_(nv),
      pairs_(settings_.form == Form::Scalar ? 0 : settings_.rows, pair_capacity),
      scalar_(1, 1, kScalarLeaveConfirm),
      scalar_direction_(Eigen::VectorXd::Zero(nv)),
      scalar_fresh_(Eigen::VectorXd::Zero(nv)),
      filter_(static_cast<std::size_t>(pair_capacity), 1) {
  candidates_.reserve(static_cast<std::size_t>(pair_capacity));
}

void CollisionTask::update(const TaskContext& c) noexcept {
  const double half_gain = 0.5 * gain_;
  // Activation with hysteresis: below α on; the row drives the pair toward α + release and lets
  // it go once past α + release/2 (or when no longer exact), so a pair that lower tasks pull
  // away leaves the task, and one they push in comes back at α, through the braking start.
  const double hold = settings_.release;
  candidates_.clear();
  active_count_ = 0;
  cost_ = 0.0;
  for (int i = 0; i < c.sample_count; ++i) {
    const DistanceSample& s = c.samples[i];
    if (s.pair >= filter_.size() || !filter_[s.pair]) continue;
    const bool usable = s.exact && s.gradient != nullptr;
    if (!pairs_.update(
            s.pair,
            usable && s.distance<s.activation, s.distance> s.activation + 0.5 * settings_.release,
            c.time, !usable))
      continue;
    ++active_count_;
    if (s.distance < s.activation)
      cost_ +=
          weight(s.pair) * (s.distance - s.activation) * (s.distance - s.activation);  // eq. 14
    candidates_.push_back(i);
  }
  jacobian_.setZero();
  reference_.setZero();
  error_.setZero();

  if (settings_.form == Form::Scalar) {
    // e' = √V, J' = ∇V / (2√V) = Σ w_i (δ_i − α_i) ∇δ_i / √V, reference −(λ/2)√V (eq. 14-17),
    // over the pairs below α. A pair enters V with weight δ − α = 0, so J' turns continuously as
    // pairs come and go (a target past α, as the multi form's rows have, would give an entering
    // pair a full share of J' at once: 1.1 rad/s steps were measured at the ball). While V = 0
    // and the dwell holds the row, it keeps its last direction with a zero regulation.
    double V = 0.0;
    for (int i : candidates_) {
      const DistanceSample& s = c.samples[i];
      if (s.distance >= s.activation) continue;
      const double d = s.distance - s.activation;
      V += weight(s.pair) * d * d;
    }
    if (!scalar_.update(0, V > 0, V == 0, c.time)) return;
    const double root = std::sqrt(V);
    if (root > 0) {
      scalar_fresh_.setZero();
      for (int i : candidates_) {
        const DistanceSample& s = c.samples[i];
        if (s.distance >= s.activation) continue;
        scalar_fresh_ +=
            (weight(s.pair) * (s.distance - s.activation) / root) * s.gradientVector(nv_);
      }
      // Near V = 0 the direction ∇V/(2√V) is a ratio of vanishing depths: a pair entering
      // 2e-5 m deep while the last one sat 2e-7 m inside turned it from one pair's gradient to
      // the other's in one cycle and back in the next (0.3 rad/s steps at the ball). Below
      // kScalarBlendDepth of √V the row moves toward the fresh direction by √V/kScalarBlendDepth
      // of the way per cycle; deeper, it is the fresh direction.
      const double beta = std::min(1.0, root / kScalarBlendDepth);
      if (beta >= 1.0 || scalar_direction_.squaredNorm() == 0.0) {
        scalar_direction_ = scalar_fresh_;
      } else {
        const double length = scalar_fresh_.norm();
        scalar_direction_ = (1.0 - beta) * scalar_direction_ + beta * scalar_fresh_;
        const double n = scalar_direction_.norm();
        if (n > 0) scalar_direction_ *= length / n;
      }
    }
    double closest = std::numeric_limits<double>::infinity(), its_activation = 0.0;
    for (int i : candidates_) {
      if (c.samples[i].distance < closest) {
        closest = c.samples[i].distance;
        its_activation = c.samples[i].activation;
      }
    }
    jacobian_.row(0) = scalar_direction_.transpose();
    const double regulation = -half_gain * root;
    scalar_.assign(0, taskVelocity(c, scalar_direction_), regulation);
    error_[0] = root;
    const double stopping =
        stoppingRate(-regulation, -scalar_.offset(0), scalar_.assignedVelocity(0), closest,
                     its_activation,  // ṡ = d√V/dt > 0 closes
                     scalar_direction_.lpNorm<1>(), settings_.max_acceleration, c.dt);
    const double rate =
        std::max(ConstraintRows::brakingRate(scalar_direction_, settings_.max_acceleration,
                                             c.level_singular),
                 stopping);
    reference_[0] = scalar_.reference(0, regulation, rate, c.dt,
                                      ConstraintRows::keptRate(c.level_singular, rate, stopping));
    return;
  }

  // Multi (eq. 18): a row keeps its pair while the pair is active; free rows take the closest
  // active pairs without one. When every row is taken, a pair without one that is closer by
  // kHandOverMargin than the farthest pair holding a row takes that row: a row held by a pair
  // parked at α + release must not leave a faster pair to cross α unchecked (JVRC-1's stress
  // run: five left-arm/hip pairs held the rows while the wrist went 7 mm into the hip).
  std::sort(candidates_.begin(), candidates_.end(), [&](int a, int b) {
    return c.samples[a].distance < c.samples[b].distance ||
           (c.samples[a].distance == c.samples[b].distance &&
            c.samples[a].pair < c.samples[b].pair);
  });
  pairs_.resetOverflow();
  for (int i : candidates_) {
    const DistanceSample& s = c.samples[i];
    if (pairs_.rowOf(s.pair) >= 0) continue;
    const double velocity = taskVelocity(c, s.gradientVector(nv_));
    const double regulation = -half_gain * (s.distance - (s.activation + hold));
    if (pairs_.hasFreeRow()) {
      pairs_.assign(s.pair, velocity, regulation);
      continue;
    }
    // The farthest pair holding a row, by its distance above its own activation.
    int farthest = -1;
    double margin = -std::numeric_limits<double>::infinity();
    for (int r = 0; r < pairs_.rows(); ++r) {
      const DistanceSample* held = findSample(c, pairs_.key(r));
      const double m =
          held ? held->distance - held->activation : std::numeric_limits<double>::infinity();
      if (m > margin) {
        margin = m;
        farthest = r;
      }
    }
    if (farthest >= 0 && s.distance - s.activation < margin - kHandOverMargin)
      pairs_.handOver(pairs_.key(farthest), s.pair, velocity, regulation);
    else
      pairs_.countOverflow();
  }
  for (int r = 0; r < pairs_.rows(); ++r) {
    if (!pairs_.used(r)) continue;
    const DistanceSample* s = findSample(c, pairs_.key(r));
    if (!s) {  // the pair left the frame (an obstacle removed): nothing to hold
      pairs_.update(pairs_.key(r), false, true, c.time, true);
      continue;
    }
    const auto g = s->gradientVector(nv_);
    const double e = s->distance - (s->activation + hold);
    error_[r] = e;
    jacobian_.row(r) = g.transpose();
    const double stopping =
        stoppingRate(-half_gain * e, pairs_.offset(r), -pairs_.assignedVelocity(r), s->distance,
                     s->activation, g.lpNorm<1>(), settings_.max_acceleration, c.dt);
    const double rate = std::max(
        ConstraintRows::brakingRate(g, settings_.max_acceleration, c.level_singular), stopping);
    reference_[r] = pairs_.reference(r, -half_gain * e, rate, c.dt,
                                     ConstraintRows::keptRate(c.level_singular, rate, stopping));
  }
}

void CollisionTask::holdConstraintRows() noexcept {
  (settings_.form == Form::Scalar ? scalar_ : pairs_).holdUsedRows(reference_);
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
  const bool has_sample = s && s->gradient;
  // Without its pair the row is zero; the cycle it comes (or goes) changes the stack, which the
  // controller blends (a pushed task whose pair came two frames later stepped q̇ by 0.36 rad/s in
  // the distributed run).
  if (has_sample != had_sample_) data_change_ = has_sample ? 1 : -1;
  had_sample_ = has_sample;
  if (!has_sample) {
    error_[0] = 0.0;
    reference_[0] = 0.0;
    return;
  }
  distance_ = s->distance;
  seen_sample_ = true;
  error_[0] = distance_ - target_;
  jacobian_.row(0) = s->gradientVector(static_cast<int>(jacobian_.cols())).transpose();
  reference_[0] = -0.5 * gain_ * error_[0];
}

long long collisionOverflow(const Controller& controller) noexcept {
  long long overflow = 0;
  for (int i = 0; i < controller.taskCount(); ++i)
    if (const auto* c = dynamic_cast<const CollisionTask*>(&controller.task(i)))
      overflow += c->overflowTotal();
  return overflow;
}

}  // namespace clearance::control
