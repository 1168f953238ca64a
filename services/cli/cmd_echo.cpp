// clearance echo TOPIC --config D [--count N] [--timeout S] [--domain N]
//   prints each sample of rt/clearance/TOPIC as one JSON line (dds_json.cpp; the keys are a
//   contract). TOPIC: robot_description robot_state proximity joint_command obstacles
//   task_command sequencer_command controller_status health.
// clearance status --config D [--timeout S] [--domain N]
//   one JSON object: each service's last health; exit 0 when all four are alive.
#include <chrono>
#include <iostream>
#include <map>

#include "clearance/config/deployment.hpp"
#include "clearance/transport/participant.hpp"
#include "clearance/transport/reader.hpp"
#include "cli.hpp"
#include "dds_json.hpp"

namespace clearance::cli {
namespace {

namespace ct = clearance::transport;
using Clock = std::chrono::steady_clock;

template <class Msg>
int echo(ct::Participant& participant, long long count, double timeout_s) {
  ct::Reader<Msg> reader(participant);
  Msg m;
  long long printed = 0;
  const auto deadline =
      Clock::now() + std::chrono::milliseconds(static_cast<long long>(timeout_s * 1000));
  while ((count <= 0 || printed < count) && (timeout_s <= 0 || Clock::now() < deadline)) {
    if (!reader.waitForData(std::chrono::milliseconds(100))) continue;
    for (ct::Change c;
         (count <= 0 || printed < count) && (c = reader.takeNext(m)) != ct::Change::kNone;) {
      nlohmann::json j = toJson(m);
      if (c == ct::Change::kDisposed) j["disposed"] = true;
      std::cout << j.dump() << "\n" << std::flush;
      ++printed;
    }
  }
  return printed > 0 ? 0 : 4;
}

int runEcho(const std::vector<std::string>& argv) {
  if (argv.empty() || argv[0].rfind("--", 0) == 0) throw UsageError("echo: expected a TOPIC");
  const std::string topic = argv[0];
  const Args args(std::vector<std::string>(argv.begin() + 1, argv.end()), {},
                  {"config", "domain", "count", "timeout"});
  const auto deployment = config::loadDeploymentConfig(args.require("config"));
  ct::Participant participant(deployment.dds, domainOption(args), "clearance_echo");
  const long long count = args.get("count") ? static_cast<long long>(args.number("count")) : 0;
  const double timeout = args.get("timeout") ? args.number("timeout") : 0.0;
  if (topic == "robot_description") return echo<msg::RobotDescription>(participant, count, timeout);
  if (topic == "robot_state") return echo<msg::RobotState>(participant, count, timeout);
  if (topic == "proximity") return echo<msg::ProximityFrame>(participant, count, timeout);
  if (topic == "joint_command") return echo<msg::JointCommand>(participant, count, timeout);
  if (topic == "obstacles") return echo<msg::Obstacle>(participant, count, timeout);
  if (topic == "task_command") return echo<msg::TaskCommand>(participant, count, timeout);
  if (topic == "sequencer_command") return echo<msg::SequencerCommand>(participant, count, timeout);
  if (topic == "controller_status") return echo<msg::ControllerStatus>(participant, count, timeout);
  if (topic == "health") return echo<msg::Health>(participant, count, timeout);
  throw UsageError("echo: unknown topic '" + topic +
                   "'; expected robot_description, robot_state, proximity, joint_command, "
                   "obstacles, task_command, sequencer_command, controller_status or health");
}

int runStatus(const std::vector<std::string>& argv) {
  const Args args(argv, {}, {"config", "domain", "timeout"});
  const auto deployment = config::loadDeploymentConfig(args.require("config"));
  ct::Participant participant(deployment.dds, domainOption(args), "clearance_status");
  ct::Reader<msg::Health> reader(participant);
  const double timeout = args.get("timeout") ? args.number("timeout") : 3.0;
  const auto deadline =
      Clock::now() + std::chrono::milliseconds(static_cast<long long>(timeout * 1000));
  std::map<std::string, nlohmann::json> seen;
  msg::Health h;
  while (Clock::now() < deadline && seen.size() < 4) {
    reader.waitForData(std::chrono::milliseconds(100));
    while (reader.take(h))
      seen[h.service().to_string()] = toJson(h);
  }
  nlohmann::json out = nlohmann::json::object();
  bool all = true;
  for (const char* s : {"robot_state", "proximity", "controller", "sequencer"}) {
    out[s] = seen.count(s) ? seen[s] : nlohmann::json(nullptr);
    all = all && seen.count(s);
  }
  out["alive"] = all;
  std::cout << out.dump() << "\n";
  return all ? 0 : 1;
}

}  // namespace

CLEARANCE_CLI_VERB("echo", "print a DDS topic's samples as JSON lines", runEcho);
CLEARANCE_CLI_VERB("status", "the four services' health as one JSON object", runStatus);

}  // namespace clearance::cli
