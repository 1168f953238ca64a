#pragma once
// Triangle meshes of STP-BVs (to look at them, OBJ) and their volume.

#include <Eigen/Core>
#include <array>
#include <optional>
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

/// Volume of an STP-BV by the divergence theorem over its patches, V = (1/3) Σ ∫ x·n dA: each
/// sphere patch (centre c, radius ρ, normal region D) gives ρ²(c·∫_D n dΩ + ρ |D|), each torus
/// patch ∫∫ (x·n) dA over its (θ, ψ) rectangle. The normal regions' moments are integrated by
/// Gauss-Legendre over fans from an interior direction to their boundary arcs (great-circle
/// arcs for the faces, the tori's end arcs for the vertices), the tori over their rectangles;
/// every integrand is smooth, so two orders (6 and 12 points) agree to rounding and their
/// difference is the stated error. Linear in the patch count: milliseconds where the meshes of
/// estimateStpBvVolume take seconds. Returns nullopt when the regions do not tile the sphere of
/// directions to 1e-9 (a body without faces, e.g. one or two points): use estimateStpBvVolume.
std::optional<VolumeEstimate> integrateStpBvVolume(const StpBv& stpbv);

/// The largest subdivision level s (at most `max_level`) whose finer mesh, s + 1, samples at
/// most `point_budget` support points: a body of many patches has small ones, which a coarser
/// grid per patch samples as densely (10⁴ faces at s = 1 against a 20-face body at s = 3), and
/// the volume estimate's cost then stays bounded (the mesh's qhull dominates it). 0 when even
/// s = 1 exceeds the budget.
int volumeSubdivisions(const StpBv& stpbv, std::size_t point_budget, int max_level = 3);

/// estimateStpBvVolume(stpbv, subdivisions).volume. The error estimate falls about 4x per level;
/// with subdivisions = 3 it is about 1e-4 to 1e-3 of the volume for 0.1 m bodies at R = 1 (the
/// faces' chords dominate), and the Richardson value is better than that.
double stpbvVolume(const StpBv& stpbv, int subdivisions);

}  // namespace clearance::geometry
