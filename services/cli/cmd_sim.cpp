// clearance sim --config DEPLOYMENT.yaml [--scenario FILE] [--out DIR] [--no-avoidance]
//               [--proximity-lag N] [--transition plain|joint|task] [--event NAME@T]...
//               [--volumes stpbv|hull] [--solver projection|hqp] [--joint-clamping] [--json]
// Runs a scenario in one process with a fixed time step: the simulated robot, proximity, the
// controller and the sequencer. Progress on stderr; the summary JSON on stdout. Exit 0 when the
// scenario's success clauses hold, 1 when it ran but did not succeed, 2 on bad input.

#include <iostream>

#include "clearance/sequencer/simulation.hpp"
#include "cli.hpp"

namespace clearance::cli {
namespace {

int runSim(const std::vector<std::string>& argv) {
  const Args args(
      argv, {"no-avoidance", "joint-clamping", "json", "quiet"},
      {"config", "scenario", "out", "proximity-lag", "transition", "event", "volumes", "solver"});
  sequencer::SimOptions options;
  options.deployment = args.require("config");
  options.scenario = args.get("scenario").value_or("");
  options.out_dir = args.get("out").value_or("");
  options.no_avoidance = args.flag("no-avoidance");
  options.joint_clamping = args.flag("joint-clamping");
  if (const auto lag = args.get("proximity-lag")) {
    const double n = args.number("proximity-lag");
    if (n != static_cast<int>(n) || n < 0)
      throw UsageError("--proximity-lag: expected a whole number of steps >= 0, got '" + *lag +
                       "'");
    options.proximity_lag = static_cast<int>(n);
  }
  options.transition = args.get("transition").value_or("");
  options.volumes = args.get("volumes").value_or("");
  options.solver = args.get("solver").value_or("");
  if (!options.solver.empty() && options.solver != "projection" && options.solver != "hqp")
    throw UsageError("--solver: expected projection or hqp, got '" + options.solver + "'");
  if (!options.volumes.empty() && options.volumes != "stpbv" && options.volumes != "hull")
    throw UsageError("--volumes: expected stpbv or hull, got '" + options.volumes + "'");
  for (const std::string& e : args.all("event")) {
    const auto at = e.rfind('@');
    if (at == std::string::npos || at == 0)
      throw UsageError("--event: expected NAME@T (seconds), got '" + e + "'");
    try {
      std::size_t used = 0;
      const double t = std::stod(e.substr(at + 1), &used);
      if (used != e.size() - at - 1 || !(t >= 0)) throw std::invalid_argument("bad");
      options.events.emplace_back(e.substr(0, at), t);
    } catch (const std::exception&) {
      throw UsageError("--event: expected NAME@T with T a time >= 0 in seconds, got '" + e + "'");
    }
  }
  if (!args.flag("quiet")) options.progress = &std::cerr;
  const sequencer::SimResult result = sequencer::runSimulation(options);
  if (!args.flag("quiet"))
    for (const auto& line : result.success_report)
      std::cerr << "sim: " << line << "\n";
  std::cout << sequencer::summaryJson(result) << "\n";
  return result.success ? 0 : 1;
}

}  // namespace

CLEARANCE_CLI_VERB("sim", "run a scenario in one process (robot, proximity, controller, sequencer)",
                   runSim);

}  // namespace clearance::cli
