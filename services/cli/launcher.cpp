#include "launcher.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "shm_clean.hpp"

extern char** environ;

namespace clearance::cli {
namespace {

std::string selfDir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

}  // namespace

const std::vector<std::string>& Launcher::services() {
  static const std::vector<std::string> names = {"robot_state", "proximity", "controller",
                                                 "sequencer"};
  return names;
}

Launcher::Launcher(LaunchOptions options) : options_(std::move(options)), bin_dir_(selfDir()) {
  std::filesystem::create_directories(options_.logs);
  for (const std::string& s : services())
    procs_.push_back(Proc{s, (std::filesystem::path(options_.logs) / (s + ".log")).string()});
}

Launcher::~Launcher() {
  stopAll();
}

std::string Launcher::logPath(const std::string& service) const {
  for (const Proc& p : procs_)
    if (p.name == service) return p.log;
  return {};
}

void Launcher::spawn(Proc& p) {
  std::string exe = "clearance-" + p.name;
  for (char& c : exe)
    if (c == '_') c = '-';
  const std::string path = (std::filesystem::path(bin_dir_) / exe).string();
  std::vector<std::string> args = {path, "--config", options_.config};
  if (options_.domain) args.insert(args.end(), {"--domain", std::to_string(*options_.domain)});
  if (p.name == "sequencer") {
    args.push_back("--start");
    if (!options_.scenario.empty()) args.insert(args.end(), {"--scenario", options_.scenario});
  }
  std::vector<char*> argv;
  for (std::string& a : args)
    argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, p.log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  // The launcher's own DDS participant (the recorder) has sockets open: a service that inherited
  // them held the recorder's ports, and no participant that joined later discovered anyone.
  posix_spawn_file_actions_addclosefrom_np(&actions, STDERR_FILENO + 1);
  const int rc = posix_spawn(&p.pid, path.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    p.pid = -1;
    p.running = false;
    p.status = 127 << 8;
    std::ofstream(p.log, std::ios::app)
        << "launch: could not start " << path << ": " << std::strerror(rc) << "\n";
    return;
  }
  p.running = true;
}

bool Launcher::logHasReady(const Proc& p) const {
  std::ifstream in(p.log);
  for (std::string line; std::getline(in, line);)
    if (line == "READY " + p.name) return true;
  return false;
}

std::string Launcher::tail(const std::string& path, int lines) {
  std::ifstream in(path);
  std::deque<std::string> last;
  for (std::string line; std::getline(in, line);) {
    last.push_back(line);
    if (static_cast<int>(last.size()) > lines) last.pop_front();
  }
  std::ostringstream out;
  for (const auto& l : last)
    out << "    " << l << "\n";
  return out.str();
}

std::string Launcher::describeExit(int index) const {
  const Proc& p = procs_[static_cast<std::size_t>(index)];
  std::ostringstream out;
  out << "clearance-" << p.name << " ";
  if (WIFEXITED(p.status))
    out << "exited with code " << WEXITSTATUS(p.status);
  else if (WIFSIGNALED(p.status))
    out << "was killed by signal " << WTERMSIG(p.status);
  out << "; last lines of " << p.log << ":\n" << tail(p.log, 20);
  return out.str();
}

std::optional<int> Launcher::deadService() {
  for (std::size_t i = 0; i < procs_.size(); ++i) {
    Proc& p = procs_[i];
    if (!p.running) continue;
    if (waitpid(p.pid, &p.status, WNOHANG) == p.pid) {
      p.running = false;
      return static_cast<int>(i);
    }
  }
  return std::nullopt;
}

int Launcher::start(const std::atomic<bool>& interrupted) {
  const auto deadline =
      std::chrono::steady_clock::now() +
      std::chrono::milliseconds(static_cast<long long>(options_.timeout_s * 1000));
  for (Proc& p : procs_) {
    spawn(p);
    if (!p.running) {
      std::cerr << "launch: " << describeExit(static_cast<int>(&p - procs_.data())) << "\n";
      stopAll();
      return 1;
    }
  }
  std::vector<bool> ready(procs_.size(), false);
  for (;;) {
    bool all = true;
    for (std::size_t i = 0; i < procs_.size(); ++i) {
      if (!ready[i]) ready[i] = logHasReady(procs_[i]);
      all = all && ready[i];
    }
    if (all) return 0;
    if (const auto dead = deadService()) {
      const Proc& p = procs_[static_cast<std::size_t>(*dead)];
      std::cerr << "launch: " << describeExit(*dead) << "launch: stopping the others\n";
      const int code = WIFEXITED(p.status) && WEXITSTATUS(p.status) == 2 ? 2 : 1;
      stopAll();
      return code;
    }
    if (interrupted.load() || std::chrono::steady_clock::now() > deadline) {
      for (std::size_t i = 0; i < procs_.size(); ++i)
        if (!ready[i])
          std::cerr << "launch: clearance-" << procs_[i].name << " not READY after "
                    << options_.timeout_s << " s; last lines of " << procs_[i].log << ":\n"
                    << tail(procs_[i].log, 20);
      stopAll();
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

void Launcher::stopAll() {
  for (Proc& p : procs_)
    if (p.running) kill(p.pid, SIGTERM);
  const auto grace = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  for (Proc& p : procs_) {
    while (p.running) {
      if (waitpid(p.pid, &p.status, WNOHANG) == p.pid) {
        p.running = false;
        break;
      }
      if (std::chrono::steady_clock::now() > grace) {
        kill(p.pid, SIGKILL);
        waitpid(p.pid, &p.status, 0);
        p.running = false;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  // A service killed by a signal did not close its shared memory, nor its peers' ports it
  // had opened: once all have stopped, clean what no live process uses (shm_clean.hpp).
  bool crashed = false;
  for (const Proc& p : procs_)
    crashed = crashed || (p.pid > 0 && WIFSIGNALED(p.status));
  if (crashed && !shm_cleaned_) {
    shm_cleaned_ = true;
    const ShmCleanResult r = cleanFastDdsShm();
    std::cerr << "launch: a service crashed; shared memory cleaned (" << r.orphan_ports.size()
              << " orphan ports, `fastdds shm clean` exit " << r.fastdds_exit_code << ")\n";
  }
}

}  // namespace clearance::cli
