#pragma once
// FCL's view of one of our convex hulls, for the benchmarks that time FCL beside us.

#include <fcl/fcl.h>

#include <memory>
#include <vector>

#include "clearance/geometry/convex_hull.hpp"

namespace clearance::bench {

/// An fcl::Convexd with the hull's vertices and triangles.
inline std::shared_ptr<fcl::CollisionGeometryd> fclConvex(const geometry::ConvexHull& hull) {
  auto vertices = std::make_shared<std::vector<Eigen::Vector3d>>(hull.vertices);
  auto faces = std::make_shared<std::vector<int>>();
  for (const auto& t : hull.triangles)
    faces->insert(faces->end(), {3, t[0], t[1], t[2]});
  return std::make_shared<fcl::Convexd>(vertices, static_cast<int>(hull.triangles.size()), faces);
}

}  // namespace clearance::bench
