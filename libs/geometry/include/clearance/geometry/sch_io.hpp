#pragma once
// The STP-BV reference library's file formats (../shared/data/sch/README.md): the STP-BV text
// layout and qhull's polyhedron outputs (`.otp` and the `-ch.txt` hulls).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "clearance/geometry/stpbv.hpp"

namespace clearance::geometry {

/// Reads an STP-BV text file (body frame, m). Throws GeometryError naming the file, the line and
/// what was expected when the file is malformed or inconsistent.
StpBvDescription readStpBvDescription(const std::string& path);
StpBv readStpBvText(const std::string& path);

/// Writes `stpbv` in the text layout with 17 significant digits, so that reading it back gives
/// the same doubles (and writing that again the same bytes). A merged face is written as its
/// triangles (same centre) with the degenerate tori between them (isReal = 0). Throws
/// GeometryError when the file cannot be written.
void writeStpBvText(const StpBv& stpbv, const std::string& path);
void writeStpBvText(const StpBvDescription& description, const std::string& path);

/// The hull vertices (the points some facet references, in file order) of a qhull polyhedron
/// file: `.otp` (`Qt o f` output) or `-ch.txt`, told apart by content (facet index lines
/// `3 i j k`, or `- vertices: pA (vX) ...` facet blocks), not by name.
std::vector<Eigen::Vector3d> readPolyhedronPoints(const std::string& path);

/// Reads "x y z" lines (m); blank lines and lines starting with '#' are skipped.
std::vector<Eigen::Vector3d> readPointsText(const std::string& path);

}  // namespace clearance::geometry
