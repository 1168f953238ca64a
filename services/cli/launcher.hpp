#pragma once
// Starts, watches and stops the four service processes of one deployment (clearance launch).
// Processes are ended by their pid only: SIGTERM, then SIGKILL after a grace period.

#include <sys/types.h>

#include <atomic>
#include <optional>
#include <string>
#include <vector>

namespace clearance::cli {

struct LaunchOptions {
  std::string config;         ///< absolute deployment path
  std::optional<int> domain;  ///< --domain
  std::string scenario;       ///< --scenario for the sequencer
  double timeout_s = 120.0;   ///< for all four READY lines
  std::string logs;           ///< folder of the services' logs
};

class Launcher {
 public:
  /// The service names, in start order.
  static const std::vector<std::string>& services();

  explicit Launcher(LaunchOptions options);
  ~Launcher();  ///< stops whatever still runs

  /// Starts the four and waits for their READY lines. 0 when all are ready; else reports the
  /// failed service on stderr (exit code, last 20 log lines, log path), stops the others and
  /// returns 2 (the service exited with 2: configuration) or 1.
  int start(const std::atomic<bool>& interrupted);
  /// The index of a service that exited, if any (reaped).
  std::optional<int> deadService();
  std::string describeExit(int index) const;
  /// SIGTERM to each running service, SIGKILL after 5 s; reaps them. When one was killed by a
  /// signal, cleans the shared memory (cleanFastDdsShm) once all have stopped.
  void stopAll();
  std::string logPath(const std::string& service) const;
  pid_t pid(int index) const { return procs_[static_cast<std::size_t>(index)].pid; }

 private:
  struct Proc {
    std::string name, log;
    pid_t pid = -1;
    bool running = false;
    int status = 0;
  };
  void spawn(Proc& p);
  bool logHasReady(const Proc& p) const;
  static std::string tail(const std::string& path, int lines);

  LaunchOptions options_;
  std::string bin_dir_;
  std::vector<Proc> procs_;
  bool shm_cleaned_ = false;  ///< after a crash, once
};

}  // namespace clearance::cli
