#include "clearance/transport/service.hpp"

#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <iostream>

#include "clearance/config/error.hpp"
#include "clearance/transport/clock.hpp"
#include "clearance/transport/error.hpp"
#include "clearance/transport/writer.hpp"

namespace clearance::transport {
namespace {

std::atomic<bool> g_stop{false};

void onSignal(int) {
  g_stop.store(true);
}

[[noreturn]] void usage(const std::string& service, const std::string& problem) {
  std::cerr << service << ": " << problem << "\n"
            << "usage: " << service << " --config DEPLOYMENT.yaml [--domain N]"
            << (service == "clearance-sequencer" ? " [--scenario FILE] [--start]" : "") << "\n";
  std::exit(2);
}

}  // namespace

ServiceArgs parseServiceArgs(int argc, char** argv, const std::string& service) {
  ServiceArgs args;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(service, a + ": expected a value");
      return argv[++i];
    };
    if (a == "--config") {
      args.config = value();
    } else if (a == "--domain") {
      const std::string v = value();
      try {
        std::size_t used = 0;
        args.domain = std::stoi(v, &used);
        if (used != v.size()) throw std::invalid_argument(v);
      } catch (const std::exception&) {
        usage(service, "--domain '" + v + "': expected an integer 0..232");
      }
    } else if (a == "--scenario" && service == "clearance-sequencer") {
      args.scenario = value();
    } else if (a == "--start" && service == "clearance-sequencer") {
      args.start_now = true;
    } else if (a == "--help" || a == "-h") {
      usage(service, "runs one Clearance service");
    } else {
      usage(service, "unknown option '" + a + "'");
    }
  }
  if (args.config.empty()) usage(service, "--config is required");
  return args;
}

int serviceMain(int argc, char** argv, const std::string& service,
                const std::function<int(const ServiceArgs&)>& run) {
  const ServiceArgs args = parseServiceArgs(argc, argv, service);
  installStopHandler();
  try {
    return run(args);
  } catch (const config::ConfigError& e) {
    std::cerr << service << ": " << e.what() << "\n";
    return 2;
  } catch (const StartupError& e) {
    std::cerr << service << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << service << ": " << e.what() << "\n";
    return 1;
  }
}

void installStopHandler() {
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool stopRequested() {
  return g_stop.load(std::memory_order_relaxed);
}

void announceReady(const std::string& service) {
  std::cout << "READY " << service << std::endl;
}

void applySchedule(const config::ServiceConfig& schedule, const std::string& service) {
  // Fast DDS 2.9's asynchronous writer thread retries try_lock on a writer's mutex in a loop
  // (rmw_fastrtps#666). Inheriting SCHED_FIFO and a one-core pin from this thread, it can spin on
  // the core the lock's holder needs, at the same priority, which never yields: seen as a
  // 1 kHz robot-state at 92 % CPU whose controller never ran again.
  if (schedule.cpu >= 0 && schedule.priority > 0)
    std::cerr << service << ": warning: cpu " << schedule.cpu << " with SCHED_FIFO priority "
              << schedule.priority
              << ": Fast DDS's asynchronous writer thread inherits both and can livelock this "
                 "process on that core; prefer a priority without a pin\n";
  if (schedule.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(schedule.cpu, &set);
    const int rc = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
    if (rc != 0)
      std::cerr << service << ": warning: could not pin to CPU " << schedule.cpu << ": "
                << std::strerror(rc) << " (running unpinned)\n";
  }
  if (schedule.priority > 0) {
    sched_param p{};
    p.sched_priority = schedule.priority;
    const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
    if (rc != 0)
      std::cerr << service << ": warning: could not set SCHED_FIFO priority " << schedule.priority
                << ": " << std::strerror(rc) << " (running with the default scheduler)\n";
  }
}

PeriodTimer::PeriodTimer(double rate_hz)
    : period_ns_(static_cast<std::int64_t>(1e9 / rate_hz + 0.5)),
      next_ns_(monotonicNs() + period_ns_) {}

bool PeriodTimer::wait() {
  const std::int64_t now = monotonicNs();
  if (now > next_ns_) {
    next_ns_ = now + period_ns_;
    return false;
  }
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(next_ns_ / 1000000000);
  ts.tv_nsec = static_cast<long>(next_ns_ % 1000000000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
  next_ns_ += period_ns_;
  return true;
}

CycleStats::CycleStats() {
  window_.reserve(8192);
}

void CycleStats::add(double us) {
  if (window_.size() < window_.capacity()) window_.push_back(us);
}

void CycleStats::take(double& p50, double& p99, std::size_t& count) {
  count = window_.size();
  p50 = p99 = 0.0;
  if (!window_.empty()) {
    std::sort(window_.begin(), window_.end());
    p50 = window_[window_.size() / 2];
    p99 = window_[std::min(window_.size() - 1, window_.size() * 99 / 100)];
  }
  window_.clear();
}

HealthReporter::HealthReporter(Participant& participant, std::string service)
    : service_(std::move(service)),
      writer_(std::make_unique<Writer<msg::Health>>(participant)),
      last_ns_(monotonicNs()) {}

HealthReporter::~HealthReporter() = default;

bool HealthReporter::due() const {
  return monotonicNs() - last_ns_ >= 1000000000;
}

void HealthReporter::tick(const std::string& state, CycleStats& stats,
                          std::uint64_t deadline_misses, std::uint64_t incompatible_qos,
                          const std::string& detail) {
  const std::int64_t now = monotonicNs();
  if (now - last_ns_ < 1000000000) return;
  double p50 = 0, p99 = 0;
  std::size_t count = 0;
  stats.take(p50, p99, count);
  const double rate = static_cast<double>(count) * 1e9 / static_cast<double>(now - last_ns_);
  last_ns_ = now;
  publish(state, rate, p50, p99, deadline_misses, incompatible_qos, detail);
}

void HealthReporter::publish(const std::string& state, double rate_hz, double p50, double p99,
                             std::uint64_t deadline_misses, std::uint64_t incompatible_qos,
                             const std::string& detail) {
  message_.service(service_);
  message_.seq(++seq_);
  message_.stamp_ns(monotonicNs());
  message_.state(state);
  message_.rate_hz(rate_hz);
  message_.cycle_p50_us(p50);
  message_.cycle_p99_us(p99);
  message_.deadline_misses(deadline_misses);
  message_.incompatible_qos(incompatible_qos);
  message_.detail(detail.substr(0, 127));
  writer_->write(message_);
}

}  // namespace clearance::transport
