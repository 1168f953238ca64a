#pragma once

#include <stdexcept>
#include <string>

namespace clearance::model {

/// Bad model input: a missing or malformed URDF, an unknown package, an unreadable mesh, a joint
/// vector of the wrong size... The message names the file, element and value and what was
/// expected. Derives from std::invalid_argument so tools report it as bad input (exit code 2).
class ModelError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace clearance::model
