#pragma once
// What every service process shares: its command line, SIGINT/SIGTERM, the READY line, the
// period timer of its loop, cycle statistics and the 1 Hz health message, CPU pinning and
// real-time priority.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "clearance/config/deployment.hpp"
#include "clearance/transport/messages.hpp"

namespace clearance::transport {

class Participant;
template <class Msg>
class Writer;

struct ServiceArgs {
  std::string config;         ///< --config DEPLOYMENT.yaml
  std::optional<int> domain;  ///< --domain N
  std::string scenario;       ///< --scenario FILE (sequencer)
  bool start_now = false;     ///< --start (sequencer: do not wait for a start command)
};

/// Parses `SERVICE --config FILE [--domain N] [--scenario FILE] [--start]`. On a bad command
/// line prints the usage and exits with code 2.
ServiceArgs parseServiceArgs(int argc, char** argv, const std::string& service);

/// A service's main(): parses the command line, installs the stop handler and runs `run`. A
/// configuration or DDS start-up error is printed and exits 2, any other exception exits 1.
int serviceMain(int argc, char** argv, const std::string& service,
                const std::function<int(const ServiceArgs&)>& run);

/// SIGINT and SIGTERM set a flag the loops poll; they never interrupt a cycle.
void installStopHandler();
bool stopRequested();

/// "READY <service>" on stdout, flushed: what `clearance launch` waits for.
void announceReady(const std::string& service);

/// Pins the calling thread and sets its SCHED_FIFO priority as the deployment asks. A refusal
/// (no permission, no such core) is a warning on stderr, never a failure.
void applySchedule(const config::ServiceConfig& schedule, const std::string& service);

/// A periodic deadline on CLOCK_MONOTONIC with absolute sleeps (no drift).
class PeriodTimer {
 public:
  explicit PeriodTimer(double rate_hz);
  /// Sleeps until the next period. Returns false when that period had already passed (a
  /// deadline miss); the timer then restarts from now instead of bursting to catch up.
  bool wait();
  std::int64_t periodNs() const { return period_ns_; }

 private:
  std::int64_t period_ns_;
  std::int64_t next_ns_;
};

/// Cycle times of the last window (one health period).
class CycleStats {
 public:
  CycleStats();
  void add(double us);
  /// p50 and p99 of the window, and its count; clears it.
  void take(double& p50, double& p99, std::size_t& count);

 private:
  std::vector<double> window_;
};

/// The service's rt/clearance/health writer, published once a second.
class HealthReporter {
 public:
  HealthReporter(Participant& participant, std::string service);
  ~HealthReporter();
  /// A second has passed since the last report: the next tick publishes.
  bool due() const;
  /// Call every cycle (cheap); publishes when a second has passed since the last report.
  void tick(const std::string& state, CycleStats& stats, std::uint64_t deadline_misses,
            std::uint64_t incompatible_qos, const std::string& detail = {});
  /// Publishes now.
  void publish(const std::string& state, double rate_hz, double p50, double p99,
               std::uint64_t deadline_misses, std::uint64_t incompatible_qos,
               const std::string& detail);

 private:
  std::string service_;
  std::unique_ptr<Writer<msg::Health>> writer_;
  msg::Health message_;
  std::uint64_t seq_ = 0;
  std::int64_t last_ns_ = 0;
};

}  // namespace clearance::transport
