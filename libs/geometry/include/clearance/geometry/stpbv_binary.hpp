#pragma once
// A binary layout of an STP-BV description, for the body cache: the same numbers as the text
// layout (sch_io.hpp), written as raw little-endian doubles and 32-bit integers, so that reading
// is a copy instead of a tokenise-and-parse of every number.
//
// Layout: the magic "CLRSTPB\0", the format version (u32), r and R (f64), the three counts (u32),
// then the small spheres (radius, centre, cone count, cones {neighbour i32, cos f64, axis 3 f64}),
// the big spheres (radius, centre, 3 vertices, 3 planes {neighbour i32, normal 3 f64}) and the
// tori (real u32, circle radius, sphere radius, centre, axis, 2 cones, 2 planes); last a 64-bit
// FNV-1a hash (over 8-byte words) of everything before it, so that a damaged file is told from a
// good one.

#include <string>

#include "clearance/geometry/stpbv.hpp"

namespace clearance::geometry {

inline constexpr unsigned kStpBvBinaryVersion = 1;

/// Writes `description` to `path`. Throws GeometryError when the file cannot be written.
void writeStpBvBinary(const StpBvDescription& description, const std::string& path);

/// Reads a file written by writeStpBvBinary. Throws GeometryError naming the file and what was
/// wrong (not this format, another version, truncated, counts larger than the file, a hash
/// mismatch).
StpBvDescription readStpBvBinary(const std::string& path);

}  // namespace clearance::geometry
