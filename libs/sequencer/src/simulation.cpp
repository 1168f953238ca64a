#include "clearance/sequencer/simulation.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <ostream>

#include "clearance/config/error.hpp"
#include "clearance/model/kinematics.hpp"
#include "clearance/sequencer/figures.hpp"
#include "clearance/sequencer/scenario_runner.hpp"
#include "clearance/sequencer/simulated_robot.hpp"
#include "clearance/sequencer/stack_editor.hpp"
#include "clearance/sequencer/task_factory.hpp"
#include "clearance/sequencer/walk.hpp"

namespace clearance::sequencer {

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(std::min<double>(v.size() - 1, p * (v.size() - 1) + 0.5));
  return v[i];
}

namespace {

using Clock = std::chrono::steady_clock;

struct ActiveFault {
  FaultSpec spec;
  double until = -1.0;
};

/// One scenario run.
class Run {
 public:
  Run(const SimOptions& options, const config::DeploymentConfig& deployment)
      : options_(options), system_(deployment) {
    const std::string path = options.scenario.empty() ? deployment.scenario : options.scenario;
    if (path.empty())
      throw config::ConfigError(deployment.path +
                                ": scenario: no scenario named (give --scenario "
                                "or a scenario: section)");
    scenario_ = loadScenario(path, system_);
    settings_ = system_.controller_settings;
    if (!options.transition.empty()) {
      if (options.transition == "plain")
        settings_.transition = control::Transition::Plain;
      else if (options.transition == "joint")
        settings_.transition = control::Transition::Joint;
      else if (options.transition == "task")
        settings_.transition = control::Transition::Task;
      else
        throw config::ConfigError("--transition: '" + options.transition +
                                  "'; expected task, joint or plain");
    }
    if (!options.solver.empty()) {
      if (options.solver == "projection")
        settings_.solver = control::SolverKind::Projection;
      else if (options.solver == "hqp")
        settings_.solver = control::SolverKind::Hqp;
      else
        throw config::ConfigError("--solver: '" + options.solver + "'; expected projection or hqp");
    }
    if (options.joint_clamping) settings_.joint_clamping = true;
    if (options.proximity_lag < 0 || options.proximity_lag >= settings_.staleness_states)
      throw config::ConfigError(
          "--proximity-lag " + std::to_string(options.proximity_lag) +
          ": expected 0 <= N < the staleness bound control.staleness_states = " +
          std::to_string(settings_.staleness_states));
    const auto& m = system_.model();
    controller_ = std::make_unique<control::Controller>(m, settings_, system_.layout.capacity());
    frames_.reserve(static_cast<std::size_t>(options.proximity_lag + 1));
    for (int i = 0; i <= options.proximity_lag; ++i) {
      frames_.push_back(std::make_unique<proximity::ProximityData>(*system_.setup.proximity));
      buffers_.push_back(std::make_unique<SampleBuffer>(system_.layout));
    }
    frame_seq_.assign(frames_.size(), 0);
    faulty_ = std::make_unique<SampleBuffer>(system_.layout);
    kinematics_ = std::make_unique<model::Data>(m);
    q_ = system_.setup.referenceConfiguration();
    robot_ = std::make_unique<SimulatedRobot>(m, q_, settings_.max_acceleration);
    state_q_ = q_;
    model::forwardKinematics(m, *kinematics_, q_);
    build_.system = &system_;
    build_.kinematics = kinematics_.get();
    build_.q = &q_;
    build_.reference = q_;
    result_.dt = settings_.dt;
    result_.scenario = scenario_.name;
    result_.stop_ramp = controller_->stopRamp();
    result_.notes = system_.notes;
    editor_ = std::make_unique<StackEditor>(system_, *controller_, options.no_avoidance);
    runner_ = std::make_unique<ScenarioRunner>(scenario_);
    base_start_ = m.floating_base ? q_[0] : 0.0;
  }

  SimResult run();

 private:
  /// A stack action through the editor the controller service uses too; a refusal is the
  /// scenario's error (exit 2).
  void editStack(const Action& a, double t) {
    std::string event;
    try {
      event = editor_->apply(a, t, q_, *kinematics_);
    } catch (const std::invalid_argument& e) {
      throw config::ConfigError(scenario_.path + ":" +
                                std::to_string(a.line ? a.line : a.task.line) + ": " + e.what());
    }
    if (!event.empty()) noteStackEvent(event);
    // Pairs that distance tasks name are computed exactly every cycle (never culled).
    for (auto& f : frames_) {
      std::fill(f->always_exact.begin(), f->always_exact.end(), 0);
      for (const control::PairKey key : editor_->exactPairs())
        f->always_exact[key] = 1;
    }
  }

  /// The conditions' view of this run.
  class Observer final : public ScenarioObserver {
   public:
    explicit Observer(const Run& run) : run_(run) {}
    std::optional<double> taskError(const std::string& name) const override {
      const control::Task* task = run_.controller_->find(name);
      if (!task || run_.controller_->time() <= 0) return std::nullopt;
      return task->errorNorm();
    }
    double pairDistance(const PairRef& pair) const override { return run_.pairDistance(pair); }

   private:
    const Run& run_;
  };

  /// Names the stack change the next step's transition reports.
  void noteStackEvent(const std::string& what) {
    pending_events_ += (pending_events_.empty() ? "" : "; ") + what;
  }

  void apply(const Action& a, double t);
  double pairDistance(const PairRef& p) const;
  control::PairKey pairKey(const PairRef& p) const;
  void record(double t, const control::ProximityInput& fresh);
  void finish();

  const SimOptions& options_;
  System system_;
  Scenario scenario_;
  control::ControllerSettings settings_;
  std::unique_ptr<control::Controller> controller_;
  std::vector<std::unique_ptr<proximity::ProximityData>> frames_;
  std::vector<std::unique_ptr<SampleBuffer>> buffers_;
  std::vector<std::uint64_t> frame_seq_;
  std::unique_ptr<SampleBuffer> faulty_;
  std::unique_ptr<model::Data> kinematics_;
  TaskBuildContext build_;
  Eigen::VectorXd q_, state_q_;
  std::uint64_t seq_ = 0, state_seq_ = 0;
  std::unique_ptr<SimulatedRobot> robot_;
  std::unique_ptr<StackEditor> editor_;
  std::unique_ptr<ScenarioRunner> runner_;
  std::vector<ActiveFault> faults_;
  std::string pending_events_;
  SimResult result_;
  std::map<std::string, SimResult::TaskStats> task_stats_;
  std::vector<std::string> task_order_;
  std::map<control::PairKey, SimResult::PairStats> pair_stats_;
  std::map<control::PairKey, double> previous_distance_, crossing_time_;
  std::map<control::PairKey, Eigen::VectorXd> previous_gradient_;
  std::vector<double> solver_us_, proximity_us_, iterations_, active_;
  Eigen::VectorXd last_command_;
  double last_dq_step_ = 0.0;
  double base_start_ = 0.0;
  Series series_;
};

control::PairKey Run::pairKey(const PairRef& p) const {
  if (p.body_b >= 0) return system_.layout.selfKey(system_.selfPair(p.body_a, p.body_b));
  const int slot = system_.setup.obstacles->find(p.obstacle);
  if (slot < 0) return std::numeric_limits<control::PairKey>::max();
  return system_.layout.obstacleKey(slot, p.body_a);
}

double Run::pairDistance(const PairRef& p) const {
  const control::PairKey key = pairKey(p);
  const proximity::ProximityData& fresh = *frames_[seq_ % frames_.size()];
  if (p.body_b >= 0) return fresh.self_pairs[key].distance;
  for (int i = 0; i < fresh.obstacle_pair_count; ++i) {
    const auto& r = fresh.obstacle_pairs[static_cast<std::size_t>(i)];
    if (system_.layout.obstacleKey(r.obstacle, r.body_a) == key) return r.distance;
  }
  return std::numeric_limits<double>::infinity();
}

void Run::apply(const Action& a, double t) {
  if (StackEditor::editsStack(a)) {
    editStack(a, t);
    return;
  }
  auto& obstacles = *system_.setup.obstacles;
  switch (a.kind) {
    case Action::Kind::AddObstacle:
      obstacles.add(proximity::makeObstacle(a.obstacle, system_.model(),
                                            proximity::kDefaultObstacleActivation));
      break;
    case Action::Kind::MoveObstacle: {
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.translation() = targetPoint(*a.target, Eigen::Vector3d::Zero(), build_);
      obstacles.move(a.name, pose);
      break;
    }
    case Action::Kind::RemoveObstacle:
      obstacles.remove(a.name);
      break;
    case Action::Kind::Fault:
      faults_.push_back({a.fault, t + a.fault.duration});
      result_.safety.push_back(
          {t, std::string("fault injected: ") +
                  (a.fault.input == FaultSpec::Input::State ? "state " : "proximity ") +
                  (a.fault.kind == FaultSpec::Kind::NaN ? "nan" : "stale")});
      break;
    default:
      break;
  }
}

SimResult Run::run() {
  const model::Model& m = system_.model();
  const double dt = settings_.dt;
  const int steps = static_cast<int>(std::llround(scenario_.duration / dt));
  for (const TaskSpec& spec : scenario_.tasks) {
    Action push;
    push.kind = Action::Kind::Push;
    push.task = spec;
    editStack(push, 0.0);
  }
  last_command_ = Eigen::VectorXd::Zero(m.nv);
  const int report_every = std::max(1, steps / 10);
  const Observer observer(*this);
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    // External events and scenario steps fire before this cycle's control.
    for (const auto& [name, at] : options_.events)
      if (t >= at - 1e-12) runner_->raise(name);
    model::forwardKinematics(m, *kinematics_, q_);
    for (const Step* step : runner_->advance(t, observer)) {
      result_.steps_reached.emplace_back(step->name, t);
      for (const Action& a : step->actions)
        apply(a, t);
    }
    editor_->update(t);

    // Faults in effect this cycle.
    bool state_stale = false, state_nan = false, prox_stale = false, prox_nan = false;
    for (const ActiveFault& f : faults_) {
      if (t >= f.until) continue;
      const bool nan = f.spec.kind == FaultSpec::Kind::NaN;
      if (f.spec.input == FaultSpec::Input::State)
        (nan ? state_nan : state_stale) = true;
      else
        (nan ? prox_nan : prox_stale) = true;
    }

    // The robot's state: a new sequence number each cycle, unless the fault freezes it.
    ++seq_;
    if (!state_stale) {
      state_seq_ = seq_;
      state_q_ = q_;
    }
    if (state_nan) state_q_[state_q_.size() - 1] = std::numeric_limits<double>::quiet_NaN();

    // Proximity at the true configuration, into the ring of lagged frames.
    const std::size_t slot = seq_ % frames_.size();
    const auto p0 = Clock::now();
    proximity::computeProximity(*system_.setup.proximity, m, *kinematics_, *system_.setup.obstacles,
                                *frames_[slot]);
    proximity_us_.push_back(std::chrono::duration<double, std::micro>(Clock::now() - p0).count());
    const control::ProximityInput fresh = buffers_[slot]->fill(*frames_[slot], seq_, 0);
    if (!prox_stale) frame_seq_[slot] = seq_;
    const std::size_t lagged =
        (seq_ + frames_.size() - static_cast<std::size_t>(options_.proximity_lag)) % frames_.size();
    control::ProximityInput input;
    if (prox_stale) {
      // A frozen frame: the last one computed before the fault, as a stuck proximity server.
      input = buffers_[lagged]->fill(*frames_[lagged],
                                     std::max<std::uint64_t>(seq_, 1 + settings_.staleness_states) -
                                         settings_.staleness_states,
                                     0);
    } else if (seq_ <= static_cast<std::uint64_t>(options_.proximity_lag)) {
      input = buffers_[slot]->fill(*frames_[slot], seq_, 0);  // the first frames: no older one
    } else {
      input = buffers_[lagged]->fill(*frames_[lagged],
                                     seq_ - static_cast<std::uint64_t>(options_.proximity_lag), 0);
    }
    if (prox_nan && input.count > 0) {
      auto& s = faulty_->samples();
      std::copy(input.samples, input.samples + input.count, s.begin());
      s[0].distance = std::numeric_limits<double>::quiet_NaN();
      input.samples = s.data();
    }
    control::StateInput state;
    state.seq = state_seq_;
    state.q = &state_q_;
    const control::SafetyState before = controller_->safety();
    const Eigen::VectorXd& command = controller_->step(state, input);
    const control::StepReport& rep = controller_->report();
    solver_us_.push_back(rep.solver_time_us);
    iterations_.push_back(controller_->solveReport().iterations);
    active_.push_back(controller_->solveReport().active);
    if (controller_->solveReport().cap_reached) ++result_.solver.cap_reached;
    if (before != rep.safety)
      result_.safety.push_back(
          {t, std::string(control::safetyStateName(rep.safety)) +
                  (rep.fault != control::Fault::None
                       ? std::string(" (") + control::faultName(rep.fault) + ")"
                       : "")});
    if (!command.allFinite()) result_.nan_seen = true;
    const double dq_step = (command - last_command_).lpNorm<Eigen::Infinity>();
    last_dq_step_ = dq_step;
    if (dq_step > result_.max_dq_step) {
      result_.max_dq_step = dq_step;
      result_.max_dq_step_t = t;
    }
    result_.max_priority_violation =
        std::max(result_.max_priority_violation, rep.priority_violation);
    if (rep.stack_changed)
      result_.transitions.push_back({t,
                                     !pending_events_.empty() ? pending_events_
                                     : rep.rows_changed       ? "constraint row"
                                     : rep.data_changed       ? "task data"
                                                              : "resume",
                                     rep.dq_jump, rep.plain_jump, rep.transition_decay});
    pending_events_.clear();
    record(t, fresh);
    last_command_ = command;
    robot_->step(command, dt);
    q_ = robot_->q();
    if (options_.progress && (k + 1) % report_every == 0)
      *options_.progress << "sim: " << scenario_.name << " t = " << (k + 1) * dt << " s, "
                         << controller_->taskCount() << " tasks, min distance "
                         << result_.min_distance.value << " m\n";
  }
  result_.steps = steps;
  finish();
  return result_;
}

void Run::record(double t, const control::ProximityInput& fresh) {
  const int nv = system_.model().nv;
  bool collided = false;
  double min_d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < fresh.count; ++i) {
    const control::DistanceSample& s = fresh.samples[i];
    if (!s.exact) continue;
    if (s.distance < 0) collided = true;
    min_d = std::min(min_d, s.distance);
    SimResult::PairStats& p = pair_stats_[s.pair];
    if (p.a.empty()) {
      std::tie(p.a, p.b) = system_.pairNames(s.pair);
      p.activation = s.activation;
    }
    p.min_distance = std::min(p.min_distance, s.distance);
    p.final_distance = s.distance;
    const auto prev = previous_distance_.find(s.pair);
    if (!p.engaged && s.distance < s.activation) {
      p.engaged = true;
      crossing_time_[s.pair] = t;
      if (prev != previous_distance_.end())
        p.crossing_speed = std::max(0.0, (prev->second - s.distance) / result_.dt);
      p.crossing_gradient = s.gradientVector(nv).lpNorm<1>();
    }
    if (p.engaged) {
      p.min_after_crossing = std::min(p.min_after_crossing, s.distance);
      if (p.return_time < 0 && s.distance > s.activation - 1e-3 && t > crossing_time_[s.pair] &&
          p.min_after_crossing < s.distance)
        p.return_time = t - crossing_time_[s.pair];
    }
    previous_distance_[s.pair] = s.distance;
    // The gradient's change per step (Fig. 4: continuous for STP-BVs, jumps for polyhedra).
    auto& g = previous_gradient_[s.pair];
    const Eigen::VectorXd now = s.gradientVector(nv);
    if (g.size() == now.size())
      p.max_gradient_step = std::max(p.max_gradient_step, (now - g).norm());
    g = now;
    if (s.distance < result_.min_distance.value) {
      result_.min_distance.value = s.distance;
      result_.min_distance.t = t;
      std::tie(result_.min_distance.a, result_.min_distance.b) = system_.pairNames(s.pair);
    }
  }
  if (collided) ++result_.collisions;
  for (int i = 0; i < controller_->taskCount(); ++i) {
    const control::Task& task = controller_->task(i);
    auto it = task_stats_.find(task.name());
    if (it == task_stats_.end()) {
      it = task_stats_
               .emplace(task.name(), SimResult::TaskStats{task.name(), controller_->taskLevel(i),
                                                          task.errorNorm(), task.errorNorm()})
               .first;
      task_order_.push_back(task.name());
    }
    it->second.final_error = task.errorNorm();
  }
  result_.collision_overflow = control::collisionOverflow(*controller_);
  // Feet tracking on floating-base robots: the support foot of the walk, or both when standing.
  for (const char* name : {"left_foot", "right_foot"}) {
    const auto* foot = dynamic_cast<const control::FrameTask*>(controller_->find(name));
    if (!foot) continue;
    const double err = (foot->position() - foot->targetPosition()).norm();
    const WalkPattern* walk = editor_->walk();
    const bool swing = walk && walk->swinging() == (std::string(name) == "right_foot" ? 0 : 1);
    if (swing)
      result_.swing_foot_error = std::max(result_.swing_foot_error, err);
    else if (t > 0)
      result_.support_foot_error = std::max(result_.support_foot_error, err);
  }
  series_.add(t, *controller_, fresh, scenario_.watch, system_,
              *this->frames_[seq_ % frames_.size()], min_d, controller_->command().norm(),
              last_dq_step_, controller_->report());
}

void Run::finish() {
  for (const std::string& name : task_order_)
    result_.tasks.push_back(task_stats_[name]);
  for (auto& [key, p] : pair_stats_)
    if (p.min_distance < 0.1) result_.pairs.push_back(p);
  result_.saturations = controller_->saturations();
  result_.clamped_steps = controller_->clampedSteps();
  result_.limited_steps = controller_->limitedSteps();
  result_.solver.name = settings_.solver == control::SolverKind::Hqp ? "hqp" : "projection";
  result_.solver.iterations_median = percentile(iterations_, 0.5);
  result_.solver.iterations_max = percentile(iterations_, 1.0);
  result_.solver.active_median = percentile(active_, 0.5);
  result_.solver.active_max = percentile(active_, 1.0);
  result_.solver.acceleration_bound_steps = controller_->accelerationBoundSteps();
  result_.solver_median_us = percentile(solver_us_, 0.5);
  result_.solver_p99_us = percentile(solver_us_, 0.99);
  result_.proximity_median_us = percentile(proximity_us_, 0.5);
  result_.proximity_p99_us = percentile(proximity_us_, 0.99);
  if (system_.model().floating_base) result_.base_advance = q_[0] - base_start_;
  bool ok = true;
  for (const SuccessClause& c : scenario_.success) {
    std::string line;
    bool holds = false;
    switch (c.kind) {
      case SuccessClause::Kind::NoCollision:
        holds = result_.collisions == 0;
        line = "no_collision: " + std::to_string(result_.collisions) + " colliding steps";
        break;
      case SuccessClause::Kind::ErrorBelow: {
        const auto it = task_stats_.find(c.name);
        holds = it != task_stats_.end() && it->second.final_error < c.value;
        line = "error_below " + c.name + " " + std::to_string(c.value) + ": final " +
               (it != task_stats_.end() ? std::to_string(it->second.final_error) : "never pushed");
        break;
      }
      case SuccessClause::Kind::Reached: {
        holds = false;
        for (const auto& [name, at] : result_.steps_reached)
          holds = holds || name == c.name;
        line = "reached " + c.name + ": " + (holds ? "yes" : "no");
        break;
      }
      case SuccessClause::Kind::DistanceAbove: {
        const control::PairKey key = pairKey(c.pair);
        const auto it = pair_stats_.find(key);
        const double d = it != pair_stats_.end() ? it->second.min_distance : 1e9;
        holds = d > c.value;
        line = "distance_above " + c.pair.label + ": min " + std::to_string(d);
        break;
      }
    }
    ok = ok && holds;
    result_.success_report.push_back((holds ? "ok   " : "FAIL ") + line);
  }
  result_.success = ok && !result_.nan_seen;
  if (!options_.out_dir.empty()) {
    std::filesystem::create_directories(options_.out_dir);
    series_.write(options_.out_dir, result_, task_order_);
    std::ofstream(options_.out_dir + "/summary.json") << summaryJson(result_) << "\n";
  }
}

}  // namespace

SimResult runSimulation(const SimOptions& options) {
  config::DeploymentConfig deployment = config::loadDeploymentConfig(options.deployment);
  if (!options.out_dir.empty()) {
    // Before the run, not after it: a folder that cannot be written would lose the whole run.
    std::error_code error;
    std::filesystem::create_directories(options.out_dir, error);
    if (error || ::access(options.out_dir.c_str(), W_OK) != 0)
      throw config::ConfigError("--out " + options.out_dir + ": cannot write there (" +
                                (error ? error.message() : std::string("not writable")) + ")");
  }
  if (options.volumes == "hull")
    deployment.proximity.volumes = config::ProximityConfig::Volumes::Hull;
  else if (options.volumes == "stpbv")
    deployment.proximity.volumes = config::ProximityConfig::Volumes::StpBv;
  else if (!options.volumes.empty())
    throw config::ConfigError("--volumes: '" + options.volumes + "': expected stpbv or hull");
  Run run(options, deployment);
  return run.run();
}

}  // namespace clearance::sequencer
