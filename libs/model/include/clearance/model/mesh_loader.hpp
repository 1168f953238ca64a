#pragma once
// Collision meshes through assimp.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace clearance::model {

/// The vertices of every mesh in the file at `path`, in the file's own frame: node transforms
/// and the file's unit (COLLADA <unit meter=...>) applied, the up-axis *not* rotated. Formats:
/// binary and ASCII STL, COLLADA (.dae), OBJ, and whatever else assimp reads; the extension's
/// case does not matter. Duplicated vertices may remain (callers merge). Throws ModelError naming
/// the file when it is missing, unreadable, or has no vertices.
std::vector<Eigen::Vector3d> loadMeshVertices(const std::string& path);

}  // namespace clearance::model
