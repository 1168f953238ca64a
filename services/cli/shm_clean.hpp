#pragma once
// Clean-up of Fast DDS's shared memory after a crash: `fastdds shm clean`, plus the one kind of
// leftover it cannot see.
//
// Fast DDS 2.9 marks every shared-memory port by an `_el` lock file its listener holds for its
// life; `fastdds shm clean` removes the ports whose `_el` file is not locked (their listener
// died). A port a killed process had opened to *send* to (a surviving peer's listening port)
// keeps the dead sender's reference count: when its owner later exits cleanly, it removes its
// `_el` file but not the port (the count says someone still uses it), and without `_el` the
// tool never finds it. Such a port is an orphan when, besides, no live process maps it.
// `cleanFastDdsShm` gives each orphan back the unlocked `_el` marker a dead listener leaves, so
// that `fastdds shm clean` (which checks the lock itself) removes the port, its marker and its
// mutex; nothing else in /dev/shm is touched.

#include <string>
#include <vector>

namespace clearance::cli {

struct ShmCleanResult {
  std::vector<std::string> orphan_ports;  ///< port files re-marked for `fastdds shm clean`
  std::string fastdds_output;             ///< what `fastdds shm clean` printed
  int fastdds_exit_code = 0;              ///< its exit code (127: not installed)
  /// Live processes whose /proc/PID/maps could not be read (ptrace-protected, or another
  /// user's when not root): they are assumed to map no Fast DDS port.
  int unreadable_processes = 0;
};

/// Orphan ports: `fastrtps_portN` of ours (or any, as root) with no `fastrtps_portN_el`/`_sl`
/// marker, mapped by no process whose /proc/PID/maps can be read (the others are counted in
/// `unreadable_processes`: a Fast DDS process of another user keeps its own files, which the
/// sticky /dev/shm would not let us remove anyway).
std::vector<std::string> findOrphanFastDdsPorts(int& unreadable_processes);

/// Re-marks the orphans, then runs `fastdds shm clean`.
ShmCleanResult cleanFastDdsShm();

}  // namespace clearance::cli
