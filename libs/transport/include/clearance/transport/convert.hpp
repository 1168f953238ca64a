#pragma once
// Messages <-> library types, in one place: the services call these and never touch a message's
// fields themselves. The cyclic conversions (state, frames, commands) reuse the caller's message
// and buffers; the command and obstacle conversions run off the cycle.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "clearance/config/deployment.hpp"
#include "clearance/control/controller.hpp"
#include "clearance/sequencer/scenario.hpp"
#include "clearance/sequencer/system.hpp"
#include "clearance/transport/messages.hpp"

namespace clearance::transport {

// --- Robot state and commands. ---
void toMessage(std::uint64_t seq, std::int64_t stamp_ns, const Eigen::VectorXd& q,
               const Eigen::VectorXd& v, msg::RobotState& out);
/// q and v of a state; false (out unchanged) when their sizes are not nq and nv.
bool fromMessage(const msg::RobotState& in, Eigen::VectorXd& q, Eigen::VectorXd& v);
msg::CommandMode commandMode(control::SafetyState safety, bool no_state);
msg::RobotDescription describe(const sequencer::System& system, double rate_hz);

// --- Proximity frames. ---
/// Writes a proximity cycle into a frame: the exact pairs, the 256 closest when there are more
/// (`dropped` counts the others), with pair keys of the system's PairLayout.
class FrameEncoder {
 public:
  explicit FrameEncoder(const sequencer::System& system);
  void encode(const proximity::ProximityData& data, std::uint64_t state_seq,
              std::int64_t state_stamp_ns, std::uint64_t seq, std::int64_t stamp_ns,
              double compute_us, msg::ProximityFrame& out);
  static constexpr int kMaxPairs = 256;

 private:
  const sequencer::System& system_;
  std::uint64_t pair_set_hash_;
  std::vector<const proximity::PairResult*> exact_;
  std::vector<control::PairKey> keys_;
  std::vector<int> order_;
};

/// The frame as the controller reads it: DistanceSample values pointing at the message's
/// gradients (no copy). Keep the message alive and unchanged while the input is used.
class FrameSamples {
 public:
  explicit FrameSamples(int capacity);
  /// Allocates nothing. `valid` false when a pair's gradient has the wrong size or its key is
  /// out of range (the controller then stops safely).
  control::ProximityInput fill(const msg::ProximityFrame& frame, int nv) noexcept;

 private:
  int capacity_;
  std::vector<control::DistanceSample> samples_;
};

/// 64-bit FNV-1a of the checked pairs' names, in order: proximity and controller must agree.
std::uint64_t pairSetHash(const sequencer::System& system);

// --- Obstacles. ---
/// Checks and converts an obstacle message: finite values, a known shape with positive sizes,
/// a quaternion of unit norm within 1e-6. Throws config::ConfigError naming the field.
config::ObstacleConfig fromMessage(const msg::Obstacle& in);
void toMessage(const config::ObstacleConfig& in, msg::Obstacle& out);

// --- Task commands: the scenario's schema (sequencer::parseCommand) in three encodings. ---
/// The command as the node parseCommand reads ({push: {...}}, {remove: NAME}, ...).
YAML::Node toNode(const msg::TaskCommand& in);
/// A scenario's stack action as a command (names instead of indices).
void toMessage(const sequencer::Action& action, const sequencer::System& system,
               msg::TaskCommand& out);

}  // namespace clearance::transport
