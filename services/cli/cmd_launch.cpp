// clearance launch --config DEPLOYMENT.yaml [--record DIR] [--domain N] [--scenario FILE]
//                  [--timeout S] [--logs DIR]
// Starts the four services from one deployment file, a log per service, and waits for each to
// report READY. On a failed start: the service, its exit code, the last 20 lines of its log and
// the log's path; the others are stopped; exit 2 for a configuration error, 1 otherwise. Then it
// runs until Ctrl-C or until a service dies (exit 1), stopping all of them. With --record it
// joins the system as a DDS participant, records the run until the scenario is done and writes
// DIR/summary.json, DIR/timeseries.csv and the figures (recorder.hpp).
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "cli.hpp"
#include "launcher.hpp"
#include "recorder.hpp"

extern char** environ;

namespace clearance::cli {
namespace {

std::atomic<bool> g_interrupted{false};
void onInterrupt(int) {
  g_interrupted.store(true);
}

int runLaunch(const std::vector<std::string>& argv) {
  const Args args(argv, {}, {"config", "record", "domain", "scenario", "timeout", "logs"});
  LaunchOptions options;
  options.config = std::filesystem::absolute(args.require("config")).string();
  if (!std::filesystem::exists(options.config))
    throw UsageError("--config: no file '" + options.config + "'");
  options.domain = domainOption(args);
  options.scenario = args.get("scenario").value_or("");
  options.timeout_s = args.get("timeout") ? args.number("timeout") : 120.0;
  const std::string record = args.get("record").value_or("");
  options.logs =
      args.get("logs").value_or(record.empty() ? (std::filesystem::temp_directory_path() /
                                                  ("clearance-launch-" + std::to_string(getpid())))
                                                     .string()
                                               : (std::filesystem::path(record) / "logs").string());
  // Before anything starts: a folder that cannot be written would lose the whole run.
  for (const std::string& dir : {record, options.logs}) {
    if (dir.empty()) continue;
    std::error_code error;
    std::filesystem::create_directories(dir, error);
    if (error || access(dir.c_str(), W_OK) != 0)
      throw UsageError(std::string(dir == record ? "--record " : "--logs ") + dir +
                       ": cannot write there (" +
                       (error ? error.message() : std::string("not writable")) + ")");
  }
  struct sigaction sa {};
  sa.sa_handler = onInterrupt;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  Launcher launcher(options);
  std::unique_ptr<Recorder> recorder;
  if (!record.empty()) recorder = std::make_unique<Recorder>(options, record);
  const int started = launcher.start(g_interrupted);
  if (started != 0) return started;
  std::cerr << "launch: all four services ready; logs in " << options.logs << "\n";
  int code = 0;
  while (!g_interrupted.load()) {
    if (const auto dead = launcher.deadService()) {
      std::cerr << "launch: " << launcher.describeExit(*dead) << "\n";
      code = 1;
      break;
    }
    if (recorder) {
      recorder->poll();  // waits for the next frame
      if (recorder->scenarioDone()) break;
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  launcher.stopAll();
  if (recorder) {
    const bool success = recorder->finish(launcher.logPath("sequencer"));
    std::cout << recorder->summaryText() << "\n";
    if (code == 0 && !success) code = 1;
  }
  return code;
}

}  // namespace

CLEARANCE_CLI_VERB("launch",
                   "start the four services from a deployment file (robot-state, proximity, "
                   "controller, sequencer); --record DIR writes the run's summary",
                   runLaunch);

}  // namespace clearance::cli
