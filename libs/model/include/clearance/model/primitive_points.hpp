#pragma once
// URDF primitives as point sets whose convex hull *contains* the primitive (so a bounding volume
// built on the points bounds the primitive): boxes exactly, cylinders as circumscribed prisms,
// spheres as circumscribed icosphere polytopes. All centred at the origin; cylinders along z.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace clearance::model {

/// The 8 corners of a box of full sizes `size` (m). `where` names the element in errors.
std::vector<Eigen::Vector3d> boxPoints(const Eigen::Vector3d& size, const std::string& where);

/// Two regular `segments`-gons circumscribing the caps of a cylinder (radius, length along z).
std::vector<Eigen::Vector3d> cylinderPoints(double radius, double length, int segments,
                                            const std::string& where);

/// The vertices of an icosahedron subdivided `subdivisions` times, scaled so that every face is
/// at least `radius` from the centre.
std::vector<Eigen::Vector3d> spherePoints(double radius, int subdivisions,
                                          const std::string& where);

}  // namespace clearance::model
