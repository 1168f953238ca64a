#pragma once
// `clearance sim`: the whole loop in one process with a fixed time step: the simulated robot
// integrating the command, the proximity cycle, the controller and the scenario. Deterministic:
// two runs of the same input give the same results except the timing fields.

#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "clearance/config/deployment.hpp"
#include "clearance/sequencer/scenario.hpp"
#include "clearance/sequencer/system.hpp"

namespace clearance::sequencer {

struct SimOptions {
  std::string deployment;
  std::string scenario;         ///< overrides the deployment's scenario:
  std::string out_dir;          ///< empty: no files
  bool no_avoidance = false;    ///< drop the collision tasks (the control run)
  int proximity_lag = 0;        ///< frames N steps old, as in the distributed run
  std::string transition;       ///< empty: the deployment's; "plain" for the comparison run
  std::string volumes;          ///< empty: the deployment's; stpbv | hull
  std::string solver;           ///< empty: the deployment's; projection | hqp
  bool joint_clamping = false;  ///< on whatever the deployment says (control.joint_clamping)
  std::vector<std::pair<std::string, double>> events;  ///< NAME@T
  std::ostream* progress = nullptr;
};

/// Everything `summary.json` holds, plus the series the figures are drawn from.
struct SimResult {
  std::string scenario;
  int steps = 0;
  double dt = 0.0;
  bool success = false;
  int collisions = 0;
  struct Minimum {
    double value = 1e9, t = 0.0;
    std::string a, b;
  } min_distance;
  struct PairStats {
    std::string a, b;
    double min_distance = 1e9, activation = 0.0;
    bool engaged = false;
    double crossing_speed = 0.0;     ///< −δ̇ when it first went below α (m/s)
    double crossing_gradient = 0.0;  ///< ‖∇δ‖₁ then
    double min_after_crossing = 1e9;
    double return_time = -1.0;  ///< s from the crossing until back within 1 mm of α; -1 never
    double final_distance = 0.0;
    double max_gradient_step = 0.0;  ///< largest ‖∇δ_k − ∇δ_{k−1}‖₂ between steps (m/rad)
  };
  std::vector<PairStats> pairs;
  struct TaskStats {
    std::string name;
    int level = 0;
    double initial_error = 0.0, final_error = 0.0;
  };
  std::vector<TaskStats> tasks;
  std::vector<std::pair<std::string, double>> steps_reached;
  struct TransitionEvent {
    double t = 0.0;
    std::string event;
    double dq_jump = 0.0, plain_jump = 0.0;
    double decay = 0.0;  ///< the transition's μ (1/s), control::transitionDecay()
  };
  std::vector<TransitionEvent> transitions;
  long long saturations = 0, limited_steps = 0;
  long long clamped_steps = 0;  ///< control.joint_clamping: steps with a joint fixed
  double max_dq_step = 0.0, max_dq_step_t = 0.0;
  double max_priority_violation = 0.0;
  double solver_median_us = 0, solver_p99_us = 0, proximity_median_us = 0, proximity_p99_us = 0;
  double stop_ramp = 0.0;
  struct SafetyEvent {
    double t = 0.0;
    std::string what;
  };
  std::vector<SafetyEvent> safety;
  long long collision_overflow = 0;
  std::vector<std::string> notes;
  std::vector<std::string> success_report;  ///< one line per success clause
  double base_advance = 0.0;                ///< m, along x
  double support_foot_error = 0.0;          ///< worst support-foot tracking error (m)
  double swing_foot_error = 0.0;            ///< worst swing-foot tracking error (m)
  bool nan_seen = false;
  /// The solver that ran and, for hqp, its active-set figures per control cycle.
  struct SolverStats {
    std::string name;
    double iterations_median = 0, iterations_max = 0, active_median = 0, active_max = 0;
    long long cap_reached = 0;               ///< cycles in which a level hit its iteration cap
    long long acceleration_bound_steps = 0;  ///< cycles held by an acceleration bound
  } solver;
};

/// Runs a scenario. Throws config::ConfigError (bad deployment, scenario or option: exit 2).
SimResult runSimulation(const SimOptions& options);

/// summary.json's document.
std::string summaryJson(const SimResult& result, bool with_timing = true);

/// The value at `fraction` (0: smallest, 0.5: median, 1: largest) of `values`, nearest rank; 0
/// when empty.
double percentile(std::vector<double> values, double fraction);

}  // namespace clearance::sequencer
