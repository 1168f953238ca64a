#pragma once
// The DDS domain of a test that uses DDS: a private one, so that tests running in parallel (CTest
// -j runs each gtest case as its own process) never see each other's samples.

#include <cstdlib>
#include <stdexcept>
#include <string>

#include "shared_data.hpp"

namespace clearance::testing {

/// Test indices in use (each test that joins a domain takes its own):
///   1-19   tests/unit/transport (transport_test.cpp, transport_alloc_test.cpp)
///   20-29  tests/integration (transport_echo_test.cpp)
///   30-49  tests/integration (launch 30, task commands 31, obstacle world 32, faults 33, 34, 36,
///          Cyclone client 35, launch with malformed commands 37)
/// The domain is $CLEARANCE_TEST_DOMAIN_BASE (default 100; another base moves a whole run, e.g.
/// two checkouts testing on one host) + `index`, wrapped into 1..232 (232: the highest domain
/// whose ports fit the RTPS port mapping; 0 stays for real deployments). `index` >= 1.
inline int testDomain(int index) {
  int base = 100;
  if (const char* env = std::getenv("CLEARANCE_TEST_DOMAIN_BASE"); env && *env) {
    char* end = nullptr;
    const long value = std::strtol(env, &end, 10);
    if (*end != '\0' || value < 0 || value > 232)
      throw std::invalid_argument(std::string("CLEARANCE_TEST_DOMAIN_BASE='") + env +
                                  "': expected an integer in [0, 232]");
    base = static_cast<int>(value);
  }
  return 1 + (base + index - 1) % 232;
}

/// The QoS profiles of the tests: config/qos/clearance.xml's endpoints, loopback discovery.
inline std::string testQosProfiles() {
  return sourceDir() + "/config/qos/test.xml";
}

}  // namespace clearance::testing
