#pragma once
// Triangle meshes of STP-BVs (to look at them, OBJ) and their volume.

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "clearance/geometry/stpbv.hpp"

namespace clearance::geometry {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;      ///< m, body frame
  std::vector<std::array<int, 3>> triangles;  ///< counter-clockwise seen from outside
};

/// Points of the STP-BV surface, then their convex hull (qhull). The points are the supports in
/// the directions of an icosahedron subdivided `subdivisions` times (10·4^s + 2 directions: the
/// small spheres) plus, for each big-sphere triangle and each torus, a grid of directions inside
/// its region (2^s + 1 per side: the faces and tori, which a uniform direction grid would
/// sample too sparsely). Every point lies on the surface, so the mesh is inscribed.
TriangleMesh tessellateStpBv(const StpBv& stpbv, int subdivisions);

/// Writes a mesh as Wavefront OBJ (v and f lines, 1-based). Throws GeometryError on failure.
void writeObj(const TriangleMesh& mesh, const std::string& path);

/// Volume of an STP-BV (m^3) and how well it is known.
///
/// Method: the volume of the inscribed mesh of tessellateStpBv at `subdivisions` s and s + 1.
/// An inscribed convex polytope is a lower bound; its deficit shrinks like h^2 with the sample
/// spacing h (a chord's sagitta), so halving h (s -> s + 1) divides it by about 4 and the
/// Richardson estimate V = V(s+1) + (V(s+1) - V(s)) / 3 removes the leading term. The stated
/// error is that correction, |V(s+1) - V(s)| / 3: the remaining uncertainty is of the next order.
struct VolumeEstimate {
  double volume = 0.0;          ///< Richardson estimate (m^3)
  double lower_bound = 0.0;     ///< inscribed mesh at s + 1 (m^3)
  double error_estimate = 0.0;  ///< |V(s+1) - V(s)| / 3 (m^3)
};
VolumeEstimate estimateStpBvVolume(const StpBv& stpbv, int subdivisions);

/// estimateStpBvVolume(stpbv, subdivisions).volume. The error estimate falls about 4x per level;
/// with subdivisions = 3 it is about 1e-4 to 1e-3 of the volume for 0.1 m bodies at R = 1 (the
/// faces' chords dominate), and the Richardson value is better than that.
double stpbvVolume(const StpBv& stpbv, int subdivisions);

}  // namespace clearance::geometry
