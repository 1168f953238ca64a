#pragma once

#include <stdexcept>

namespace clearance::transport {

/// DDS could not be set up: a QoS profile file missing or refused by Fast DDS, a profile it
/// lacks, a participant or endpoint Fast DDS would not create. The message names the file and
/// the profile. Services exit with code 2 on it, as on a bad configuration.
class StartupError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace clearance::transport
