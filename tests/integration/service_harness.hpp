#pragma once
// The four services as real child processes of a test, each spawned by the test itself so that
// it knows their pids (to kill -9 one, to restart it) and ends only what it started: SIGTERM,
// a grace period, SIGKILL, waitpid. Every child gets the test's domain (--domain and
// CLEARANCE_DOMAIN_ID) and the loopback QoS profiles (CLEARANCE_QOS_PROFILES); its stdout and
// stderr go to DIR/<name>.log. Background CLI processes (a long `clearance echo`) use the same
// Child.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "shared_data.hpp"
#include "test_domain.hpp"

extern char** environ;

namespace clearance::testing {

using SteadyClock = std::chrono::steady_clock;

/// The folder of the service binaries: beside the CLI ($CLEARANCE_CLI), else the build's bin/.
inline std::string binDir() {
  if (const char* env = std::getenv("CLEARANCE_CLI"); env && *env)
    return std::filesystem::path(env).parent_path().string();
#ifdef CLEARANCE_BIN_DIR
  return CLEARANCE_BIN_DIR;
#else
  return ".";
#endif
}

inline std::string cli() {
  if (const char* env = std::getenv("CLEARANCE_CLI"); env && *env) return env;
  return binDir() + "/clearance";
}

/// "CLEARANCE_DOMAIN_ID=N CLEARANCE_QOS_PROFILES=... " for runCommand.
inline std::string shellEnv(int domain) {
  return "CLEARANCE_DOMAIN_ID=" + std::to_string(domain) +
         " CLEARANCE_QOS_PROFILES=" + testQosProfiles() + " ";
}

inline std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// One child process: spawned with argv, stdout+stderr to `log`.
class Child {
 public:
  Child() = default;
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() { stop(); }

  bool start(const std::vector<std::string>& args, int domain, const std::string& log) {
    log_ = log;
    std::vector<std::string> env;
    for (char** e = environ; *e; ++e) {
      const std::string v = *e;
      if (v.rfind("CLEARANCE_DOMAIN_ID=", 0) == 0 || v.rfind("CLEARANCE_QOS_PROFILES=", 0) == 0)
        continue;
      env.push_back(v);
    }
    env.push_back("CLEARANCE_DOMAIN_ID=" + std::to_string(domain));
    env.push_back("CLEARANCE_QOS_PROFILES=" + testQosProfiles());
    std::vector<std::string> a = args;
    std::vector<char*> argv, envp;
    for (auto& s : a)
      argv.push_back(s.data());
    argv.push_back(nullptr);
    for (auto& s : env)
      envp.push_back(s.data());
    envp.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                     O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    const int rc = posix_spawn(&pid_, a[0].c_str(), &actions, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) pid_ = -1;
    return rc == 0;
  }

  pid_t pid() const { return pid_; }
  const std::string& log() const { return log_; }
  bool running() {
    if (pid_ <= 0) return false;
    int status = 0;
    const pid_t r = waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      status_ = status;
      pid_ = -1;
      return false;
    }
    return true;
  }

  /// Waits for the child to exit by itself; its exit code, or -1 on a timeout or a signal.
  int wait(std::chrono::milliseconds timeout) {
    const auto deadline = SteadyClock::now() + timeout;
    while (running() && SteadyClock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (running()) return -1;
    return WIFEXITED(status_) ? WEXITSTATUS(status_) : -1;
  }

  /// kill -9 and reap.
  void kill9() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    waitpid(pid_, &status_, 0);
    pid_ = -1;
  }

  /// SIGTERM, up to `grace` for the exit, then SIGKILL; always reaped.
  void stop(std::chrono::milliseconds grace = std::chrono::milliseconds(3000)) {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGTERM);
    if (wait(grace) == -1 && pid_ > 0) kill9();
  }

  int status() const { return status_; }

 private:
  pid_t pid_ = -1;
  int status_ = 0;
  std::string log_;
};

/// Services: robot_state, proximity, controller, sequencer (with --start and a scenario).
class Services {
 public:
  static const std::vector<std::string>& names() {
    static const std::vector<std::string> n = {"robot_state", "proximity", "controller",
                                               "sequencer"};
    return n;
  }

  Services(int domain, std::string deployment, std::string scenario, std::string dir)
      : domain_(domain),
        deployment_(std::move(deployment)),
        scenario_(std::move(scenario)),
        dir_(std::move(dir)) {}
  ~Services() { stopAll(); }

  std::vector<std::string> argsOf(const std::string& name) const {
    std::string exe = "clearance-" + name;
    for (char& c : exe)
      if (c == '_') c = '-';
    std::vector<std::string> a = {binDir() + "/" + exe, "--config", deployment_, "--domain",
                                  std::to_string(domain_)};
    if (name == "sequencer") {
      a.push_back("--start");
      if (!scenario_.empty()) a.insert(a.end(), {"--scenario", scenario_});
    }
    return a;
  }
  std::string logOf(const std::string& name) const { return dir_ + "/" + name + ".log"; }

  /// Spawns one service and waits for its READY line (in its log, after `from` bytes).
  bool start(const std::string& name, std::string& why,
             std::chrono::milliseconds timeout = std::chrono::milliseconds(15000)) {
    const std::size_t from = readFile(logOf(name)).size();
    auto& child = children_[name];
    child = std::make_unique<Child>();
    if (!child->start(argsOf(name), domain_, logOf(name))) {
      why = "could not spawn " + name;
      return false;
    }
    const auto deadline = SteadyClock::now() + timeout;
    while (SteadyClock::now() < deadline) {
      const std::string log = readFile(logOf(name));
      if (log.find("READY " + name, from) != std::string::npos) return true;
      if (!child->running()) {
        why = name + " exited early; log:\n" + log;
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    why = name + ": no READY within the timeout; log:\n" + readFile(logOf(name));
    return false;
  }

  bool startAll(std::string& why) {
    for (const auto& n : names())
      if (!start(n, why)) return false;
    return true;
  }

  /// `clearance status` until all four are alive (exit 0).
  bool waitAlive(std::string& why,
                 std::chrono::milliseconds timeout = std::chrono::milliseconds(30000)) {
    const auto deadline = SteadyClock::now() + timeout;
    CommandResult r;
    while (SteadyClock::now() < deadline) {
      r = runCommand(shellEnv(domain_) + cli() + " status --config " + deployment_ +
                     " --timeout 4");
      if (r.exit_code == 0) return true;
    }
    why = "clearance status never reported all alive: " + r.output;
    return false;
  }

  Child& child(const std::string& name) { return *children_.at(name); }
  pid_t pid(const std::string& name) { return children_.at(name)->pid(); }
  void kill9(const std::string& name) { children_.at(name)->kill9(); }

  /// Every child still running (the names of the dead in `dead`).
  bool allRunning(std::string& dead) {
    bool all = true;
    for (auto& [n, c] : children_)
      if (!c->running()) {
        dead += n + " ";
        all = false;
      }
    return all;
  }

  void stopAll() {
    for (auto it = names().rbegin(); it != names().rend(); ++it)
      if (children_.count(*it)) {
        // SIGTERM to all first, then reap: the services stop in parallel.
        if (children_[*it]->pid() > 0) ::kill(children_[*it]->pid(), SIGTERM);
      }
    for (auto& [n, c] : children_)
      c->stop();
  }

  int domain() const { return domain_; }
  const std::string& deployment() const { return deployment_; }

 private:
  int domain_;
  std::string deployment_, scenario_, dir_;
  std::map<std::string, std::unique_ptr<Child>> children_;
};

/// A scenario that only holds the robot: feet, centre of mass, self-collision, obstacle
/// avoidance, posture, for `duration` seconds.
inline std::string writeHoldScenario(const std::string& dir, double duration = 60.0) {
  const std::string path = dir + "/hold.yaml";
  std::ofstream out(path);
  out << "name: hold\n"
         "duration: "
      << duration
      << "\n"
         "tasks:\n"
         "  - {name: left_foot, type: frame, frame: left_foot, level: 0}\n"
         "  - {name: right_foot, type: frame, frame: right_foot, level: 0}\n"
         "  - {name: com, type: com, axes: [x, y], level: 0}\n"
         "  - {name: collision, type: collision, pairs: self, level: 1}\n"
         "  - {name: obstacle, type: collision, form: scalar, pairs: obstacles, level: 1}\n"
         "  - {name: posture, type: posture, level: 4, gain: 1.0}\n";
  return path;
}

/// The JSON lines of a command's output (lines that do not parse are skipped).
inline std::vector<nlohmann::json> jsonLines(const std::string& text) {
  std::vector<nlohmann::json> out;
  std::stringstream s(text);
  for (std::string line; std::getline(s, line);) {
    if (line.empty() || line[0] != '{') continue;
    try {
      out.push_back(nlohmann::json::parse(line));
    } catch (const nlohmann::json::exception&) {
    }
  }
  return out;
}

/// The /dev/shm files a process maps (from /proc/PID/maps), by file name.
inline std::set<std::string> mappedShmFiles(pid_t pid) {
  std::set<std::string> out;
  std::ifstream in("/proc/" + std::to_string(pid) + "/maps");
  for (std::string line; std::getline(in, line);) {
    const auto at = line.find("/dev/shm/");
    if (at != std::string::npos) out.insert(line.substr(at + 9));
  }
  return out;
}

/// The /dev/shm files some live process maps (every readable /proc/PID/maps), by file name.
inline std::set<std::string> shmFilesMappedByAnyProcess() {
  std::set<std::string> live;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/proc", ec)) {
    const std::string pid = e.path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    for (const auto& f : mappedShmFiles(std::stoi(pid)))
      live.insert(f);
  }
  return live;
}

/// The Fast DDS files in /dev/shm (fastrtps_* and sem.fastrtps_*), by name.
inline std::set<std::string> fastddsShmNames() {
  std::set<std::string> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/dev/shm", ec)) {
    const std::string f = e.path().filename().string();
    if (f.rfind("fastrtps_", 0) == 0 || f.rfind("sem.fastrtps_", 0) == 0) out.insert(f);
  }
  return out;
}

/// Fast DDS's files in /dev/shm (fastrtps_* and sem.fastrtps_*).
inline int fastddsShmFiles() {
  int n = 0;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/dev/shm", ec)) {
    const std::string f = e.path().filename().string();
    if (f.rfind("fastrtps_", 0) == 0 || f.rfind("sem.fastrtps_", 0) == 0) ++n;
  }
  return n;
}

}  // namespace clearance::testing
