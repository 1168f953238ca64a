#pragma once

#include <stdexcept>
#include <string>

namespace clearance::geometry {

/// Bad geometric input (a degenerate point set, a malformed file, an invalid radius...).
/// The message names the file, field or value and what was expected. Derives from
/// std::invalid_argument so that tools report it as bad input (exit code 2).
class GeometryError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace clearance::geometry
