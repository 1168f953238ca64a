// clearance shm clean [--json]
//   after a crash: `fastdds shm clean`, plus the ports Fast DDS 2.9 leaves without their lock
//   file (shm_clean.hpp); only what no live process uses is removed. Exit 0, or 1 when
//   `fastdds shm clean` failed (not installed: package fastdds-tools).
#include <iostream>

#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "shm_clean.hpp"

namespace clearance::cli {
namespace {

int runShm(const std::vector<std::string>& argv) {
  if (argv.empty() || argv[0] != "clean") throw UsageError("shm: expected 'clean'");
  const Args args(std::vector<std::string>(argv.begin() + 1, argv.end()), {"json"}, {});
  const ShmCleanResult r = cleanFastDdsShm();
  if (args.flag("json")) {
    nlohmann::json j = {{"orphan_ports", r.orphan_ports},
                        {"fastdds_exit_code", r.fastdds_exit_code},
                        {"fastdds_output", r.fastdds_output}};
    j["unreadable_processes"] = r.unreadable_processes;
    std::cout << j.dump() << "\n";
  } else {
    std::cout << r.fastdds_output << r.orphan_ports.size()
              << " orphan ports (left without their lock file) handed to it\n";
    if (r.unreadable_processes > 0)
      std::cout << r.unreadable_processes
                << " processes whose maps could not be read (assumed to map no port)\n";
  }
  if (r.fastdds_exit_code != 0)
    std::cerr << "shm clean: `fastdds shm clean` exited with " << r.fastdds_exit_code
              << (r.fastdds_exit_code == 127 ? " (install fastdds-tools)" : "") << "\n";
  return r.fastdds_exit_code == 0 ? 0 : 1;
}

}  // namespace

CLEARANCE_CLI_VERB("shm",
                   "clean Fast DDS's shared memory after a crash (fastdds shm clean + orphans)",
                   runShm);

}  // namespace clearance::cli
