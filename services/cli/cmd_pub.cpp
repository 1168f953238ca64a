// clearance pub obstacle add|move|remove --config D --name N [--shape sphere|box|capsule]
//                 [--radius R] [--size X,Y,Z] [--length L] [--position X,Y,Z] [--frame F]
//                 [--activation A]
// clearance pub task push|remove|update|move_target|set_level --config D --spec JSON [--timeout S]
//   waits for the controller and for its reply: exit 0 accepted, 3 refused (the reason on
//   stderr), 4 no controller within the timeout.
// clearance pub event NAME --config D        (the sequencer's `when: {event: NAME}`)
// clearance pub start|pause --config D
// Every form takes --domain N (else CLEARANCE_DOMAIN_ID, else the deployment's dds.domain).
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <optional>
#include <thread>

#include "clearance/config/deployment.hpp"
#include "clearance/transport/clock.hpp"
#include "clearance/transport/convert.hpp"
#include "clearance/transport/participant.hpp"
#include "clearance/transport/reader.hpp"
#include "clearance/transport/writer.hpp"
#include "cli.hpp"
#include "dds_json.hpp"

namespace clearance::cli {
namespace {

namespace ct = clearance::transport;
using Clock = std::chrono::steady_clock;

/// Waits for a matched reader of another process (`local_readers`: this process's own readers
/// of the topic, which match at once), writes, and waits until every matched reader
/// acknowledged the sample, so that the process can exit without losing it.
template <class Msg>
bool deliver(ct::Writer<Msg>& writer, const Msg& m, double timeout_s, const char* what,
             int local_readers = 0) {
  const auto timeout = std::chrono::milliseconds(static_cast<long long>(timeout_s * 1000));
  if (!writer.waitForMatch(local_readers + 1, timeout)) {
    std::cerr << "pub: no reader of " << writer.topic() << " within " << timeout_s << " s (" << what
              << " not running?";
    if (writer.incompatibleQos() > 0)
      std::cerr << "; " << writer.incompatibleQos() << " readers with incompatible QoS";
    std::cerr << ")\n";
    return false;
  }
  writer.write(m);
  return writer.waitForAcknowledgments(timeout);
}

/// Whether `echo` is `mine` as the world keeper writes it back (it re-encodes what it read).
bool sameObstacle(const msg::Obstacle& mine, const msg::Obstacle& echo) {
  if (mine.name() != echo.name() || mine.shape() != echo.shape() || mine.frame() != echo.frame() ||
      std::abs(mine.radius() - echo.radius()) > 1e-12 ||
      std::abs(mine.length() - echo.length()) > 1e-12)
    return false;
  for (std::size_t i = 0; i < 3; ++i)
    if (std::abs(mine.half_extents()[i] - echo.half_extents()[i]) > 1e-12) return false;
  for (std::size_t i = 0; i < 7; ++i)
    if (std::abs(mine.pose()[i] - echo.pose()[i]) > 1e-9) return false;
  return true;
}

/// After an add or move: waits until the world keeper (clearance-sequencer, which republishes
/// every obstacle with its own transient-local writer) holds this obstacle, seen as its echo
/// from another process. Without that wait the app could exit before the keeper's reader had
/// matched its writer (proximity matched first): the obstacle then lived only as long as the
/// proximity that got it, and a restarted proximity never saw it. When no sequencer reports
/// health within kKeeperDiscovery, there is no keeper to wait for.
bool waitForWorldKeeper(ct::Reader<msg::Obstacle>& echoes, ct::Reader<msg::Health>& healths,
                        const msg::Obstacle& mine, double timeout_s) {
  // Health comes at 1 Hz, after discovery: three periods and a half.
  constexpr auto kKeeperDiscovery = std::chrono::milliseconds(3500);
  const auto start = Clock::now();
  const auto timeout = std::chrono::milliseconds(static_cast<long long>(timeout_s * 1000));
  bool keeper = false;
  msg::Obstacle echo;
  msg::Health health;
  while (Clock::now() - start < timeout) {
    while (healths.take(health))
      keeper = keeper || health.service().to_string() == "sequencer";
    for (ct::Change c; (c = echoes.takeNext(echo)) != ct::Change::kNone;)
      if (c == ct::Change::kData && echoes.lastFromOtherParticipant() && sameObstacle(mine, echo))
        return true;
    if (!keeper && Clock::now() - start > kKeeperDiscovery) {
      std::cerr << "pub: no world keeper (clearance-sequencer) on this domain: obstacle "
                << mine.name().to_string() << " lasts as long as the proximity that has it\n";
      return true;
    }
    echoes.waitForData(std::chrono::milliseconds(20));
  }
  std::cerr << "pub: the world keeper (clearance-sequencer) did not confirm obstacle "
            << mine.name().to_string() << " within " << timeout_s << " s\n";
  return false;
}

int pubObstacle(const std::string& verb, const Args& args) {
  const auto deployment = config::loadDeploymentConfig(args.require("config"));
  msg::Obstacle m;
  m.name(args.require("name"));
  const std::string shape = args.get("shape").value_or("sphere");
  if (shape == "sphere") {
    m.shape(msg::SHAPE_SPHERE);
  } else if (shape == "box") {
    m.shape(msg::SHAPE_BOX);
  } else if (shape == "capsule") {
    m.shape(msg::SHAPE_CAPSULE);
  } else {
    throw UsageError("--shape: '" + shape + "'; expected sphere, box or capsule");
  }
  if (args.get("radius")) m.radius(args.number("radius"));
  if (args.get("length")) m.length(args.number("length"));
  if (const auto s = args.get("size")) {
    const auto v = parseNumberList(*s, "--size");
    if (v.size() != 3) throw UsageError("--size: expected X,Y,Z");
    for (std::size_t i = 0; i < 3; ++i)
      m.half_extents()[i] = 0.5 * v[i];
  }
  m.pose({0, 0, 0, 0, 0, 0, 1});
  if (const auto p = args.get("position")) {
    const auto v = parseNumberList(*p, "--position");
    if (v.size() != 3) throw UsageError("--position: expected X,Y,Z");
    for (std::size_t i = 0; i < 3; ++i)
      m.pose()[i] = v[i];
  }
  m.frame(args.get("frame").value_or("world"));
  if (args.get("activation")) m.activation_distance(args.number("activation"));
  const double timeout = args.get("timeout") ? args.number("timeout") : 10.0;
  // The keeper's own checks, here: a bad obstacle is refused before anything is sent (the
  // obstacle topic has no reply to carry a refusal back), and before DDS starts.
  if (verb == "add") ct::fromMessage(m);
  ct::Participant participant(deployment.dds, domainOption(args), "clearance_pub");
  ct::Writer<msg::Obstacle> writer(participant);
  // Add and move read the echo of the world keeper; remove creates no reader (a reader joining
  // makes the keeper write its world again, which must not race with the removal).
  std::optional<ct::Reader<msg::Obstacle>> echoes;
  std::optional<ct::Reader<msg::Health>> healths;
  if (verb == "add" || verb == "move") {
    echoes.emplace(participant);
    healths.emplace(participant);
  }
  bool ok = false;
  if (verb == "add" || verb == "move") {
    ok = deliver(writer, m, timeout, "proximity or the sequencer", 1) &&
         waitForWorldKeeper(*echoes, *healths, m, timeout);
  } else if (verb == "remove") {
    const auto t = std::chrono::milliseconds(static_cast<long long>(timeout * 1000));
    ok = writer.waitForMatch(1, t);
    if (ok) {
      writer.write(m);  // an instance must exist in this writer before it can be disposed
      writer.dispose(m);
      ok = writer.waitForAcknowledgments(t);
    }
  } else {
    throw UsageError("pub obstacle: '" + verb + "'; expected add, move or remove");
  }
  if (!ok) return 4;
  std::cerr << "pub: obstacle " << m.name().to_string() << " " << verb << "\n";
  return 0;
}

int pubTask(const std::string& op, const Args& args) {
  const auto deployment = config::loadDeploymentConfig(args.require("config"));
  nlohmann::json spec;
  try {
    spec = nlohmann::json::parse(args.require("spec"));
  } catch (const nlohmann::json::exception& e) {
    throw UsageError(std::string("--spec: not JSON: ") + e.what());
  }
  const std::string id =
      "cli-" + std::to_string(getpid()) + "-" + std::to_string(ct::monotonicNs() % 1000000000);
  msg::TaskCommand command;
  try {
    command = taskCommandFromJson(op, spec, id);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--spec: ") + e.what());
  }
  const double timeout = args.get("timeout") ? args.number("timeout") : 10.0;
  ct::Participant participant(deployment.dds, domainOption(args), "clearance_pub");
  ct::Reader<msg::ControllerStatus> status_reader(participant);
  ct::Writer<msg::TaskCommand> writer(participant);
  const auto deadline =
      Clock::now() + std::chrono::milliseconds(static_cast<long long>(timeout * 1000));
  if (!deliver(writer, command, timeout, "the controller")) return 4;
  msg::ControllerStatus status;
  while (Clock::now() < deadline) {
    status_reader.waitForData(std::chrono::milliseconds(50));
    while (status_reader.take(status))
      for (const msg::CommandReply& r : status.replies())
        if (r.request_id().to_string() == id) {
          if (r.accepted()) {
            std::cerr << "pub: task command " << id << " accepted\n";
            return 0;
          }
          std::cerr << "pub: task command " << id << " refused: " << r.reason().to_string() << "\n";
          return 3;
        }
  }
  std::cerr << "pub: no reply from the controller within " << timeout << " s\n";
  return 4;
}

int pubSequencer(const std::string& verb, const std::vector<std::string>& rest, const Args& args) {
  const auto deployment = config::loadDeploymentConfig(args.require("config"));
  ct::Participant participant(deployment.dds, domainOption(args), "clearance_pub");
  ct::Writer<msg::SequencerCommand> writer(participant);
  msg::SequencerCommand m;
  if (verb == "event") {
    if (rest.empty()) throw UsageError("pub event: expected NAME");
    m.op(msg::SEQ_EVENT);
    m.event_name(rest.front());
  } else {
    m.op(verb == "start" ? msg::SEQ_START : msg::SEQ_PAUSE);
  }
  const double timeout = args.get("timeout") ? args.number("timeout") : 10.0;
  return deliver(writer, m, timeout, "the sequencer") ? 0 : 4;
}

int runPub(const std::vector<std::string>& argv) {
  if (argv.empty())
    throw UsageError("pub: expected obstacle add|move|remove, task OP, event NAME, start or pause");
  const std::string what = argv[0];
  std::vector<std::string> positional;
  std::size_t i = 1;
  while (i < argv.size() && argv[i].rfind("--", 0) != 0)
    positional.push_back(argv[i++]);
  const std::vector<std::string> options(argv.begin() + static_cast<long>(i), argv.end());
  const Args args(options, {},
                  {"config", "domain", "name", "shape", "radius", "length", "size", "position",
                   "frame", "activation", "spec", "timeout"});
  if (what == "obstacle") {
    if (positional.empty()) throw UsageError("pub obstacle: expected add, move or remove");
    return pubObstacle(positional[0], args);
  }
  if (what == "task") {
    if (positional.empty())
      throw UsageError("pub task: expected push, remove, update, move_target or set_level");
    return pubTask(positional[0], args);
  }
  if (what == "event" || what == "start" || what == "pause")
    return pubSequencer(what, positional, args);
  throw UsageError("pub: '" + what + "'; expected obstacle, task, event, start or pause");
}

}  // namespace

CLEARANCE_CLI_VERB("pub", "publish an obstacle, a task command or a sequencer command over DDS",
                   runPub);

}  // namespace clearance::cli
