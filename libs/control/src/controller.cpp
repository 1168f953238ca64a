#include "clearance/control/controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "clearance/control/hqp_solver.hpp"
#include "clearance/model/kinematics.hpp"

namespace clearance::control {
namespace {

using Clock = std::chrono::steady_clock;

double microseconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

}  // namespace

const char* safetyStateName(SafetyState state) {
  switch (state) {
    case SafetyState::Running:
      return "running";
    case SafetyState::Stopping:
      return "stopping";
    case SafetyState::Holding:
      return "holding";
  }
  return "?";
}

const char* faultName(Fault fault) {
  switch (fault) {
    case Fault::None:
      return "none";
    case Fault::StateStale:
      return "state stale";
    case Fault::StateInvalid:
      return "state invalid";
    case Fault::ProximityStale:
      return "proximity stale";
    case Fault::ProximityInvalid:
      return "proximity invalid";
    case Fault::OutputInvalid:
      return "output invalid";
  }
  return "?";
}

double effectiveStopRamp(const model::Model& model, const ControllerSettings& settings) {
  double vmax = 0.0;
  for (const model::Joint& j : model.joints) {
    if (j.v_index < 0 || j.type == model::JointType::Floating) continue;
    const double limit = j.velocity_limit * settings.velocity_limit_scale;
    if (std::isfinite(limit)) vmax = std::max(vmax, limit);
  }
  // The ramp sheds at most q̈_max·dt per step: it lengthens to ‖q̇_max‖∞ / q̈_max when the
  // configured time is too short for the fastest joint.
  return std::max(settings.stop_ramp, vmax / settings.max_acceleration);
}

Controller::Controller(const model::Model& model, ControllerSettings settings, int pair_capacity,
                       std::unique_ptr<StackSolver> solver)
    : model_(model),
      settings_(settings),
      pair_capacity_(pair_capacity),
      solver_(solver ? std::move(solver)
              : settings.solver == SolverKind::Hqp
                  ? std::unique_ptr<StackSolver>(std::make_unique<HqpSolver>(
                        settings.max_levels + 1, std::max(settings.max_rows, model.nv), model.nv,
                        HqpSettings{settings.damping, settings.hqp_max_iterations}))
                  : std::make_unique<ProjectionSolver>(settings.max_rows, model.nv,
                                                       settings.damping, settings.max_levels + 1)),
      kinematics_(model),
      stack_(settings.max_levels + 1, std::max(settings.max_rows, model.nv), model.nv),
      solve_report_(settings.max_levels + 1),
      velocity_limit_(Eigen::VectorXd::Constant(model.nv, std::numeric_limits<double>::infinity())),
      joint_blend_(Eigen::VectorXd::Zero(model.nv)),
      held_basis_(Eigen::MatrixXd::Zero(settings.max_rows, model.nv)),
      blend_term_(Eigen::VectorXd::Zero(model.nv)),
      dq_(Eigen::VectorXd::Zero(model.nv)),
      q_current_(model.neutralConfiguration()),
      ramp_from_(Eigen::VectorXd::Zero(model.nv)),
      command_(Eigen::VectorXd::Zero(model.nv)),
      previous_(Eigen::VectorXd::Zero(model.nv)),
      nominal_(Eigen::VectorXd::Zero(model.nv)),
      scratch_(Eigen::VectorXd::Zero(std::max(settings.max_rows, model.nv))),
      stack_previous_(Eigen::VectorXd::Zero(model.nv)) {
  if (!(settings.dt > 0)) throw std::invalid_argument("controller: dt must be positive");
  if (settings.staleness_states < 3)
    throw std::invalid_argument("controller: staleness bound must be at least 3 states");
  entries_.reserve(static_cast<std::size_t>(settings.max_tasks));
  offsets_.assign(static_cast<std::size_t>(settings.max_tasks),
                  Eigen::VectorXd::Zero(settings.max_rows));
  corrected_.resize(static_cast<std::size_t>(pair_capacity));
  const auto history = static_cast<std::size_t>(settings.staleness_states + 1);
  history_seq_.assign(history, ~std::uint64_t{0});
  history_q_.assign(history, model.neutralConfiguration());
  for (const model::Joint& j : model.joints) {
    if (j.v_index < 0 || j.type == model::JointType::Floating) continue;
    velocity_limit_[j.v_index] = j.velocity_limit * settings.velocity_limit_scale;
  }
  stop_ramp_ = effectiveStopRamp(model, settings);
  joint_bounds_ = settings.solver == SolverKind::Hqp;
  for (const model::Joint& j : model.joints) {
    if (j.v_index < 0) continue;
    for (int k = 0; k < j.nv(); ++k) {
      VelocityBound b;
      b.v = j.v_index + k;
      const bool floating = j.type == model::JointType::Floating;
      b.q = floating ? -1 : j.q_index;
      b.lower = floating ? -std::numeric_limits<double>::infinity() : j.lower;
      b.upper = floating ? std::numeric_limits<double>::infinity() : j.upper;
      b.velocity = velocity_limit_[b.v];
      velocity_bounds_.push_back(b);
    }
  }
  bound_lo_ = Eigen::VectorXd::Zero(model.nv);
  bound_hi_ = Eigen::VectorXd::Zero(model.nv);
  clamped_.assign(static_cast<std::size_t>(model.nv), 0);
  clamp_value_ = Eigen::VectorXd::Zero(model.nv);
  if (settings.joint_clamping && !(settings.clamp_deceleration > 0 &&
                                   settings.clamp_deceleration <= settings.max_acceleration))
    throw std::invalid_argument("controller: clamp_deceleration must be in (0, max_acceleration]");
}

void Controller::clampAtPositionLimits() noexcept {
  // The fastest a joint may move toward a limit at distance d and still stop on it when it
  // sheds a·dt per step (a: the clamp deceleration): the v whose steps v, v − a·dt, ... cover
  // d, v²/(2a) + v·dt/2 = d; and never past the limit within one step, d/dt. The two meet at
  // v = a·dt, so the last step to rest is a·dt too (the continuous sqrt(2 a d) would end with a
  // larger one).
  constexpr int kPasses = 3;
  const double a = settings_.clamp_deceleration, dt = settings_.dt;
  const double half = 0.5 * a * dt;
  const auto stopping = [&](double d) {
    d = std::max(d, 0.0);
    return std::min(std::sqrt(half * half + 2.0 * a * d) - half, d / dt);
  };
  std::fill(clamped_.begin(), clamped_.end(), 0);
  int clamped = 0;
  for (int pass = 0; pass < kPasses; ++pass) {
    int fresh = 0;
    for (const VelocityBound& b : velocity_bounds_) {
      if (b.q < 0 || clamped_[static_cast<std::size_t>(b.v)]) continue;
      const double v = command_[b.v] + blend_term_[b.v];  // what the robot would be sent
      const double q = q_current_[b.q];
      double fixed = v;
      if (v > 0 && std::isfinite(b.upper)) fixed = std::min(v, stopping(b.upper - q));
      if (v < 0 && std::isfinite(b.lower)) fixed = std::max(v, -stopping(q - b.lower));
      if (fixed == v) continue;
      clamped_[static_cast<std::size_t>(b.v)] = 1;
      clamp_value_[b.v] = fixed - blend_term_[b.v];
      ++fresh;
    }
    if (fresh == 0) break;
    clamped += fresh;
    // Solve again with the fixed joints taken out of every level: their columns are zero and
    // their (fixed) contribution moves to the references. The solver reads the stack without
    // changing it, so the assembled levels are edited in place; a column zeroed in an earlier
    // pass contributes nothing again.
    for (int l = 0; l < stack_.count; ++l) {
      LevelStack::Level& L = stack_.levels[static_cast<std::size_t>(l)];
      for (Eigen::Index v = 0; v < command_.size(); ++v) {
        if (!clamped_[static_cast<std::size_t>(v)]) continue;
        L.r.head(L.rows) -= L.J.col(v).head(L.rows) * clamp_value_[v];
        L.J.col(v).head(L.rows).setZero();
      }
    }
    solver_->solve(stack_, command_, solve_report_);
    for (Eigen::Index v = 0; v < command_.size(); ++v)
      if (clamped_[static_cast<std::size_t>(v)]) command_[v] = clamp_value_[v];
  }
  report_.clamped_joints = clamped;
  if (clamped > 0) ++clamped_steps_;
}

void Controller::setJointBounds(const Eigen::VectorXd& carried) noexcept {
  // Position limits as velocity bounds (q̇ ≥ k (q_min − q): a limit is approached no faster
  // than exponentially), velocity limits, and the acceleration bound |q̇ − q̇(τ⁻)| ≤ q̈_max·dt on
  // the solver's part of q̇ (q̇ − carried). Where the acceleration bound cannot meet the others
  // (a joint still faster than a limit allows), it wins: the joint decelerates at q̈_max.
  constexpr double kShare = 0.999;  // of q̈_max·dt: rounding never takes a step past it
  const double inf = std::numeric_limits<double>::infinity();
  const double a = kShare * settings_.max_acceleration * settings_.dt;
  const double k = settings_.position_bound_gain;
  for (const VelocityBound& b : velocity_bounds_) {
    double lo = -b.velocity, hi = b.velocity;
    if (b.q >= 0) {
      if (std::isfinite(b.lower)) lo = std::max(lo, k * (b.lower - q_current_[b.q]));
      if (std::isfinite(b.upper)) hi = std::min(hi, k * (b.upper - q_current_[b.q]));
      if (lo > hi) lo = hi = 0.5 * (lo + hi);  // outside a limit: back toward the range
    }
    lo -= carried[b.v];
    hi -= carried[b.v];
    if (settings_.acceleration_bounds) {
      const double from = previous_[b.v] - carried[b.v];
      const double alo = from - a, ahi = from + a;
      if (hi < alo) {
        lo = hi = alo;
      } else if (lo > ahi) {
        lo = hi = ahi;
      } else {
        lo = std::max(lo, alo);
        hi = std::min(hi, ahi);
      }
    }
    bound_lo_[b.v] = std::isfinite(lo) ? lo : -inf;
    bound_hi_[b.v] = std::isfinite(hi) ? hi : inf;
  }
}

void Controller::push(std::unique_ptr<Task> task, int level) {
  if (!task) throw std::invalid_argument("push: no task");
  if (find(task->name()))
    throw std::invalid_argument("push: a task named '" + task->name() + "' is in the stack");
  if (task->jacobian().cols() != model_.nv)
    throw std::invalid_argument("push: task '" + task->name() + "' has a Jacobian of " +
                                std::to_string(task->jacobian().cols()) +
                                " columns, expected nv = " + std::to_string(model_.nv));
  if (static_cast<int>(entries_.size()) >= settings_.max_tasks)
    throw std::invalid_argument(
        "push: the stack holds max_tasks = " + std::to_string(settings_.max_tasks) + " tasks");
  int rows = task->rows(), levels = 1;
  bool level_exists = false;
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    if (entries_[i].level == level) {
      rows += entries_[i].task->rows();
      level_exists = true;
    }
    if (i == 0 || entries_[i].level != entries_[i - 1].level) ++levels;
  }
  if (level_exists) --levels;
  if (rows > settings_.max_rows)
    throw std::invalid_argument("push: level " + std::to_string(level) + " would have " +
                                std::to_string(rows) +
                                " rows, above max_rows = " + std::to_string(settings_.max_rows));
  if (levels > settings_.max_levels)
    throw std::invalid_argument(
        "push: the stack would have " + std::to_string(levels) +
        " levels, above max_levels = " + std::to_string(settings_.max_levels));
  // Keep entries sorted by level, push order within a level; the reserve makes this
  // allocation-free.
  auto at = std::upper_bound(entries_.begin(), entries_.end(), level,
                             [](int l, const Entry& e) { return l < e.level; });
  entries_.insert(at, Entry{std::move(task), level});
  markChange(Change::Update, level);
}

bool Controller::remove(const std::string& name) {
  for (auto it = entries_.begin(); it != entries_.end(); ++it) {
    if (it->task->name() != name) continue;
    const int level = it->level;
    entries_.erase(it);
    markChange(Change::Remove, level);
    return true;
  }
  return false;
}

bool Controller::setLevel(const std::string& name, int level) {
  for (auto it = entries_.begin(); it != entries_.end(); ++it) {
    if (it->task->name() != name) continue;
    Entry moved = std::move(*it);
    entries_.erase(it);
    const int from = moved.level;
    moved.level = level;
    auto at = std::upper_bound(entries_.begin(), entries_.end(), level,
                               [](int l, const Entry& e) { return l < e.level; });
    entries_.insert(at, std::move(moved));
    // A reorder changes priorities: joint-space blend.
    markChange(Change::Remove, std::min(from, level));
    return true;
  }
  return false;
}

void Controller::notifyUpdate(const std::string& name) {
  const int at = name.empty() ? -1 : level(name);
  markChange(Change::Update, at < 0 ? std::numeric_limits<int>::min() : at);
}

void Controller::markChange(Change change, int level) {
  if (change == Change::Remove || pending_ == Change::None) pending_ = change;
  pending_level_ = std::min(pending_level_, level);
}

Task* Controller::find(const std::string& name) const {
  for (const Entry& e : entries_)
    if (e.task->name() == name) return e.task.get();
  return nullptr;
}

int Controller::level(const std::string& name) const {
  for (const Entry& e : entries_)
    if (e.task->name() == name) return e.level;
  return -1;
}

Fault Controller::checkInputs(const StateInput& state, const ProximityInput& proximity) noexcept {
  if (!state.q || state.q->size() != model_.nq || !state.q->allFinite()) return Fault::StateInvalid;
  if (model_.floating_base && std::abs(state.q->segment<4>(3).norm() - 1.0) > 1e-3)
    return Fault::StateInvalid;
  if (have_state_ && state.seq == last_state_seq_) {
    ++state_unchanged_;
  } else {
    state_unchanged_ = 0;
  }
  have_state_ = true;
  last_state_seq_ = state.seq;
  if (state_unchanged_ >= settings_.staleness_states) return Fault::StateStale;
  if (!proximity.valid || proximity.state_seq > state.seq || proximity.count < 0 ||
      proximity.count > pair_capacity_ || (proximity.count > 0 && !proximity.samples))
    return Fault::ProximityInvalid;
  if (state.seq - proximity.state_seq >= static_cast<std::uint64_t>(settings_.staleness_states))
    return Fault::ProximityStale;
  for (int i = 0; i < proximity.count; ++i) {
    const DistanceSample& s = proximity.samples[i];
    if (s.pair >= static_cast<PairKey>(pair_capacity_) || !std::isfinite(s.distance) ||
        !std::isfinite(s.activation))
      return Fault::ProximityInvalid;
    if (s.exact && (!s.gradient || !s.gradientVector(model_.nv).allFinite()))
      return Fault::ProximityInvalid;
  }
  return Fault::None;
}

void Controller::correctSamples(const ProximityInput& proximity,
                                const Eigen::VectorXd& q) noexcept {
  // δ(q) ≈ δ(q_p) + ∇δ·(q ⊖ q_p): a frame N states old is brought to the current state.
  const std::size_t n = history_seq_.size();
  const std::size_t slot = static_cast<std::size_t>(proximity.state_seq % n);
  const bool corrected =
      history_seq_[slot] == proximity.state_seq && proximity.state_seq != last_state_seq_;
  if (corrected) model::difference(model_, history_q_[slot], q, dq_);
  corrected_count_ = proximity.count;
  for (int i = 0; i < proximity.count; ++i) {
    DistanceSample s = proximity.samples[i];
    if (corrected && s.exact) s.distance += s.gradientVector(model_.nv).dot(dq_);
    corrected_[static_cast<std::size_t>(i)] = s;
  }
}

void Controller::assemble(double decay) noexcept {
  stack_.count = 0;
  if (joint_bounds_) {
    LevelStack::Level& B = stack_.levels[0];
    stack_.count = 1;
    B.rows = static_cast<int>(velocity_bounds_.size());
    B.trust_radius = std::numeric_limits<double>::infinity();
    B.goal_damping = 0.0;
    B.J.topRows(B.rows).setZero();
    for (int r = 0; r < B.rows; ++r) {
      const int v = velocity_bounds_[static_cast<std::size_t>(r)].v;
      B.J(r, v) = 1.0;
      B.inequality[static_cast<std::size_t>(r)] = 1;
      B.lower[r] = bound_lo_[v];
      B.upper[r] = bound_hi_[v];
      B.r[r] = 0.0;
    }
  }
  int current = 0;
  bool below_constraint = false, constraint_seen = false;
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const Entry& e = entries_[i];
    if (i == 0 || e.level != current) {
      current = e.level;
      below_constraint = constraint_seen;
      LevelStack::Level& fresh = stack_.levels[static_cast<std::size_t>(stack_.count++)];
      fresh.rows = 0;
      fresh.trust_radius =
          below_constraint ? settings_.trust_radius : std::numeric_limits<double>::infinity();
      fresh.goal_damping = below_constraint ? settings_.goal_damping : 0.0;
      fresh.step_memory = below_constraint ? settings_.goal_step_memory : 0.0;
    }
    if (e.task->isConstraint()) constraint_seen = true;
    LevelStack::Level& L = stack_.levels[static_cast<std::size_t>(stack_.count - 1)];
    const int m = e.task->rows();
    L.J.middleRows(L.rows, m) = e.task->jacobian();
    L.r.segment(L.rows, m) = e.task->reference();
    if (decay != 0.0) L.r.segment(L.rows, m) += decay * offsets_[i].head(m);
    const auto& inequality = e.task->inequality();
    for (int k = 0; k < m; ++k)
      L.inequality[static_cast<std::size_t>(L.rows + k)] =
          inequality.empty() ? 0 : inequality[static_cast<std::size_t>(k)];
    if (!inequality.empty()) {
      L.lower.segment(L.rows, m) = e.task->lower();
      L.upper.segment(L.rows, m) = e.task->upper();
    }
    L.rows += m;
  }
}

void Controller::removeHeldComponent(Eigen::VectorXd& v) noexcept {
  // Modified Gram-Schmidt over the held rows; rows that are zero (free collision rows) or
  // dependent on earlier ones (below kDependent of their norm) add no direction. Entries are in
  // level order, so the levels above the change come first and fill the basis first.
  constexpr double kDependent = 1e-9;
  int count = 0;
  for (const Entry& e : entries_) {
    if (!e.task->keepsOwnContinuity() && e.level >= blend_level_) continue;
    const Eigen::MatrixXd& J = e.task->jacobian();
    for (Eigen::Index r = 0; r < J.rows() && count < held_basis_.rows(); ++r) {
      auto q = held_basis_.row(count);
      q = J.row(r);
      const double norm = q.norm();
      if (!(norm > 0)) continue;
      for (int k = 0; k < count; ++k)
        q -= q.dot(held_basis_.row(k)) * held_basis_.row(k);
      const double rest = q.norm();
      if (!(rest > kDependent * norm)) continue;
      q /= rest;
      v -= q.dot(v) * q.transpose();
      ++count;
    }
  }
}

void Controller::rampDown() noexcept {
  // Linear ramp from the command at detection to zero over the stop ramp, timed from detection.
  const double elapsed = time_ - ramp_start_ + settings_.dt;
  const double duration =
      std::max(stop_ramp_, ramp_from_.lpNorm<Eigen::Infinity>() / settings_.max_acceleration);
  const double factor = std::max(0.0, 1.0 - elapsed / duration);
  command_ = factor * ramp_from_;
  report_.motion_share = 0.0;
  if (factor == 0.0) safety_ = SafetyState::Holding;
}

const Eigen::VectorXd& Controller::step(const StateInput& state,
                                        const ProximityInput& proximity) noexcept {
  report_ = StepReport{};
  const Fault fault = checkInputs(state, proximity);
  if (fault != Fault::None || safety_ == SafetyState::Stopping) {
    if (safety_ == SafetyState::Running) {
      safety_ = SafetyState::Stopping;
      ramp_from_ = previous_;
      ramp_start_ = time_;
      last_fault_ = fault;
      blending_ = false;
    }
    if (safety_ == SafetyState::Stopping) {
      rampDown();
    } else {
      command_.setZero();
      report_.motion_share = 0.0;
    }
    report_.fault = fault;
    report_.safety = safety_;
    previous_ = stack_previous_ = command_;
    time_ += settings_.dt;
    return command_;
  }
  if (safety_ == SafetyState::Holding) {
    // Inputs are good again: resume from rest through the transition law.
    safety_ = SafetyState::Running;
    markChange(Change::Update, std::numeric_limits<int>::min());
  }

  q_current_ = *state.q;
  model::forwardKinematics(model_, kinematics_, q_current_);
  correctSamples(proximity, q_current_);
  const std::size_t slot = static_cast<std::size_t>(state.seq % history_seq_.size());
  history_seq_[slot] = state.seq;
  history_q_[slot] = q_current_;

  TaskContext context;
  context.model = &model_;
  context.kinematics = &kinematics_;
  context.q = &q_current_;
  context.samples = corrected_.data();
  context.sample_count = corrected_count_;
  context.dt = settings_.dt;
  context.time = time_;
  context.previous_command = &stack_previous_;
  ConstraintRows::Changes rows;
  int rows_level = std::numeric_limits<int>::max();
  Change data_change = Change::None;
  int data_level = std::numeric_limits<int>::max();
  int level_index = joint_bounds_ ? 0 : -1, previous_level = 0;
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    Entry& e = entries_[i];
    if (i == 0 || e.level != previous_level) ++level_index;
    previous_level = e.level;
    context.level_singular = solve_report_.min_singular[static_cast<std::size_t>(level_index)];
    e.task->update(context);
    const auto c = e.task->changedRows();
    rows.assigned += c.assigned;
    rows.released += c.released;
    if (c.assigned + c.released > 0) rows_level = std::min(rows_level, e.level);
    if (const int d = e.task->takeDataChange(); d != 0) {
      if (d < 0 || data_change == Change::None)
        data_change = d < 0 ? Change::Remove : Change::Update;
      data_level = std::min(data_level, e.level);
    }
  }
  if (data_change != Change::None) {
    if (pending_ == Change::None) report_.data_changed = true;
    markChange(data_change, data_level);
  }
  // A new row keeps q̇ by itself (it starts from its current task velocity) unless a joint-space
  // blend is running, which the row cannot see: then the blend is re-based (eq. 7).
  const Change row_change = rows.released > 0                ? Change::Remove
                            : rows.assigned > 0 && blending_ ? Change::Update
                                                             : Change::None;
  if (row_change != Change::None) {
    if (pending_ == Change::None) report_.rows_changed = true;
    markChange(row_change, rows_level);
  }

  const auto t0 = Clock::now();
  if (pending_ != Change::None) {
    const double carried_blend = blending_ ? blend_term_.lpNorm<Eigen::Infinity>() : 0.0;
    if (joint_bounds_) setJointBounds(blend_term_.setZero());
    // This cycle outputs q̇(τ⁻): the constraint rows' braking waits for the next one rather
    // than coming out there twice (ConstraintRows::holdOneCycle).
    for (Entry& e : entries_)
      e.task->holdConstraintRows();
    assemble(0.0);
    // The levels changed: a level's previous step may be another task's (Level::step_memory).
    solver_->forgetPreviousSteps();
    solver_->solve(stack_, nominal_, solve_report_);
    report_.plain_jump = (nominal_ - previous_).lpNorm<Eigen::Infinity>();
    report_.stack_changed = true;
    if (settings_.transition == Transition::Plain) {
      command_ = nominal_;
      blending_ = false;
    } else {
      if (settings_.transition == Transition::Task && pending_ == Change::Update) {
        // Eq. 7: each task starts from the task velocity it had, ė(τ) = J q̇(τ⁻), with q̇(τ⁻)
        // the stack's velocity before the uniform velocity scaling: the scaling is applied again
        // to what the transition gives, and the scaled one would carry the last cycle's scale
        // into the references. A walking foot then lagged its pattern (which waits for the
        // robot by the scale) by (1 − scale)·ṙ a cycle (JVRC-1's grasp_walk: its support foot
        // slipped 4.1 mm; 0.23 mm with this and the two rules below).
        for (std::size_t i = 0; i < entries_.size(); ++i) {
          const Task& t = *entries_[i].task;
          const int m = t.rows();
          // The levels above the change keep their own references: their solution is the one
          // they had, and the term would freeze one cycle's change of a feed-forward reference
          // (a walking foot accelerating at 6 m/s² lost 0.03 m/s, then μ⁻¹ of it in lag).
          if (t.keepsOwnContinuity() || entries_[i].level < pending_level_) {
            offsets_[i].head(m).setZero();
            continue;
          }
          offsets_[i].head(m).noalias() = t.jacobian() * stack_previous_;
          offsets_[i].head(m) -= t.reference();
        }
        assemble(1.0);
        solver_->forgetPreviousSteps();
        solver_->solve(stack_, command_, solve_report_);
      } else {
        for (std::size_t i = 0; i < entries_.size(); ++i)
          offsets_[i].setZero();
        command_ = nominal_;
      }
      joint_blend_ = stack_previous_ - command_;
      command_ = stack_previous_;
      // A blend still running holds only the levels above its own start, until its term is
      // negligible: the initial push's blend ran 4 s at μ = 5 (to e^{−μt} < 1e-9), and every
      // change within them released the feet and the CoM to the joint-space term (JVRC-1's
      // grasp_walk: the swing foot 8 mm off its pattern, the support foot 4 mm).
      const bool carries = blending_ && carried_blend > kNegligibleBlend;
      blend_level_ = carries ? std::min(blend_level_, pending_level_) : pending_level_;
      blending_ = true;
      blend_start_ = time_;
      blend_mu_ = transitionDecay(settings_.mu, report_.plain_jump, settings_.max_acceleration);
      report_.transition_decay = blend_mu_;
    }
    pending_ = Change::None;
    pending_level_ = std::numeric_limits<int>::max();
  } else {
    double decay = 0.0;
    if (blending_) {
      decay = std::exp(-blend_mu_ * (time_ - blend_start_));
      if (decay < 1e-9) {
        blending_ = false;
        decay = 0.0;
      }
    }
    blend_term_.setZero();
    if (decay != 0.0) {
      // The blend carries q̇(τ⁻) outside the hierarchy; along the constraint rows it would carry
      // the approach a row is braking (JVRC-1's stress run: a release started a blend that drove
      // a braking wrist at 0.18 m/s on into the hip, 6.5 mm deep). The rows own their task
      // velocity, which their braking law keeps continuous; the blend acts beside them. It also
      // keeps out of the levels above the change, which the change left as they were.
      blend_term_ = decay * joint_blend_;
      removeHeldComponent(blend_term_);
    }
    if (joint_bounds_) setJointBounds(blend_term_);
    assemble(decay);
    solver_->solve(stack_, command_, solve_report_);
    if (settings_.joint_clamping && !joint_bounds_) clampAtPositionLimits();
    if (decay != 0.0) {
      command_ += blend_term_;
      // The joint-space term is the only part of q̇ outside the hierarchy: its effect on each
      // level's task velocities is the priority violation of the blend.
      for (int l = 0; l < stack_.count; ++l) {
        const LevelStack::Level& L = stack_.levels[static_cast<std::size_t>(l)];
        auto v = scratch_.head(L.rows);
        v.noalias() = L.J.topRows(L.rows) * blend_term_;
        report_.priority_violation = std::max(report_.priority_violation, v.norm());
      }
    }
  }
  report_.solver_time_us = microseconds(t0, Clock::now());

  // Joint velocity limits by uniform scaling, which keeps the direction (and the priorities);
  // the hierarchical QP has them as bounds of its top level instead.
  double scale = 1.0;
  for (Eigen::Index v = 0; v < command_.size() && !joint_bounds_; ++v)
    if (std::abs(command_[v]) > velocity_limit_[v])
      scale = std::min(scale, velocity_limit_[v] / std::abs(command_[v]));
  if (joint_bounds_ && settings_.acceleration_bounds &&
      (command_ - previous_).lpNorm<Eigen::Infinity>() >=
          0.998 * settings_.max_acceleration * settings_.dt) {
    report_.acceleration_bound = true;
    ++acceleration_bound_steps_;
  }
  stack_previous_ = command_;
  if (scale < 1.0) {
    command_ *= scale;
    ++saturations_;
    report_.saturated = true;
    report_.scale = scale;
  }
  report_.motion_share = scale;
  if (!command_.allFinite()) {
    // Never send a NaN: stop from the last good command.
    safety_ = SafetyState::Stopping;
    last_fault_ = Fault::OutputInvalid;
    ramp_from_ = previous_;
    ramp_start_ = time_;
    rampDown();
    report_.fault = Fault::OutputInvalid;
    stack_previous_ = command_;
  }
  if (report_.stack_changed) report_.dq_jump = (command_ - previous_).lpNorm<Eigen::Infinity>();
  report_.safety = safety_;
  previous_ = command_;
  time_ += settings_.dt;
  return command_;
}

}  // namespace clearance::control
