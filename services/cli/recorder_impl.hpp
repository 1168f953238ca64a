#pragma once
// The recorder's state (recorder.hpp): what `clearance launch --record` has heard on the topics.
// recorder.cpp takes the samples in (poll); recorder_summary.cpp turns them into sim's summary,
// the distributed run's own keys, timeseries.csv and the figures (finish).

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "clearance/config/deployment.hpp"
#include "clearance/sequencer/scenario.hpp"
#include "clearance/sequencer/simulation.hpp"
#include "clearance/sequencer/system.hpp"
#include "clearance/transport/messages.hpp"
#include "clearance/transport/participant.hpp"
#include "clearance/transport/reader.hpp"
#include "recorder.hpp"

namespace clearance::cli {

namespace msg = clearance::msg;
namespace ct = clearance::transport;

struct Recorder::Impl {
  Impl(const LaunchOptions& options, const std::string& out)
      : out_dir(out),
        deployment(config::loadDeploymentConfig(options.config)),
        system(deployment),
        scenario(sequencer::loadScenario(
            options.scenario.empty() ? deployment.scenario : options.scenario, system)),
        participant(deployment.dds, options.domain, "clearance_recorder"),
        states(participant),
        frames(participant),
        commands(participant),
        statuses(participant),
        healths(participant) {
    ct::reserveToBounds(state);
    ct::reserveToBounds(command);
    dt = 1.0 / deployment.control.rate_hz;
  }

  /// sim's per-pair figures (SimResult::PairStats), by pair key, and what the frame said of it.
  struct PairRecord {
    sequencer::SimResult::PairStats stats;
    std::int16_t body_a = -1, body_b = -1;
    std::string obstacle;
    std::uint64_t crossing_seq = 0, previous_seq = 0;
    double previous_distance = 0;
    std::vector<double> previous_gradient;
  };
  struct TaskStats {
    int level = 0;
    double initial = std::numeric_limits<double>::quiet_NaN();  ///< the first finite error
    double final = 0;
    bool seen = false;
  };

  /// Takes what arrived on every topic.
  void poll();
  /// "a / b", as the log lines print a pair.
  std::string pairLabel(const msg::PairDistance& p) const;
  void recordPair(std::uint64_t seq, const msg::PairDistance& p);
  bool matches(const sequencer::PairRef& ref, const msg::PairDistance& p) const;
  /// Writes summary.json, timeseries.csv and the figures; returns the scenario's success.
  bool finish(const std::string& sequencer_log);
  bool successReport(sequencer::SimResult& r);
  static bool same(const sequencer::PairRef& ref, const PairRecord& rec);
  void writeFigures() const;

  /// What the topics said of one robot state.
  struct Row {
    double min_distance = std::numeric_limits<double>::quiet_NaN();
    std::vector<double> watch;
    std::vector<double> gradient;  ///< the first watched pair's ∂δ/∂q
    double qdot_norm = std::numeric_limits<double>::quiet_NaN();
    double base_x = std::numeric_limits<double>::quiet_NaN();  ///< floating base, m
    std::map<std::string, double> task_error;
  };
  struct Reply {
    std::uint64_t state_seq = 0;
    bool accepted = false;
    std::string reason;
  };

  std::string out_dir;
  config::DeploymentConfig deployment;
  sequencer::System system;
  sequencer::Scenario scenario;
  ct::Participant participant;
  ct::Reader<msg::RobotState> states;
  ct::Reader<msg::ProximityFrame> frames;
  ct::Reader<msg::JointCommand> commands;
  ct::Reader<msg::ControllerStatus> statuses;
  ct::Reader<msg::Health> healths;
  msg::RobotState state;
  msg::ProximityFrame frame;
  msg::JointCommand command;
  msg::ControllerStatus status;
  msg::Health health;
  double dt = 0.005;
  std::map<std::uint64_t, Row> rows;
  std::map<std::uint32_t, PairRecord> pair_records;  // by pair key
  std::map<std::string, TaskStats> tasks;
  std::vector<std::string> task_order;
  std::map<std::string, Reply> replies;
  std::vector<std::string> reply_order;
  struct StackEvent {
    std::uint64_t state_seq;
    std::string event;
    double dq_jump, plain_jump;
  };
  std::vector<StackEvent> stack_events;
  std::vector<std::pair<std::uint64_t, std::string>> safety_events;  // state seq, new state
  std::uint64_t last_state_seq = 0;
  std::int64_t last_state_stamp = 0;
  std::vector<double> period_jitter_us;
  struct CycleFigures {
    double p50 = 0, p99 = 0;
  };
  std::map<std::string, CycleFigures> cycles;
  std::vector<std::pair<std::string, double>> steps_reached;
  std::map<std::uint64_t, long long> lag_histogram;
  std::map<std::string, std::uint64_t> deadline_misses, incompatible_qos;
  std::string latency_detail, safety, min_a_b, summary;
  double min_distance = std::numeric_limits<double>::infinity(), max_dq_step = 0;
  double max_priority_violation = 0;
  std::uint64_t min_seq = 0, start_seq = 0, last_command_state = 0, max_dq_seq = 0;
  std::uint32_t min_key = 0;
  long long collisions = 0, saturations = 0, frame_count = 0;
  long long clamped_steps = 0, collision_overflow = 0, cap_reached = 0,
            acceleration_bound_steps = 0;
  std::vector<double> proximity_us, solver_us, iterations, active;  // per frame, per cycle
  Eigen::VectorXd last_v;
  bool done = false;
};

}  // namespace clearance::cli
