#pragma once
// Convex hulls with qhull (reentrant qhull_r API).

#include <Eigen/Core>
#include <array>
#include <vector>

namespace clearance::geometry {

/// A triangulated convex hull. `vertices` are the hull's extreme points only (interior and
/// merged points are dropped); `triangles` index them, counter-clockwise seen from outside.
struct ConvexHull {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
  double volume = 0.0;  ///< m^3 (0 for flat input)
  double area = 0.0;    ///< m^2
};

/// The convex hull of `points`. Robust to duplicates and coplanar subsets; flat input (all points
/// on a plane or a line) gives a hull whose vertices are the extreme points of that plane/line and
/// whose volume is 0. Throws GeometryError for fewer than one point, non-finite coordinates, or a
/// qhull failure (with qhull's own message).
ConvexHull computeConvexHull(const std::vector<Eigen::Vector3d>& points);

}  // namespace clearance::geometry
