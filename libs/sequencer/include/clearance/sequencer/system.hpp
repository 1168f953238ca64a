#pragma once
// One robot's runtime pieces, assembled from a deployment file: the robot and its proximity model
// (libs/proximity), the controller settings (libs/control), the role -> link table, and the
// layout of pair keys in proximity frames. The in-process loop (`clearance sim`) and the services
// use the same assembly, so they run the same libraries on the same numbers.

#include <map>
#include <string>
#include <vector>

#include "clearance/config/deployment.hpp"
#include "clearance/control/controller.hpp"
#include "clearance/control/proximity_input.hpp"
#include "clearance/proximity/proximity_engine.hpp"
#include "clearance/proximity/proximity_setup.hpp"

namespace clearance::sequencer {

/// Pair keys in a proximity frame: self pairs first (their index in the pair set), then one key
/// per (obstacle slot, body).
struct PairLayout {
  int self_pairs = 0;
  int bodies = 0;
  int max_obstacles = 0;
  int capacity() const { return self_pairs + bodies * max_obstacles; }
  control::PairKey selfKey(int pair) const { return static_cast<control::PairKey>(pair); }
  control::PairKey obstacleKey(int slot, int body) const {
    return static_cast<control::PairKey>(self_pairs + slot * bodies + body);
  }
  bool isObstacleKey(control::PairKey key) const { return static_cast<int>(key) >= self_pairs; }
};

/// The controller's settings from the deployment's `control:` section.
control::ControllerSettings controllerSettings(const config::ControlConfig& control);

/// Fills control::DistanceSample values from a proximity cycle, pointing at its gradients.
class SampleBuffer {
 public:
  explicit SampleBuffer(const PairLayout& layout);
  /// The frame of `data`, computed at state `state_seq`. Allocates nothing.
  control::ProximityInput fill(const proximity::ProximityData& data, std::uint64_t state_seq,
                               std::int64_t stamp_ns) noexcept;
  std::vector<control::DistanceSample>& samples() { return samples_; }

 private:
  PairLayout layout_;
  std::vector<control::DistanceSample> samples_;
};

struct System {
  explicit System(const config::DeploymentConfig& deployment);

  proximity::ProximitySetup setup;
  PairLayout layout;
  control::ControllerSettings controller_settings;
  std::vector<std::string> notes;  ///< what the assembly adjusted (stop ramp lengthened, ...)

  const model::Model& model() const { return setup.robot.model; }
  const config::DeploymentConfig& deployment() const { return setup.config; }
  /// The link of a role (robot.frames) or a link name; -1 when neither.
  int resolveFrame(const std::string& role_or_link) const;
  /// The body index of a role or link; -1 when it has no collision body.
  int resolveBody(const std::string& role_or_link) const;
  /// The self-pair index of two bodies; -1 when the pair is not checked.
  int selfPair(int body_a, int body_b) const;
  /// "a / b" for a key, with link and obstacle names (obstacle names from the current set).
  std::string pairName(control::PairKey key) const;
  std::pair<std::string, std::string> pairNames(control::PairKey key) const;
  /// The roles known to this deployment, for messages.
  std::string roleList() const;
};

}  // namespace clearance::sequencer
