#pragma once

#include <chrono>
#include <cstdint>

namespace clearance::transport {

/// The stamp of every message (stamp_ns fields): std::chrono::steady_clock in nanoseconds. On
/// Linux that is CLOCK_MONOTONIC, shared by every process of a host, so a receiver on the same
/// host can subtract a sender's stamp to get latency and staleness; never compare across hosts.
inline std::int64_t monotonicNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace clearance::transport
