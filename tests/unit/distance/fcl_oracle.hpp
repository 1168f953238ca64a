#pragma once
// FCL (libccd GJK) as a test-only oracle for separated shapes. FCL throws or misreports on
// overlaps, so only call fclDistance on pairs known to be apart; fclCollide is its overlap test.

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <memory>
#include <stdexcept>

#include "clearance/geometry/shapes.hpp"

namespace clearance::geometry::test {

inline std::shared_ptr<fcl::CollisionGeometryd> fclConvex(
    const std::vector<Eigen::Vector3d>& vertices,
    const std::vector<std::array<int, 3>>& triangles) {
  auto fcl_vertices =
      std::make_shared<std::vector<fcl::Vector3d>>(vertices.begin(), vertices.end());
  auto faces = std::make_shared<std::vector<int>>();
  for (const auto& t : triangles)
    faces->insert(faces->end(), {3, t[0], t[1], t[2]});
  return std::make_shared<fcl::Convexd>(fcl_vertices, static_cast<int>(triangles.size()), faces);
}

inline std::shared_ptr<fcl::CollisionGeometryd> fclShape(const Sphere& s) {
  return std::make_shared<fcl::Sphered>(s.radius());
}
inline std::shared_ptr<fcl::CollisionGeometryd> fclShape(const Box& b) {
  return std::make_shared<fcl::Boxd>(b.sizes());
}
inline std::shared_ptr<fcl::CollisionGeometryd> fclShape(const Capsule& c) {
  return std::make_shared<fcl::Capsuled>(c.radius(), c.length());
}
inline std::shared_ptr<fcl::CollisionGeometryd> fclShape(const ConvexHull& hull) {
  return fclConvex(hull.vertices, hull.triangles);
}

inline fcl::Transform3d toFcl(const Eigen::Isometry3d& pose) {
  fcl::Transform3d t = fcl::Transform3d::Identity();
  t.linear() = pose.linear();
  t.translation() = pose.translation();
  return t;
}

/// FCL's distance with libccd GJK (FCL 0.7's own GJK asserts on some hulls). Separated only.
inline double fclDistance(const fcl::CollisionGeometryd& a, const Eigen::Isometry3d& pa,
                          const fcl::CollisionGeometryd& b, const Eigen::Isometry3d& pb,
                          Eigen::Vector3d* point_a = nullptr, Eigen::Vector3d* point_b = nullptr) {
  fcl::DistanceRequestd request(true, false, 0.0, 0.0, 1e-10, fcl::GST_LIBCCD);
  fcl::DistanceResultd result;
  const double d = fcl::distance(&a, toFcl(pa), &b, toFcl(pb), request, result);
  if (point_a) *point_a = result.nearest_points[0];
  if (point_b) *point_b = result.nearest_points[1];
  return d;
}

inline bool fclCollide(const fcl::CollisionGeometryd& a, const Eigen::Isometry3d& pa,
                       const fcl::CollisionGeometryd& b, const Eigen::Isometry3d& pb) {
  fcl::CollisionRequestd request;
  request.gjk_solver_type = fcl::GST_LIBCCD;
  fcl::CollisionResultd result;
  return fcl::collide(&a, toFcl(pa), &b, toFcl(pb), request, result) > 0;
}

}  // namespace clearance::geometry::test
