// clearance-proximity: for every robot state it receives, the distance, witness points, normal
// and gradient of every checked pair (body-body and body-obstacle; METHOD.md eq. 1-3), published
// as one frame of the exact pairs. Obstacles arrive at any time on rt/clearance/obstacles; the
// pairs the controller's distance tasks name (its status lists them) are computed exactly, never
// culled by the broad phase.
#include <chrono>
#include <iostream>
#include <map>

#include "clearance/config/error.hpp"
#include "clearance/model/kinematics.hpp"
#include "clearance/proximity/proximity_engine.hpp"
#include "clearance/sequencer/system.hpp"
#include "clearance/transport/clock.hpp"
#include "clearance/transport/convert.hpp"
#include "clearance/transport/error.hpp"
#include "clearance/transport/participant.hpp"
#include "clearance/transport/reader.hpp"
#include "clearance/transport/service.hpp"
#include "clearance/transport/writer.hpp"

namespace ct = clearance::transport;
namespace cs = clearance::sequencer;
namespace cp = clearance::proximity;
namespace msg = clearance::msg;
using clearance::config::ObstacleConfig;

namespace {

bool sameShape(const ObstacleConfig& a, const ObstacleConfig& b) {
  return a.shape == b.shape && a.radius == b.radius && a.length == b.length && a.size == b.size &&
         a.points == b.points && a.frame == b.frame &&
         a.activation_distance == b.activation_distance;
}

/// The obstacle world as proximity holds it: applies messages to the system's ObstacleSet
/// between cycles. A bad obstacle is refused with its reason on stderr and changes nothing.
class World {
 public:
  explicit World(cs::System& system) : system_(system) {
    for (const ObstacleConfig& o : system.deployment().proximity.obstacles)
      known_[o.name] = o;
  }

  void apply(const msg::Obstacle& m, bool disposed) {
    cp::ObstacleSet& set = *system_.setup.obstacles;
    const std::string name = m.name().to_string();
    try {
      if (disposed) {
        if (set.find(name) >= 0) set.remove(name);
        known_.erase(name);
        std::cerr << "clearance-proximity: obstacle '" << name << "' removed\n";
        return;
      }
      const ObstacleConfig o = ct::fromMessage(m);
      const auto it = known_.find(name);
      if (it != known_.end() && set.find(name) >= 0 && sameShape(it->second, o)) {
        Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
        pose.translation() = o.pose.head<3>();
        pose.linear() = Eigen::Quaterniond(o.pose[6], o.pose[3], o.pose[4], o.pose[5])
                            .normalized()
                            .toRotationMatrix();
        set.move(name, pose);
      } else {
        // New, or a new shape: built off the cycle (a convex hull allocates).
        cp::Obstacle built = cp::makeObstacle(o, system_.model(), cp::kDefaultObstacleActivation);
        if (set.find(name) >= 0) set.remove(name);
        set.add(std::move(built));
        std::cerr << "clearance-proximity: obstacle '" << name << "' (" << o.shape << ") added\n";
      }
      known_[name] = o;
    } catch (const std::exception& e) {
      std::cerr << "clearance-proximity: obstacle '" << name << "' refused: " << e.what() << "\n";
    }
  }

 private:
  cs::System& system_;
  std::map<std::string, ObstacleConfig> known_;
};

int run(const ct::ServiceArgs& args) {
  const auto deployment = clearance::config::loadDeploymentConfig(args.config);
  cs::System system(deployment);
  const auto& model = system.model();
  // Before the participant: Fast DDS's threads (reception, asynchronous send) inherit it.
  ct::applySchedule(deployment.services.proximity, "clearance-proximity");
  ct::Participant participant(deployment.dds, args.domain, "clearance_proximity");
  ct::Reader<msg::RobotState> states(participant);
  ct::Reader<msg::Obstacle> obstacles(participant);
  ct::Reader<msg::ControllerStatus> controller(participant);
  ct::Writer<msg::ProximityFrame> frames(participant);
  ct::HealthReporter health(participant, "proximity");

  World world(system);
  cp::ProximityData data(*system.setup.proximity);
  clearance::model::Data kinematics(model);
  ct::FrameEncoder encoder(system);
  msg::ProximityFrame frame;
  msg::RobotState state;
  ct::reserveToBounds(state);
  msg::Obstacle obstacle;
  msg::ControllerStatus status;
  Eigen::VectorXd q(model.nq), v(model.nv);
  std::uint64_t seq = 0, last_state = 0, bad_states = 0;
  ct::CycleStats stats;
  std::uint64_t deadline_misses = 0;
  const double period_us = 1e6 / deployment.control.rate_hz;

  ct::announceReady("proximity");
  while (!ct::stopRequested()) {
    // Between cycles: obstacles and the pairs the controller needs exactly.
    for (ct::Change c; (c = obstacles.takeNext(obstacle)) != ct::Change::kNone;)
      world.apply(obstacle, c == ct::Change::kDisposed);
    bool have_status = false;
    while (controller.take(status))
      have_status = true;
    if (have_status) {
      std::fill(data.always_exact.begin(), data.always_exact.end(), 0);
      for (const std::uint32_t key : status.exact_pairs())
        if (key < data.always_exact.size()) data.always_exact[key] = 1;
    }
    if (!states.waitForData(std::chrono::milliseconds(100))) {
      health.tick("ready", stats, deadline_misses, frames.incompatibleQos());
      continue;
    }
    // The newest state only: a frame for an older one would arrive staler still.
    bool fresh = false;
    while (states.take(state))
      fresh = true;
    if (!fresh || state.seq() <= last_state) continue;
    if (!ct::fromMessage(state, q, v) || !q.allFinite()) {
      ++bad_states;
      continue;
    }
    last_state = state.seq();
    const std::int64_t t0 = ct::monotonicNs();
    clearance::model::forwardKinematics(model, kinematics, q);
    cp::computeProximity(*system.setup.proximity, model, kinematics, *system.setup.obstacles, data);
    const double compute_us = static_cast<double>(ct::monotonicNs() - t0) * 1e-3;
    encoder.encode(data, state.seq(), state.stamp_ns(), ++seq, ct::monotonicNs(), compute_us,
                   frame);
    frames.write(frame);
    const double cycle_us = static_cast<double>(ct::monotonicNs() - t0) * 1e-3;
    if (cycle_us > period_us) ++deadline_misses;
    stats.add(cycle_us);
    health.tick("running", stats, deadline_misses,
                frames.incompatibleQos() + states.incompatibleQos() + obstacles.incompatibleQos(),
                bad_states ? "bad states " + std::to_string(bad_states) : std::string());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return ct::serviceMain(argc, argv, "clearance-proximity", run);
}
