#include "shm_clean.hpp"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

namespace clearance::cli {
namespace {

namespace fs = std::filesystem;
const fs::path kShmDir = "/dev/shm";
const std::string kPortPrefix = "fastrtps_port";

bool isPortSegment(const std::string& name) {
  if (name.rfind(kPortPrefix, 0) != 0 || name.size() == kPortPrefix.size()) return false;
  return name.find_first_not_of("0123456789", kPortPrefix.size()) == std::string::npos;
}

/// Every /dev/shm file some process maps; returns how many live processes could not be read.
int mappedShmFiles(std::set<std::string>& mapped) {
  std::error_code ec;
  int unreadable = 0;
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const std::string pid = e.path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(e.path() / "maps");
    if (!in) {
      // A process that exited meanwhile maps nothing; one that cannot be read might.
      if (fs::exists(e.path())) ++unreadable;
      continue;
    }
    for (std::string line; std::getline(in, line);) {
      const auto at = line.find("/dev/shm/");
      if (at != std::string::npos) mapped.insert(line.substr(at + 9));
    }
  }
  return unreadable;
}

}  // namespace

std::vector<std::string> findOrphanFastDdsPorts(int& unreadable_processes) {
  std::vector<std::string> candidates;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(kShmDir, ec)) {
    const std::string f = e.path().filename().string();
    if (!isPortSegment(f)) continue;
    if (fs::exists(kShmDir / (f + "_el")) || fs::exists(kShmDir / (f + "_sl"))) continue;
    // /dev/shm is sticky: only the owner (or root) can remove a file, so only those count.
    struct stat st {};
    if (::stat(e.path().c_str(), &st) != 0 || (st.st_uid != ::geteuid() && ::geteuid() != 0))
      continue;
    candidates.push_back(f);
  }
  std::set<std::string> mapped;
  unreadable_processes = mappedShmFiles(mapped);
  std::vector<std::string> orphans;
  for (const auto& f : candidates)
    if (!mapped.count(f)) orphans.push_back(f);
  return orphans;
}

ShmCleanResult cleanFastDdsShm() {
  ShmCleanResult r;
  for (const auto& port : findOrphanFastDdsPorts(r.unreadable_processes)) {
    // The marker a dead listener leaves: an `_el` file nobody locks. `fastdds shm clean`
    // locks it to prove that, then removes the port, the marker and the port's mutex.
    std::ofstream marker(kShmDir / (port + "_el"), std::ios::app);
    if (marker) r.orphan_ports.push_back(port);
  }
  FILE* pipe = popen("fastdds shm clean 2>&1", "r");
  if (!pipe) {
    r.fastdds_exit_code = 127;
    return r;
  }
  std::array<char, 256> buffer{};
  while (fgets(buffer.data(), static_cast<int>(buffer.size()), pipe))
    r.fastdds_output += buffer.data();
  const int status = pclose(pipe);
  r.fastdds_exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 1;
  return r;
}

}  // namespace clearance::cli
