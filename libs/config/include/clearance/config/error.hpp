#pragma once

#include <stdexcept>

namespace clearance::config {

/// Bad configuration (a deployment file, a scenario, a pair list, an obstacle, a task spec): the
/// message names the file, line, key and value and what was expected. Derives from
/// std::invalid_argument so tools report it as bad input (exit code 2).
class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace clearance::config
