#pragma once

#include "clearance/config/error.hpp"

namespace clearance::proximity {

/// Proximity reports bad configuration with the configuration library's error type.
using ConfigError = config::ConfigError;

}  // namespace clearance::proximity
